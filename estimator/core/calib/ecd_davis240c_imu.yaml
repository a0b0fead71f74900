# IMU of the DAVIS240C (InvenSense MPU-6150, 1 kHz) of the Event Camera Dataset: Kalibr IMU
# noise model, continuous-time densities.
#
# Source: uzh-rpg/rpg_ultimate_slam_open @ cf674f5, calibration/imu/davis_mpu6150.yaml, the IMU
# noise Ultimate SLAM (Rosinol Vidal et al., RA-L 2018) runs the ECD with, values unchanged.
# The repository is GPL-3.0; these numbers are restated here as data, not code.
accelerometer_noise_density: 0.1  # m/s^2/sqrt(Hz)
accelerometer_random_walk: 0.002  # m/s^3/sqrt(Hz)
gyroscope_noise_density: 0.05  # rad/s/sqrt(Hz)
gyroscope_random_walk: 4.0e-06  # rad/s^2/sqrt(Hz)
update_rate: 1000.0  # Hz
rostopic: /dvs/imu
