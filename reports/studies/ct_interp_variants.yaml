# CT-IMU with its defaults (adaptive Qc, interpolation covariance) on 10 s
# poster, 8 seeds (the consistency25 datasets of seeds 1-8), and one change at a time: the
# interpolation covariance x3, the adaptive Qc's PSD x2, its IMU history 0.1 s, a 60-knot
# window. The reference is consistency25.yaml's poster rows of seeds 1-8.
#   GPEIO_SHARED_DATA=../shared/data gpeio montecarlo --study reports/studies/ct_interp_variants.yaml --out DIR --jobs 2
#   reports/regenerate.sh ct_interp_variants   (runs it, then the `report:` commands below)
#   /usr/bin/python3 reports/report/nees_blocks.py --gpeio build/tools/gpeio --block 2 --align posyaw-first "DIR/runs/poster_ct-imu_*ct_interp_uncertainty=3*"
name: ct_interp_variants
description: CT-IMU defaults on 10 s poster, 8 seeds, one change at a time
scenes: [poster]
duration_s: 10
methods: [ct-imu]
seeds: {first: 1, count: 8}
input: ideal
sweep_mode: one_at_a_time
sweeps:
  backend.ct_interp_uncertainty: [3]
  backend.qc_adaptive_scale: [2]
  backend.qc_adaptive_window_s: [0.1]
  backend.window_knots: [60]
timeout_s: 1200
diverge_threshold_m: 5
report:  # the commands that make the committed tables (DIR: the study folder; reports/studies/README.md)
  - '/usr/bin/python3 reports/report/mc_consistency.py --study "$DIR" --gpeio "$GPEIO" --accuracy --align posyaw-first --out "$RESULTS/ct_fine_grid/interp_variants.md"'
