# CT-IMU with its defaults on 10 s poster, 8 seeds, started from the ground
# truth (diagnosis: the start-up's share of the overconfidence; see ct_interp_variants.yaml).
#   GPEIO_SHARED_DATA=../shared/data gpeio montecarlo --study reports/studies/ct_interp_variants_gtinit.yaml --out DIR --jobs 2
#   /usr/bin/python3 reports/report/mc_consistency.py --study DIR --gpeio build/tools/gpeio --accuracy --align posyaw-first --out reports/results/ct_fine_grid/interp_gtinit.md
name: ct_interp_variants_gtinit
description: CT-IMU defaults on 10 s poster, 8 seeds, ground-truth start
scenes: [poster]
duration_s: 10
methods: [ct-imu]
seeds: {first: 1, count: 8}
input: ideal
init: gt
set:
  # pinned: the 1e-3 gauge prior the committed results were measured with (reports/backend/gauge_prior.md)
  backend.init_sigma_position: 1e-3
  backend.init_sigma_yaw: 1e-3
  backend.static_sigma_accel: 0  # pinned: independent tilt and bias priors at a static start, as measured
  backend.qc_adaptive_lag_s: 0  # pinned: the knot spacing as the adaptive Qc's lag, as measured
  # pinned: measured without the per-landmark sharing
  backend.ct_interp_shared: 0
timeout_s: 1200
diverge_threshold_m: 5
