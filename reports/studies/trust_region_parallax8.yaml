# The best whole-sequence option of reports/backend/fej.md (low-parallax landmarks into the
# prior with inverse depth) against the converged solver (trust region 1e8) (reports/backend/trust_region.md):
# GP-IMU on the whole poster sequence (59.5 s) and both twins on the room flight (40 s), 8
# seeds, ideal tracks, default back-end (initial trust region 1e8) except
# marginalize_min_parallax_deg = 20, low_parallax_into_prior = 1, landmark_inverse_depth = 1.
# The references are trust_region_whole.yaml and trust_region_room8.yaml (the same seeds).
#   GPEIO_SHARED_DATA=../shared/data gpeio montecarlo --study reports/studies/trust_region_parallax8.yaml --out DIR --jobs 2
#   /usr/bin/python3 reports/report/mc_consistency.py --study DIR --gpeio build/tools/gpeio --accuracy --out reports/results/trust_region/parallax8.md
name: trust_region_parallax8
description: whole poster (GP-IMU) and room (both twins), 8 seeds, min parallax 20 deg into the prior with inverse depth, initial trust region 1e8
scenes: [poster, room]
duration_s: {poster: 59.5, room: 40}
methods: [ct-imu, gp-imu]
seeds: {first: 1, count: 8}
input: ideal
set:
  # pinned: the 1e-3 gauge prior the committed results were measured with (reports/backend/gauge_prior.md)
  backend.init_sigma_position: 1e-3
  backend.init_sigma_yaw: 1e-3
  backend.static_sigma_accel: 0  # pinned: independent tilt and bias priors at a static start, as measured
  backend.qc_adaptive_lag_s: 0  # pinned: the knot spacing as the adaptive Qc's lag, as measured
  # pinned to the CT-IMU settings of the measurement (fixed Qc, pixel noise only)
  backend.qc_adaptive: 0
  backend.ct_interp_uncertainty: 0
  backend.marginalize_min_parallax_deg: 20
  backend.low_parallax_into_prior: 1
  backend.landmark_inverse_depth: 1
timeout_s: 1800
diverge_threshold_m: 5
