# The whole poster sequence with solves ended by an absolute cost change (see
# absolute_tolerance.yaml; reports/backend/trust_region.md): GP-IMU, 59.5 s, 8 seeds, ideal
# tracks, function_tolerance 1e-12. The reference is trust_region_whole.yaml (the default).
#   GPEIO_SHARED_DATA=../shared/data gpeio montecarlo --study reports/studies/absolute_tolerance_poster8.yaml --out DIR --jobs 2
#   /usr/bin/python3 reports/report/mc_consistency.py --study DIR --gpeio build/tools/gpeio --accuracy --out reports/results/trust_region/absolute_tolerance_poster8.md
#   /usr/bin/python3 reports/report/gauge_decomp.py "DIR/runs/poster_gp-imu_absolute_cost_tolerance<v>_s*" --times 10 30 59
name: absolute_tolerance_poster8
description: whole poster, GP-IMU, 8 seeds, solves ended by an absolute cost change of 0.01 or 0.1
scenes: [poster]
duration_s: 59.5
methods: [gp-imu]
seeds: {first: 1, count: 8}
input: ideal
set:
  # pinned: the 1e-3 gauge prior the committed results were measured with (reports/backend/gauge_prior.md)
  backend.init_sigma_position: 1e-3
  backend.init_sigma_yaw: 1e-3
  backend.static_sigma_accel: 0  # pinned: independent tilt and bias priors at a static start, as measured
  backend.function_tolerance: 1e-12
sweeps:
  backend.absolute_cost_tolerance: [0.01, 0.1]
timeout_s: 1800
diverge_threshold_m: 5
