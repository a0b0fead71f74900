# The default back-end on the room flight over 8 seeds, the reference of
# parallax_prior_room8.yaml: both twins, room, 40 s, ideal tracks.
#   GPEIO_SHARED_DATA=../shared/data gpeio montecarlo --study reports/studies/room8_default.yaml --out DIR --jobs 2
#   /usr/bin/python3 reports/report/mc_consistency.py --study DIR --gpeio build/tools/gpeio --accuracy --out reports/results/fej/room8_default.md
#   /usr/bin/python3 reports/report/gauge_decomp.py "DIR/runs/room_<method>_s*" --times 10 20 39
name: room8_default
description: the room flight (40 s), both twins, 8 seeds, default back-end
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
timeout_s: 1800
diverge_threshold_m: 5
