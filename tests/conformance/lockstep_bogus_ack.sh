#!/usr/bin/env bash
# A stranger's acknowledgement cannot derail lockstep: during a run it sends one StepAck
# in the filter's name for step 10^9 claiming sample 10^12 on external_forces. Before
# the master checked acknowledgements, that marked every later step of the filter
# answered (its outputs no longer waited for) and put the bogus sequence number into
# every clock (each later step of the controller waited its timeout). The master now
# refuses it twice over: the step was never sent, and the acknowledgement does not come
# from the process that announced the filter. Asserts: the run
# completes every step, it is bit-identical to an undisturbed run, and the master says
# it ignored the acknowledgement.
source "$(dirname "$0")/lib.sh"
FIXTURE="$BIN/lockstep_fixture"
cat > "$WORK/runtime.yaml" <<'YAML'
lockstep_timeout_s: 2.0
YAML
run() {  # run LOG [stranger]
  "$FIXTURE" filter --clock sim --lockstep --log-level warn --runtime-config "$WORK/runtime.yaml" &
  local filter=$!
  "$FIXTURE" controller --clock sim --lockstep --log-level warn --runtime-config "$WORK/runtime.yaml" &
  local controller=$!
  # 40000 steps (about 20 s here): the stranger, started 1 s in, has time to be matched
  # and acknowledged within the run (with 20000, a fresh-clone CI run once ended first).
  "$FIXTURE" plant --steps 40000 --log "$1" --log-level warn > "$1.out" 2>&1 &
  local plant=$!
  if [ "${2:-}" = stranger ]; then
    sleep 1
    "$FIXTURE" bogus_ack > "$1.stranger" 2>&1 || true
  fi
  local status=0
  timeout 300 tail --pid=$plant -f /dev/null || true
  wait $plant || status=$?
  kill -INT $filter $controller 2>/dev/null || true
  wait $filter $controller 2>/dev/null || true
  cat "$1.out"
  return $status
}
check "undisturbed run completes every step" run "$WORK/clean.csv"
start=$SECONDS
check "run with the stranger's acknowledgement completes every step" run "$WORK/attacked.csv" stranger
check "... within 120 s of wall time ($((SECONDS - start)) s)" test $((SECONDS - start)) -le 120
check "the stranger's acknowledgement was sent during the run ($(cat "$WORK/attacked.csv.stranger"))" grep -q "bogus acknowledgement sent$" "$WORK/attacked.csv.stranger"
check "the master says it ignored it" grep -q "ignored an acknowledgement of step 1000000000 for uav0/filter from [0-9a-f:]*; not the member's process" "$WORK/attacked.csv.out"
check "the two runs are bit-identical" cmp -s "$WORK/clean.csv" "$WORK/attacked.csv"
finish
