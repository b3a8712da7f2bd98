#!/usr/bin/env bash
# Lockstep membership when a member dies without announcing that it leaves (SIGKILL):
# the master drops it within its member timeout (3 s without a heartbeat) instead of
# waiting the 10 s step timeout at every step it is due. A required member's loss ends
# the run at once with a failure that names it; an optional one's lets the run finish,
# reported incomplete (exit 1) with the member named as lost.
source "$(dirname "$0")/lib.sh"
FIXTURE="$BIN/lockstep_fixture"

# SIGKILL of the filter 1.5 s into a run of 100000 steps (100 s simulated, about 20 s of
# wall time here): the plant's exit status and wall time go to files.
run_and_kill() {  # run_and_kill NAME [plant options...]
  local name=$1; shift
  "$FIXTURE" filter --clock sim --lockstep --log-level warn > "$WORK/$name.filter.out" 2>&1 &
  local filter=$!
  "$FIXTURE" controller --clock sim --lockstep --log-level warn > "$WORK/$name.controller.out" 2>&1 &
  local controller=$!
  local start=$SECONDS status=0
  ( sleep 1.5; kill -KILL $filter ) &
  timeout 200 "$FIXTURE" plant --steps 100000 --log "$WORK/$name.csv" --log-level warn "$@" > "$WORK/$name.out" 2>&1 ||
    status=$?
  echo "$status" > "$WORK/$name.status"
  echo $((SECONDS - start)) > "$WORK/$name.seconds"
  kill -INT $controller 2>/dev/null || true
  wait $controller 2>/dev/null || true
  cat "$WORK/$name.out"
}

run_and_kill required
check "required filter killed: the run ends with a failure naming it (exit $(cat "$WORK/required.status"))" bash -c \
  "[ \$(cat '$WORK/required.status') -eq 1 ] && grep -q 'required participant uav0/filter is gone' '$WORK/required.out'"
check "it ended within 30 s of wall time ($(cat "$WORK/required.seconds") s), not after thousands of step timeouts" \
  test "$(cat "$WORK/required.seconds")" -le 30
check "fewer than 100000 steps were logged" test "$(wc -l < "$WORK/required.csv")" -lt 100000

run_and_kill optional --optional filter
check "optional filter killed: the run finishes all 100000 steps" test "$(wc -l < "$WORK/optional.csv")" -eq 100000
check "reported incomplete (exit $(cat "$WORK/optional.status")) with the filter lost" bash -c \
  "[ \$(cat '$WORK/optional.status') -eq 1 ] && grep -q 'lost: uav0/filter' '$WORK/optional.out'"
check "within 100 s of wall time ($(cat "$WORK/optional.seconds") s)" test "$(cat "$WORK/optional.seconds")" -le 100
finish
