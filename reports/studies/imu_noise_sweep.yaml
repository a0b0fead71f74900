# IMU-noise sweep: both twins on the poster scene (real ECD poster_6dof motion), ideal tracks,
# all four IMU densities scaled 0.5x to 8x the DAVIS (MPU-6150 datasheet) values; the estimator
# is told the true noise (imu.yaml). 8 s per run, 2 seeds.
#   GPEIO_SHARED_DATA=../shared/data gpeio montecarlo --study reports/studies/imu_noise_sweep.yaml --out DIR --jobs 2
#   reports/regenerate.sh imu_noise_sweep   (runs it, then the `report:` commands below)
name: imu_noise_sweep
description: accuracy and NEES vs IMU noise scale (0.5x-8x DAVIS), both twins
scenes: [poster]
duration_s: 8
methods: [ct-imu, gp-imu]
seeds: {first: 1, count: 2}
input: ideal
sweeps:
  imu_noise_scale: [0.5, 1, 2, 4, 8]
set:
  tracks.num_landmarks: 100
timeout_s: 1200
diverge_threshold_m: 5
report:  # the commands that make the committed tables (DIR: the study folder; reports/studies/README.md)
  - '"$GPEIO" report "$DIR" --out "$RESULTS/imu_noise_sweep"'
  - '/usr/bin/python3 reports/report/mc_consistency.py --study "$DIR" --gpeio "$GPEIO" --accuracy --align posyaw-first --out "$RESULTS/imu_noise_sweep/consistency_posyaw_first.md"'
