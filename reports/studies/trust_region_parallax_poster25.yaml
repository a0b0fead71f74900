# The low-parallax option of reports/backend/fej.md on 10 s poster runs against the converged
# solver (reports/backend/trust_region.md): with trust region 1e4 it doubled poster GP-IMU's 10 s position
# ANEES (parallax_prior.yaml). Both twins, poster, 10 s, 25 seeds (consistency25's), ideal
# tracks, default back-end (initial trust region 1e8) except marginalize_min_parallax_deg = 20,
# low_parallax_into_prior = 1, landmark_inverse_depth = 1. The reference is consistency25.yaml.
#   GPEIO_SHARED_DATA=../shared/data gpeio montecarlo --study reports/studies/trust_region_parallax_poster25.yaml --out DIR --jobs 2
#   /usr/bin/python3 reports/report/mc_consistency.py --study DIR --gpeio build/tools/gpeio --accuracy --out reports/results/trust_region/parallax_poster25.md
name: trust_region_parallax_poster25
description: poster, both twins, 10 s, 25 seeds, min parallax 20 deg into the prior with inverse depth, initial trust region 1e8
scenes: [poster]
duration_s: 10
methods: [ct-imu, gp-imu]
seeds: {first: 1, count: 25}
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
timeout_s: 1200
diverge_threshold_m: 5
