# The first knot's accelerometer-bias prior against the simulated bias (
# reports/backend/trust_region.md): the scenes fix the true initial accelerometer bias
# (shapes [0.05, -0.03, 0.08] m/s^2, about 0.3 sigma of the default 0.2 prior per axis), so over
# noise seeds the truth is not drawn from the prior and a poorly observed bias can make the
# covariance loose. Both twins on every shipped scene, 10 s, 8 seeds (consistency25's first 8),
# ideal tracks, init_sigma_ba 0.05 instead of 0.2. The reference is consistency25's seeds 1-8.
#   GPEIO_SHARED_DATA=../shared/data gpeio montecarlo --study reports/studies/bias_prior.yaml --out DIR --jobs 2
#   reports/regenerate.sh bias_prior   (runs it, then the `report:` commands below)
name: bias_prior
description: both twins x 4 scenes x 8 seeds, 10 s, accelerometer-bias prior 0.05 m/s^2
scenes: [shapes, poster, boxes, room]
duration_s: 10
methods: [ct-imu, gp-imu]
seeds: {first: 1, count: 8}
input: ideal
set:
  backend.init_sigma_ba: 0.05
timeout_s: 1200
diverge_threshold_m: 5
report:  # the commands that make the committed tables (DIR: the study folder; reports/studies/README.md)
  - '/usr/bin/python3 reports/report/mc_consistency.py --study "$DIR" --gpeio "$GPEIO" --accuracy --out "$RESULTS/trust_region/bias_prior.md"'
