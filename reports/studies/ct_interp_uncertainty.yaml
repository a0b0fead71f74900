# CT-IMU with the adaptive WNOA Qc (qc_adaptive=1) and the WNOA interpolation's own covariance
# in the projection noise (ct_interp_uncertainty=1), 10 s, 4 scenes x 8 seeds (the
# consistency25 datasets of seeds 1-8). The reference is ct_qc_adaptive25.yaml's seeds 1-8.
#   GPEIO_SHARED_DATA=../shared/data gpeio montecarlo --study reports/studies/ct_interp_uncertainty.yaml --out DIR --jobs 2
#   /usr/bin/python3 reports/report/mc_consistency.py --study DIR --gpeio build/tools/gpeio --accuracy --align posyaw-first --out reports/results/ct_fine_grid/interp_uncertainty.md
name: ct_interp_uncertainty
description: CT-IMU, adaptive Qc + interpolation covariance, 4 scenes x 8 seeds, 10 s, ideal tracks
scenes: [shapes, poster, boxes, room]
duration_s: 10
methods: [ct-imu]
seeds: {first: 1, count: 8}
input: ideal
set:
  # pinned: the 1e-3 gauge prior the committed results were measured with (reports/backend/gauge_prior.md)
  backend.init_sigma_position: 1e-3
  backend.init_sigma_yaw: 1e-3
  backend.static_sigma_accel: 0  # pinned: independent tilt and bias priors at a static start, as measured
  backend.qc_adaptive_lag_s: 0  # pinned: the knot spacing as the adaptive Qc's lag, as measured
  # pinned: measured without the per-landmark sharing
  backend.ct_interp_shared: 0
  backend.qc_adaptive: 1
  backend.ct_interp_uncertainty: 1
timeout_s: 1200
diverge_threshold_m: 5
