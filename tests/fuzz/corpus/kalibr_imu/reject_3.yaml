accelerometer_noise_density: 0.1
