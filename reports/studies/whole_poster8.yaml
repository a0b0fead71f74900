# Whole poster (59.5 s, the real ECD poster_6dof motion), both twins, 8 seeds, ideal tracks,
# default settings (reports/backend/gauge_prior.md): whole-sequence consistency with
# the pinned gauge (init_sigma 1e-5), where whole_sequences has 2 seeds.
#   GPEIO_SHARED_DATA=../shared/data gpeio montecarlo --study reports/studies/whole_poster8.yaml --out DIR --jobs 2
#   reports/regenerate.sh whole_poster8   (runs it, then the `report:` commands below)
name: whole_poster8
description: whole poster, both twins, 8 seeds, defaults
scenes: [poster]
duration_s: 59.5
methods: [ct-imu, gp-imu]
seeds: {first: 1, count: 8}
input: ideal
timeout_s: 1800
diverge_threshold_m: 5
report:  # the commands that make the committed tables (DIR: the study folder; reports/studies/README.md)
  - '/usr/bin/python3 reports/report/mc_consistency.py --study "$DIR" --gpeio "$GPEIO" --accuracy --align posyaw-first --out "$RESULTS/gauge_prior/whole_poster8.md"'
