accelerometer_noise_density: 0.1
accelerometer_random_walk: 0.002
gyroscope_noise_density: 0.05
gyroscope_random_walk: 4.0e-06
update_rate: 1000.0
