#!/usr/bin/env bash
# A foreign writer sends non-finite samples: the runtime-based reader drops every
# one of them, passes the valid ones, counts the drops in its heartbeat and logs
# at most once per second.
source "$(dirname "$0")/lib.sh"

"$AUTOTRANS" topic echo health > "$WORK/health.yaml" &
"$AUTOTRANS" topic echo uav0/state > "$WORK/state.yaml" 2> "$WORK/state.err" &
echo_pid=$!
sleep 1.5
check "raw writer delivered" "$BIN/raw_publisher" uav0/state 10 2
sleep 2.5
check "exactly the 2 valid samples passed" test "$(grep -c '^---' "$WORK/state.yaml")" -eq 2
check "no NaN reached the reader's output" test "$(grep -ci nan "$WORK/state.yaml")" -eq 0
check "heartbeat of the reader counts 10 rejected" wait_for_text "$WORK/health.yaml" 'samples_rejected: 10$' 5
drops=$(grep -c "dropped a sample" "$WORK/state.err" || true)
check "drops logged at most once per second ($drops lines for 10 drops in 0.2 s)" test "$drops" -le 2 -a "$drops" -ge 1
check "the log names the field" grep -q "non-finite payload_velocity.z" "$WORK/state.err"
kill -INT $echo_pid; wait $echo_pid || true
finish
