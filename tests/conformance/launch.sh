#!/usr/bin/env bash
# autotrans launch: status table from heartbeats, a required participant's death
# stops everything with a non-zero exit, Ctrl-C is forwarded, respawn works, and a
# malformed launch file starts nothing.
source "$(dirname "$0")/lib.sh"

cat > "$WORK/dies.yaml" <<YAML
format: autotrans-launch/1
participants:
  - name: motors
    exec: autotrans
    args: [topic, pub, motor_command, "{rotor_speeds: [1, 2, 3, 4]}", --rate, "20"]
  - name: flaky
    exec: /bin/sh
    args: [-c, "sleep 5; exit 3"]
YAML
status=0
timeout 30 "$AUTOTRANS" launch "$WORK/dies.yaml" --status-period 1 > "$WORK/dies.out" 2> "$WORK/dies.err" || status=$?
check "launch exits 1 when a required participant dies (got $status)" test $status -eq 1
check "the death is reported" grep -q "required participant flaky died (exit 3)" "$WORK/dies.err"
grep -A2 '^PARTICIPANT' "$WORK/dies.out" | tail -n 3
check "the table shows motors running and publishing ~20/s" grep -qE '^motors +[0-9]+ up +running +0 +(1[89]|2[01])\.[0-9]' "$WORK/dies.out"
check "no participant outlives the launch" test -z "$(pgrep -f 'rotor_speeds: \[1, 2, 3, 4\]' || true)"

cat > "$WORK/respawn.yaml" <<YAML
format: autotrans-launch/1
participants:
  - name: once
    exec: /bin/sh
    args: [-c, "exit 1"]
    respawn: on-failure
    respawn_delay_s: 0.2
    max_respawns: 2
YAML
status=0
timeout 30 "$AUTOTRANS" launch "$WORK/respawn.yaml" --status-period 0.5 > /dev/null 2> "$WORK/respawn.err" || status=$?
check "respawned twice, then failed" test "$(grep -c 'ended: exit 1, respawning' "$WORK/respawn.err")" -eq 2
check "and the launch exited 1" test $status -eq 1

cat > "$WORK/long.yaml" <<YAML
format: autotrans-launch/1
participants:
  - name: motors
    exec: autotrans
    args: [topic, pub, motor_command, "{rotor_speeds: [5, 6, 7, 8]}", --rate, "20"]
YAML
"$AUTOTRANS" launch "$WORK/long.yaml" > /dev/null 2> "$WORK/long.err" &
launch_pid=$!
sleep 3
kill -INT $launch_pid
status=0; wait $launch_pid || status=$?
check "Ctrl-C: launch exits 0 (got $status)" test $status -eq 0
check "Ctrl-C reached the participant" test -z "$(pgrep -f 'rotor_speeds: \[5, 6, 7, 8\]' || true)"
check "no shared-memory files left" test -z "$(dds_shm_files)"

cat > "$WORK/bad.yaml" <<YAML
format: autotrans-launch/1
participants:
  - name: motors
    exec: autotrans
    args: [topic, list]
  - name: nmpc
    exec: autotrans
    respwan: always
YAML
status=0
"$AUTOTRANS" launch "$WORK/bad.yaml" > "$WORK/bad.out" 2> "$WORK/bad.err" || status=$?
check "a malformed launch file exits 2" test $status -eq 2
check "the error names participant, field and line" grep -q "bad.yaml:8: 'participant 'nmpc'.respwan': unknown field" "$WORK/bad.err"
check "nothing was started" test ! -s "$WORK/bad.out"
finish
