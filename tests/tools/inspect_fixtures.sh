#!/usr/bin/env bash
# Runs `gpeio inspect` on every shared fixture and checks the counts it prints.
# Usage: inspect_fixtures.sh GPEIO DEFAULT_DATA_DIR. Exit 77 (skip) when the data is absent.
set -u
gpeio="$1"
data="${GPEIO_SHARED_DATA:-$2}"
if [ ! -d "$data" ]; then echo "shared data not found at $data: skipping"; exit 77; fi
fail=0
expect() {  # path pattern
  out="$("$gpeio" inspect "$1" 2>&1)" || { echo "FAIL: gpeio inspect $1 exited non-zero:"; echo "$out"; fail=1; return; }
  if ! grep -q -- "$2" <<<"$out"; then echo "FAIL: gpeio inspect $1 does not print '$2':"; echo "$out"; fail=1; fi
}
for s in boxes_rotation boxes_translation dynamic_rotation dynamic_translation \
         poster_rotation poster_translation shapes_rotation shapes_translation; do
  expect "$data/ecd/slices/$s" "30000"
done
expect "$data/ecd/trajectories/poster_6dof.csv" "11610"
expect "$data/euroc/V1_02_medium" "7999"
expect "$data/euroc/V1_02_medium/mav0/state_groundtruth_estimate0/data.csv" "16702"
expect "$data/real/davis346_lab.aedat4" "events: 117667 (ON 61.5%)"
expect "$data/real/davis346_lab.bag" "/dvs/imu sensor_msgs/Imu: 130 messages"
exit $fail
