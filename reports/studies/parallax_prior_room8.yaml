# The room flight of reports/backend/fej.md (2 seeds) over 8 seeds instead of 2:
# both twins, room, 40 s, ideal tracks, default back-end except
# backend.marginalize_min_parallax_deg = 20 with the leaving observations dropped
# (low_parallax_into_prior = 0) or kept in the prior with inverse-depth landmarks (both = 1).
#   GPEIO_SHARED_DATA=../shared/data gpeio montecarlo --study reports/studies/parallax_prior_room8.yaml --out DIR --jobs 2
#   /usr/bin/python3 reports/report/mc_consistency.py --study DIR --gpeio build/tools/gpeio --accuracy --out reports/results/fej/parallax_prior_room8.md
#   /usr/bin/python3 reports/report/gauge_decomp.py "DIR/runs/room_<method>_<variant>_s*" --times 10 20 39
name: parallax_prior_room8
description: the room flight (40 s), both twins, 8 seeds, min parallax 20 deg, leaving observations dropped / into the prior with inverse depth
scenes: [room]
duration_s: 40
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
  backend.initial_trust_region_radius: 1e4  # Ceres' default radius, the solver of the committed results
  backend.marginalize_min_parallax_deg: 20
sweeps:
  backend.low_parallax_into_prior+backend.landmark_inverse_depth: [0, 1]
timeout_s: 1800
diverge_threshold_m: 5
