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
# The heartbeat of the reader (`topic echo uav0/state`) counts the 10 drops. Seen once in
# CI (2026-12-20): the monitor started first never showed that heartbeat within 5 s, while
# every other check passed. What the monitor did see is printed for the next time, and a
# second monitor, started now, is asked as well: the count must reach one of them.
rejected_heartbeat() {
  wait_for_text "$WORK/health.yaml" 'samples_rejected: 10$' 5 && return 0
  echo "first monitor: participants and rejected counts seen:"
  grep -E '^(participant|samples_rejected):' "$WORK/health.yaml" | paste - - | sort | uniq -c | tail -n 8
  timeout 8 "$AUTOTRANS" topic echo health -n 20 > "$WORK/health2.yaml" 2>/dev/null || true
  grep -q 'samples_rejected: 10$' "$WORK/health2.yaml"
}
check "heartbeat of the reader counts 10 rejected" rejected_heartbeat
drops=$(grep -c "dropped a sample" "$WORK/state.err" || true)
check "drops logged at most once per second ($drops lines for 10 drops in 0.2 s)" test "$drops" -le 2 -a "$drops" -ge 1
check "the log names the field" grep -q "non-finite payload_velocity.z" "$WORK/state.err"
kill -INT $echo_pid; wait $echo_pid || true
finish
