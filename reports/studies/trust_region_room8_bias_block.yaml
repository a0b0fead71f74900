# GP-IMU's start on the room flight (reports/backend/trust_region.md): with trust
# region 1e8 its orientation NEES is 9.6-10.1 in the first 10 s and 5.2-5.9 later. Is it the
# projection factors' bias block of the first 3 s (gp_visual_bias_jacobian_start_s)? GP-IMU,
# room, 40 s, 8 seeds, ideal tracks, default back-end except that window: 0 (no bias block) or
# 1.5 s. The reference is trust_region_room8.yaml (3 s, the default).
#   GPEIO_SHARED_DATA=../shared/data gpeio montecarlo --study reports/studies/trust_region_room8_bias_block.yaml --out DIR --jobs 2
#   reports/regenerate.sh trust_region_room8_bias_block   (runs it, then the `report:` commands below)
name: trust_region_room8_bias_block
description: the room flight (40 s), GP-IMU, 8 seeds, projection-factor bias block for 0 or 1.5 s
scenes: [room]
duration_s: 40
methods: [gp-imu]
seeds: {first: 1, count: 8}
input: ideal
sweeps:
  backend.gp_visual_bias_jacobian_start_s: [0, 1.5]
timeout_s: 1800
diverge_threshold_m: 5
report:  # the commands that make the committed tables (DIR: the study folder; reports/studies/README.md)
  - '/usr/bin/python3 reports/report/mc_consistency.py --study "$DIR" --gpeio "$GPEIO" --accuracy --out "$RESULTS/trust_region/room8_bias_block.md"'
