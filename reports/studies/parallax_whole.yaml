# Keeping low-parallax landmarks out of the marginalization prior on whole sequences:
# both twins on poster and boxes (59.5 s) and the room flight (40 s), 2 seeds, ideal tracks,
# default back-end except backend.marginalize_min_parallax_deg (0 = off, the default; 20; 30).
# Report: reports/backend/fej.md (yaw: reports/report/gauge_decomp.py on the run folders).
#   GPEIO_SHARED_DATA=../shared/data gpeio montecarlo --study reports/studies/parallax_whole.yaml --out DIR --jobs 2
#   /usr/bin/python3 reports/report/mc_consistency.py --study DIR --gpeio build/tools/gpeio --accuracy --out reports/results/fej/parallax_whole.md
name: parallax_whole
description: whole poster, boxes and room, both twins, 2 seeds, min parallax 0 / 20 / 30 deg
scenes: [poster, boxes, room]
duration_s: {poster: 59.5, boxes: 59.5, room: 40}
methods: [ct-imu, gp-imu]
seeds: {first: 1, count: 2}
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
  backend.initial_trust_region_radius: 1e4  # Ceres' default radius, the solver of the committed results
sweeps:
  backend.marginalize_min_parallax_deg: [0, 20, 30]
timeout_s: 1800
diverge_threshold_m: 5
