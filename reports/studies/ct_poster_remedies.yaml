# CT-IMU's opt-in remedies for the poster motion against the converged solver (trust
# region 1e8; adaptive_qc.md, ct_gyro_rotation.md and realtime.md measured them with 1e4), one at a time: the WNOA Qc from the IMU's twist with the gyro rate factor,
# the observation's rotation from the gyro, and a stronger rotation PSD. 10 s poster, 8 seeds;
# the default-grid reference is consistency25's seeds 1-8.
#   GPEIO_SHARED_DATA=../shared/data gpeio montecarlo --study reports/studies/ct_poster_remedies.yaml --out DIR --jobs 2
#   /usr/bin/python3 reports/report/mc_consistency.py --study DIR --gpeio build/tools/gpeio --accuracy --align posyaw-first --out reports/results/ct_fine_grid/poster_remedies.md
name: ct_poster_remedies
description: CT-IMU on 10 s poster, 8 seeds, qc_adaptive+ct_gyro_rate, ct_gyro_rotation, qc_rotation_scale 100, one at a time
scenes: [poster]
duration_s: 10
methods: [ct-imu]
seeds: {first: 1, count: 8}
input: ideal
sweep_mode: one_at_a_time
sweeps:
  backend.qc_adaptive+backend.ct_gyro_rate: [1]
  backend.ct_gyro_rotation: [1]
  backend.qc_rotation_scale: [100]
set:
  # pinned: the 1e-3 gauge prior the committed results were measured with (reports/backend/gauge_prior.md)
  backend.init_sigma_position: 1e-3
  backend.init_sigma_yaw: 1e-3
  backend.static_sigma_accel: 0  # pinned: independent tilt and bias priors at a static start, as measured
  backend.qc_adaptive_lag_s: 0  # pinned: the knot spacing as the adaptive Qc's lag, as measured
  # pinned to the CT-IMU settings of the measurement (fixed Qc, pixel noise only). One at a
  # time, the ct_gyro_rotation and qc_rotation_scale runs take qc_adaptive's default (1): their
  # committed figures are commit ad37dac's, where that default was 0.
  backend.ct_interp_uncertainty: 0
timeout_s: 1200
diverge_threshold_m: 5
