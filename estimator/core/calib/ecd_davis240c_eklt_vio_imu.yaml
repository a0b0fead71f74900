# IMU of the DAVIS240C (InvenSense MPU-6150, 1 kHz) of the Event Camera Dataset as EKLT-VIO
# runs it: Kalibr IMU noise model, continuous-time densities.
#
# Source: jpl-x/x_evaluate @ d83ab5735d5bdb21ddbeace51139b3a2364842c3, params_rpg_davis.yaml,
# "Optimized for RPG Davis Data": n_a, n_ba, n_w, n_bw, values unchanged (20 to 250 times
# smaller than Ultimate SLAM's ecd_davis240c_imu.yaml). update_rate is the sensor's 1 kHz (the
# source gives no rate).
accelerometer_noise_density: 0.004316  # n_a, m/s^2/sqrt(Hz)
accelerometer_random_walk: 0.0004316  # n_ba, m/s^3/sqrt(Hz)
gyroscope_noise_density: 0.0002  # n_w, rad/s/sqrt(Hz)
gyroscope_random_walk: 2.0e-05  # n_bw, rad/s^2/sqrt(Hz)
update_rate: 1000.0  # Hz
rostopic: /dvs/imu
