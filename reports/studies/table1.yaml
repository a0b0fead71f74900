# Table-I-style accuracy of both twins on the shipped scenes, ideal feature tracks (ground-truth
# projections + 0.5 px noise at asynchronous times), DAVIS IMU noise, automatic initialisation.
# 10 s per run (a short CI budget; longer runs: raise duration_s), 3 seeds,
# 100 landmarks per scene (the scenes' default is 200).
#   GPEIO_SHARED_DATA=../shared/data gpeio montecarlo --study reports/studies/table1.yaml --out DIR --jobs 2
#   gpeio report DIR --out DIR/report
# (The committed 25-seed version of this table is reports/results/consistency25.)
name: table1
description: CT-IMU vs GP-IMU per scene, ideal tracks, DAVIS IMU noise
scenes: [shapes, poster, boxes, room]
duration_s: 10
methods: [ct-imu, gp-imu]
seeds: {first: 1, count: 3}
input: ideal
set:
  tracks.num_landmarks: 100
timeout_s: 1200
diverge_threshold_m: 5
