# CT-IMU with the adaptive WNOA Qc alone (qc_adaptive=1) on the consistency25 protocol: 4
# scenes x 25 seeds, 10 s, ideal tracks (the reference is consistency25.yaml's CT-IMU rows).
# A default candidate: on the default grid it makes the whole poster sequence accurate without
# a restart (ct_qc_adaptive_whole.yaml) and, its floor being the fixed Qc, leaves smooth
# motion as it was.
#   GPEIO_SHARED_DATA=../shared/data gpeio montecarlo --study reports/studies/ct_qc_adaptive25.yaml --out DIR --jobs 2
#   /usr/bin/python3 reports/report/mc_consistency.py --study DIR --gpeio build/tools/gpeio --accuracy --align posyaw-first --out reports/results/ct_fine_grid/qc_adaptive25.md
name: ct_qc_adaptive25
description: CT-IMU, adaptive Qc, 4 scenes x 25 seeds, 10 s, ideal tracks
scenes: [shapes, poster, boxes, room]
duration_s: 10
methods: [ct-imu]
seeds: {first: 1, count: 25}
input: ideal
set:
  # pinned: the 1e-3 gauge prior the committed results were measured with (reports/backend/gauge_prior.md)
  backend.init_sigma_position: 1e-3
  backend.init_sigma_yaw: 1e-3
  backend.static_sigma_accel: 0  # pinned: independent tilt and bias priors at a static start, as measured
  backend.qc_adaptive_lag_s: 0  # pinned: the knot spacing as the adaptive Qc's lag, as measured
  # pinned to the CT-IMU settings of the measurement (fixed Qc, pixel noise only)
  backend.ct_interp_uncertainty: 0
  backend.qc_adaptive: 1
timeout_s: 1200
diverge_threshold_m: 5
