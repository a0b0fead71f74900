# Sourced by the CI scripts: `stage NAME CMD...` runs CMD, prints its wall time, and on failure
# prints the times so far and exits with CMD's status; stage_summary prints them all.
_stage_lines=()
_stage_t0=$(date +%s)

_stage_print() {
  echo "[ci] ---- stage wall times ($(uptime | sed 's/.*load average/load average/')) ----" >&2
  for l in "${_stage_lines[@]}"; do echo "[ci] $l" >&2; done
  echo "[ci] total $(( $(date +%s) - _stage_t0 )) s" >&2
}

stage() {
  local name="$1"; shift
  local t0 rc=0
  t0=$(date +%s)
  echo "[ci] ==== stage $name: $* ====" >&2
  "$@" || rc=$?
  local dt=$(( $(date +%s) - t0 ))
  _stage_lines+=("$(printf '%-10s %5d s  %s' "$name" "$dt" "$([ $rc -eq 0 ] && echo ok || echo "FAILED (exit $rc)")")")
  echo "[ci] stage $name: ${dt} s, exit $rc" >&2
  if [ $rc -ne 0 ]; then
    _stage_print
    exit $rc
  fi
}

stage_summary() { _stage_print; }
