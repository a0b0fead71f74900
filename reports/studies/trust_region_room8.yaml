# Levenberg-Marquardt's initial trust region 1e8 instead of Ceres' 1e4 on the room flight over 8
# seeds (reports/backend/trust_region.md): both twins, room, 40 s, ideal tracks. The reference is
# room8_default.yaml (the same seeds).
#   GPEIO_SHARED_DATA=../shared/data gpeio montecarlo --study reports/studies/trust_region_room8.yaml --out DIR --jobs 2
#   /usr/bin/python3 reports/report/mc_consistency.py --study DIR --gpeio build/tools/gpeio --accuracy --out reports/results/trust_region/room8.md
#   /usr/bin/python3 reports/report/gauge_decomp.py "DIR/runs/room_<method>_s*" --times 10 20 39
name: trust_region_room8
description: the room flight (40 s), both twins, 8 seeds, initial trust region 1e8
scenes: [room]
duration_s: 40
methods: [ct-imu, gp-imu]
seeds: {first: 1, count: 8}
input: ideal
timeout_s: 1800
diverge_threshold_m: 5
set:
  # pinned: the 1e-3 gauge prior the committed results were measured with (reports/backend/gauge_prior.md)
  backend.init_sigma_position: 1e-3
  backend.init_sigma_yaw: 1e-3
  backend.static_sigma_accel: 0  # pinned: independent tilt and bias priors at a static start, as measured
  backend.qc_adaptive_lag_s: 0  # pinned: the knot spacing as the adaptive Qc's lag, as measured
  # pinned to the CT-IMU settings of the measurement (fixed Qc, pixel noise only)
  backend.qc_adaptive: 0
  backend.ct_interp_uncertainty: 0
  backend.initial_trust_region_radius: 1e8
