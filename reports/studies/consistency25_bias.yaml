# consistency25 with the truth's initial IMU biases drawn per seed from the estimator's prior
# (reports/backend/gauge_prior.md). The scenes fix one initial bias each (shapes
# [0.05, -0.03, 0.08] m/s^2, about 0.3 sigma of the first knot's 0.2 m/s^2 prior), so over
# consistency25's noise seeds the truth is one draw, not a sample of the prior, and the
# directions the start cannot resolve (tilt against accelerometer bias while the room flight
# hovers) come out under-confident. Here b_a0 ~ N(0, 0.2^2 I) (the back-end's init_sigma_ba)
# and b_g0 ~ N(0, 0.005^2 I) (its static-start gyro-bias prior), one draw per seed (the IMU's
# streams 5 and 6; the noise streams are those of consistency25).
#   GPEIO_SHARED_DATA=../shared/data gpeio montecarlo --study reports/studies/consistency25_bias.yaml --out DIR --jobs 2
#   reports/regenerate.sh consistency25_bias   (runs it, then the `report:` commands below)
name: consistency25_bias
description: both twins x 4 scenes x 25 seeds, 10 s, ideal tracks, initial IMU biases drawn per seed
scenes: [shapes, poster, boxes, room]
duration_s: 10
methods: [ct-imu, gp-imu]
seeds: {first: 1, count: 25}
input: ideal
set:
  imu.initial_accel_bias: "[0, 0, 0]"
  imu.initial_accel_bias_sigma: 0.2
  imu.initial_gyro_bias: "[0, 0, 0]"
  imu.initial_gyro_bias_sigma: 0.005
timeout_s: 1200
diverge_threshold_m: 5
report:  # the commands that make the committed tables (DIR: the study folder; reports/studies/README.md)
  - '"$GPEIO" report "$DIR" --out "$RESULTS/consistency25_bias"'
  - '/usr/bin/python3 reports/report/mc_consistency.py --study "$DIR" --gpeio "$GPEIO" --accuracy --out "$RESULTS/consistency25_bias/consistency.md"'
  - '/usr/bin/python3 reports/report/mc_consistency.py --study "$DIR" --gpeio "$GPEIO" --accuracy --align posyaw-first --out "$RESULTS/consistency25_bias/consistency_posyaw_first.md"'
