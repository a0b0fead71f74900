# A solve ended by an absolute cost change instead of the relative function tolerance, on top
# of the default initial trust region 1e8 (reports/backend/trust_region.md): both twins
# on every shipped scene, 10 s, 8 seeds (consistency25's first 8), ideal tracks. The relative
# test is switched off (function_tolerance 1e-12); a solve ends when a step lowers the cost
# (half the whitened chi-square) by less than absolute_cost_tolerance, or at 30 iterations.
# The reference is consistency25.yaml's seeds 1-8 (the default, relative 1e-4).
#   GPEIO_SHARED_DATA=../shared/data gpeio montecarlo --study reports/studies/absolute_tolerance.yaml --out DIR --jobs 2
#   /usr/bin/python3 reports/report/mc_consistency.py --study DIR --gpeio build/tools/gpeio --accuracy --out reports/results/trust_region/absolute_tolerance.md
name: absolute_tolerance
description: both twins x 4 scenes x 8 seeds, 10 s, solves ended by an absolute cost change of 0.01 or 0.1
scenes: [shapes, poster, boxes, room]
duration_s: 10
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
  backend.function_tolerance: 1e-12
sweeps:
  backend.absolute_cost_tolerance: [0.01, 0.1]
timeout_s: 1200
diverge_threshold_m: 5
