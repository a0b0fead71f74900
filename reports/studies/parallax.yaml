# Keeping low-parallax landmarks out of the marginalization prior (issue 5): both twins on every
# shipped scene, 10 s, 8 seeds, ideal tracks, DAVIS IMU noise, automatic initialisation,
# default back-end except backend.marginalize_min_parallax_deg (0 = off, the default).
# Report: reports/backend/fej.md.
#   GPEIO_SHARED_DATA=../shared/data gpeio montecarlo --study reports/studies/parallax.yaml --out DIR --jobs 2
#   /usr/bin/python3 reports/report/mc_consistency.py --study DIR --gpeio build/tools/gpeio --accuracy --out reports/results/fej/parallax.md
name: parallax
description: low-parallax landmarks stay in the window, both twins x 4 scenes x 8 seeds, 10 s
scenes: [shapes, poster, boxes, room]
duration_s: 10
methods: [ct-imu, gp-imu]
seeds: {first: 1, count: 8}
input: ideal
set:
  # pinned: the 1e-3 gauge prior, the default before 2026-12-23 (reports/backend/gauge_prior.md)
  backend.init_sigma_position: 1e-3
  backend.init_sigma_yaw: 1e-3
  backend.static_sigma_accel: 0  # pinned: independent tilt and bias priors at a static start (before 2026-12-23)
  backend.qc_adaptive_lag_s: 0  # pinned: the knot spacing, the default before session 14's end
  # pinned to the CT-IMU defaults of the measurement (before 2026-12-22: fixed Qc, pixel noise only)
  backend.qc_adaptive: 0
  backend.ct_interp_uncertainty: 0
  backend.initial_trust_region_radius: 1e4  # the default before session 12: reproduces the committed results
sweeps:
  backend.marginalize_min_parallax_deg: [0, 20]
timeout_s: 1200
diverge_threshold_m: 5
