#!/usr/bin/env bash
# A member that leaves and comes back is a new process: a new DDS participant, whose
# writers are new writers (their sequence numbers start again at 1 and are counted
# apart from the old ones), and the run's summary says that determinism was lost.
#  1. Restarted quickly: while the plant pauses (6 s, 15 s under ASan) after step 2000, the filter is
#     killed (SIGKILL) and a new one starts, announcing itself before the master noticed
#     the loss (a process replacing a killed one takes up to about 3 s to be discovered). Before, the master took the new announcement for the old member and the
#     run reported "0 incomplete" as if nothing had happened.
#  2. Restarted late: killed during a 1 s pause, lost at its next due step (no heartbeat
#     for 3 s), a new filter started 5 s after the kill.
#  3. Stopped cleanly (SIGINT: it announces that it leaves), not restarted: the summary
#     names the leaving.
# In both the run finishes every step, and the new filter's outputs reach the controller
# (the plant reaches the target).
source "$(dirname "$0")/lib.sh"
FIXTURE="$BIN/lockstep_fixture"

run() {  # run NAME PAUSE_S RESTART_AFTER_S|never [SIGNAL]
  local name=$1 pause=$2 after=$3 signal=${4:-KILL}
  "$FIXTURE" filter --clock sim --lockstep --log-level warn > "$WORK/$name.filter1.out" 2>&1 &
  local filter=$!
  "$FIXTURE" controller --clock sim --lockstep --log-level warn > "$WORK/$name.controller.out" 2>&1 &
  local controller=$!
  "$FIXTURE" plant --steps "$STEPS" --optional filter --pause-at 2000 --pause-s "$pause" --log "$WORK/$name.csv" \
    --log-level warn > "$WORK/$name.out" 2>&1 &
  local plant=$!
  wait_for_text "$WORK/$name.out" "pausing after step" 30 || true
  kill -$signal $filter
  wait $filter 2>/dev/null || true
  local filter2=
  if [ "$after" != never ]; then
    sleep "$after"
    "$FIXTURE" filter --clock sim --lockstep --log-level warn > "$WORK/$name.filter2.out" 2>&1 &
    filter2=$!
  fi
  local status=0
  wait $plant || status=$?
  kill -INT $filter2 $controller 2>/dev/null || true
  wait $filter2 $controller 2>/dev/null || true
  cat "$WORK/$name.out"
  [ -n "$filter2" ] && head -n 5 "$WORK/$name.filter2.out" | sed 's/^/new filter: /'
  echo "$status" > "$WORK/$name.status"
}
near_target() {
  python3 - "$(tail -n 1 "$1")" <<'PY'
import sys
x, y, z = (float.fromhex(v) for v in sys.argv[1].split(",")[1:4])
err = ((x - 1) ** 2 + (y + 0.5) ** 2 + (z - 1) ** 2) ** 0.5
print(f"final error {err:.4f} m")
sys.exit(0 if err < 0.05 else 1)
PY
}

STEPS=8000
# Under AddressSanitizer a new process starts and is discovered several times slower:
# in CI (2026-12-21) the new filter was not heard of within the 6 s pause, and the
# master counted the member lost instead of rejoined.
QUICK_PAUSE=6
[ -n "${ASAN_OPTIONS:-}" ] && QUICK_PAUSE=15
run quick $QUICK_PAUSE 0.2
check "restarted quickly: every step logged" test "$(wc -l < "$WORK/quick.csv")" -eq 8000
check "the summary says determinism was lost: the filter rejoined as a new process" \
  grep -qE "not reproducible: uav0/filter rejoined at step 2000 \(a new process under the same name\)" "$WORK/quick.out"
check "the new filter's outputs closed the loop" near_target "$WORK/quick.csv"

# Long enough that the plant still runs when the new filter joins (5 s after the kill,
# up to 3 s to be discovered): with the filter gone, only the controller is due, and the
# plant runs tens of thousands of steps a second.
STEPS=400000
run late 1 5
check "restarted late: every step logged" test "$(wc -l < "$WORK/late.csv")" -eq 400000
check "the summary names the loss and the return" \
  grep -qE "not reproducible: uav0/filter was lost at step 20[0-9][0-9]; uav0/filter rejoined at step [0-9]+" "$WORK/late.out"
check "the new filter's outputs closed the loop" near_target "$WORK/late.csv"

STEPS=4000
run left 2 never INT
check "stopped cleanly: every step logged" test "$(wc -l < "$WORK/left.csv")" -eq 4000
check "the summary names the leaving" grep -qE "not reproducible: uav0/filter left at step 2000" "$WORK/left.out"
finish
