# imu_noise_sweep.yaml's protocol for CT-IMU with the adaptive WNOA Qc (qc_adaptive=1): 8 s
# of poster, IMU noise 0.5x-8x DAVIS, seeds 1-2. With the damped solver the adaptive Qc with the gyro
# rate factor diverge at 2x-8x noise (adaptive_qc.md); this is the adaptive Qc alone with the
# converged solver. Reference: imu_noise_sweep's CT-IMU rows.
#   GPEIO_SHARED_DATA=../shared/data gpeio montecarlo --study reports/studies/ct_qc_adaptive_noise.yaml --out DIR --jobs 2
#   /usr/bin/python3 reports/report/mc_consistency.py --study DIR --gpeio build/tools/gpeio --accuracy --align posyaw-first --out reports/results/ct_fine_grid/qc_adaptive_noise.md
name: ct_qc_adaptive_noise
description: CT-IMU, adaptive Qc, accuracy and NEES vs IMU noise scale (0.5x-8x DAVIS), poster 8 s
scenes: [poster]
duration_s: 8
methods: [ct-imu]
seeds: {first: 1, count: 2}
input: ideal
sweeps:
  imu_noise_scale: [0.5, 1, 2, 4, 8]
set:
  # pinned: the 1e-3 gauge prior the committed results were measured with (reports/backend/gauge_prior.md)
  backend.init_sigma_position: 1e-3
  backend.init_sigma_yaw: 1e-3
  backend.static_sigma_accel: 0  # pinned: independent tilt and bias priors at a static start, as measured
  backend.qc_adaptive_lag_s: 0  # pinned: the knot spacing as the adaptive Qc's lag, as measured
  # pinned to the CT-IMU settings of the measurement (fixed Qc, pixel noise only)
  backend.ct_interp_uncertainty: 0
  tracks.num_landmarks: 100
  backend.qc_adaptive: 1
timeout_s: 1200
diverge_threshold_m: 5
