# Fields of `gpeio eval`'s printed table, for the track diagnosis scripts (source this file).
# eval_row TEXT: "mean_percent rot_rms_deg nees_pos nees_ori" of one run's eval output
# (configured-alignment row; the single-run NEES line).
eval_row() {
  local mean rot nees
  mean=$(echo "$1" | awk '/configured alignment/ {print $7; exit}')
  rot=$(echo "$1" | awk '/configured alignment/ {print $8; exit}')
  nees=$(echo "$1" | sed -n 's/.*NEES (single run.*position \([0-9.]*\).*orientation \([0-9.]*\).*/\1 \2/p')
  echo "$mean $rot $nees"
}
# eval_rms TEXT: the configured alignment's RMS position error (m).
eval_rms() { echo "$1" | awk '/configured alignment/ {print $3; exit}'; }
