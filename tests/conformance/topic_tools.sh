#!/usr/bin/env bash
# autotrans topic pub/echo/hz/list across processes, the late joiner of a latched
# topic, and the bad-input paths.
source "$(dirname "$0")/lib.sh"

# pub -> echo, field for field.
"$AUTOTRANS" topic echo uav0/goal -n 1 > "$WORK/goal.yaml" 2> "$WORK/echo.err" &
echo_pid=$!
sleep 1
check "pub exits 0" "$AUTOTRANS" topic pub goal '{payload_position: {x: 1.5, y: -2.25, z: 1.0}, yaw: 0.125}'
wait $echo_pid || true
check "echo printed the published x" grep -q "x: 1.5" "$WORK/goal.yaml"
check "echo printed the published y" grep -q "y: -2.25" "$WORK/goal.yaml"
check "echo printed the published yaw" grep -q "yaw: 0.125" "$WORK/goal.yaml"
check "header seq is stamped" grep -q "seq: 1" "$WORK/goal.yaml"

# Latched topics: a reader that joins after the sample was written still gets it.
"$AUTOTRANS" topic pub uav0/trajectory '{status: PLAN_FAILED, reason: "late joiner test"}' --rate 0.05 \
  2> "$WORK/latched.err" &
pub_pid=$!
sleep 2
timeout 5 "$AUTOTRANS" topic echo uav0/trajectory -n 1 > "$WORK/late.yaml" || true
check "late joiner received the latched trajectory" grep -q 'reason: "late joiner test"' "$WORK/late.yaml"

# topic list sees the latched writer with its type.
"$AUTOTRANS" topic list --wait 2 > "$WORK/list.txt"
check "topic list shows uav0/trajectory from the contract" \
  grep -qE '^uav0/trajectory +autotrans::msg::Trajectory +1 .* yes' "$WORK/list.txt"
kill -INT $pub_pid; wait $pub_pid || true

# hz measures a 50 Hz publisher within 10 %.
"$AUTOTRANS" topic pub uav0/motor_command '{rotor_speeds: [100, 100, 100, 100]}' --rate 50 2>/dev/null &
pub_pid=$!
"$AUTOTRANS" topic hz uav0/motor_command --duration 4 > "$WORK/hz.txt"
kill -INT $pub_pid; wait $pub_pid || true
rate=$(grep -oE 'average rate [0-9.]+' "$WORK/hz.txt" | tail -n 1 | awk '{print $3}')
check "hz measured ${rate:-nothing} Hz for 50 Hz" python3 -c "import sys; r=float('${rate:-0}'); sys.exit(0 if abs(r-50)<5 else 1)"

# A closed output ends echo, as it ends Unix tools: `echo | head -n 1` returns once head
# has its line, with status 0 (not 124: killed by timeout after 20 s), and leaves no
# shared memory. A fast topic ends it at the next write, a silent one (the next
# trajectory comes in 20 s) when it notices the pipe closed.
"$AUTOTRANS" topic pub uav0/motor_command '{rotor_speeds: [7, 7, 7, 7]}' --rate 50 2>/dev/null &
pub_pid=$!
"$AUTOTRANS" topic pub uav0/trajectory '{status: PLAN_FAILED, reason: "closed output test"}' --rate 0.05 \
  2>/dev/null &
latched_pid=$!
for topic in uav0/motor_command uav0/trajectory; do
  started=$(date +%s.%N)
  status=0
  timeout 20 "$AUTOTRANS" topic echo $topic 2> "$WORK/head.err" | head -n 1 > "$WORK/head.out" || status=${PIPESTATUS[0]}
  took=$(python3 -c "print(f'{$(date +%s.%N) - $started:.1f}')")
  check "echo $topic | head -n 1: head got its line" grep -q -- '---' "$WORK/head.out"
  check "echo $topic | head -n 1: echo exits 0 (got $status)" test "$status" -eq 0
  check "echo $topic | head -n 1: ends within 10 s (took $took s)" python3 -c "import sys; sys.exit(0 if $took < 10 else 1)"
done
status=0
timeout 20 "$AUTOTRANS" topic hz uav0/motor_command 2> "$WORK/head.err" | head -n 1 > "$WORK/head.out" || status=${PIPESTATUS[0]}
check "hz | head -n 1: hz exits 0 (got $status)" test "$status" -eq 0
kill -INT $pub_pid $latched_pid; wait $pub_pid $latched_pid || true
check "no shared memory left after the closed outputs" test -z "$(dds_shm_files)"

# Bad input: unknown topic lists the known ones; bad YAML names the field and line.
status=0; "$AUTOTRANS" topic echo uav0/stat 2> "$WORK/unknown.err" || status=$?
check "echo on an unknown topic exits 2" test $status -eq 2
check "the error lists the known topics" grep -q "uav0/state  (VehicleState)" "$WORK/unknown.err"
status=0; "$AUTOTRANS" topic pub goal $'payload_position:\n  x: 1\n  w: 2' 2> "$WORK/badfield.err" || status=$?
check "pub with an unknown field exits 2" test $status -eq 2
check "the error names field and line" grep -q "command line:3: 'payload_position.w': unknown field" "$WORK/badfield.err"
status=0; "$AUTOTRANS" topic pub state '{quad_attitude: {w: 0.5}}' 2> "$WORK/range.err" || status=$?
check "pub of an invalid sample exits 2 before publishing" test $status -eq 2
printf 'vehicle: uav0\ndomain_id: 0\nclok: sim\n' > "$WORK/bad_runtime.yaml"
status=0; "$AUTOTRANS" topic list --runtime-config "$WORK/bad_runtime.yaml" 2> "$WORK/badcfg.err" || status=$?
check "a mistyped runtime key exits 2" test $status -eq 2
check "the error names file, line and key" grep -q "bad_runtime.yaml:3: 'clok': unknown parameter (did you mean 'clock'?)" "$WORK/badcfg.err"
finish
