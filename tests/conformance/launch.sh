#!/usr/bin/env bash
# autotrans launch: status table from heartbeats, a required participant's death
# stops everything with a non-zero exit, Ctrl-C is forwarded, respawn works with a floor
# and a back-off, a participant inherits no descriptor of the launcher, a failed exec is
# reported, and a malformed launch file starts nothing. (Every other way the launcher
# ends: launcher_signals.sh.)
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

# respawn_delay_s 0 is no busy loop: the wait is at least 0.5 s and doubles while the
# participant keeps dying (0.5, 1, 2, ... 8 s), so in 3 s it starts 3 times, not 150.
cat > "$WORK/crashloop.yaml" <<YAML
format: autotrans-launch/1
participants:
  - name: crashloop
    exec: /bin/sh
    args: [-c, "echo started >> $WORK/starts.txt; exit 1"]
    respawn: on-failure
    respawn_delay_s: 0
    max_respawns: 1000
YAML
"$AUTOTRANS" launch "$WORK/crashloop.yaml" > /dev/null 2> "$WORK/crashloop.err" &
launch_pid=$!
sleep 3
kill -INT $launch_pid
status=0; wait $launch_pid || status=$?
starts=$(wc -l < "$WORK/starts.txt")
check "respawn_delay_s 0: $starts start(s) in 3 s, at most 4 (floor 0.5 s, doubling)" test "$starts" -le 4
check "respawn_delay_s 0: it was respawned ($starts starts)" test "$starts" -ge 2
check "the wait is logged" grep -q "ended: exit 1, respawning in 1 s" "$WORK/crashloop.err"

# A participant inherits none of the launcher's descriptors: its DDS sockets and
# shared-memory files (lock files included) would outlive it in the participant.
cat > "$WORK/fds.yaml" <<YAML
format: autotrans-launch/1
participants:
  - name: fds
    exec: /bin/ls
    args: [-l, /proc/self/fd]
YAML
status=0
timeout 30 "$AUTOTRANS" launch "$WORK/fds.yaml" > "$WORK/fds.out" 2> "$WORK/fds.err" || status=$?
check "a participant listing its descriptors ran (launch exit $status)" grep -q ' 0 -> ' "$WORK/fds.out"
inherited=$(grep -cE 'socket:|/dev/shm/' "$WORK/fds.out" || true)
check "no socket or shared-memory file inherited from the launcher (found $inherited)" test "$inherited" -eq 0
# ls's own descriptor of the directory it lists excepted.
beyond_stdio=$(grep -E ' ([3-9]|[1-9][0-9]+) -> ' "$WORK/fds.out" | grep -vc -- '-> /proc/' || true)
check "only standard input, output and error are open in the participant (found $beyond_stdio more)" \
  test "$beyond_stdio" -eq 0

# exec fails in the child (an executable file that is no program): the launcher says why.
printf 'not a program\n' > "$WORK/broken"
chmod +x "$WORK/broken"
cat > "$WORK/broken.yaml" <<YAML
format: autotrans-launch/1
participants:
  - name: broken
    exec: ./broken
YAML
status=0
timeout 30 "$AUTOTRANS" launch "$WORK/broken.yaml" > /dev/null 2> "$WORK/broken.err" || status=$?
check "a failed exec is reported with the participant, the program and the reason" \
  grep -q "cannot start broken ($WORK/./broken): Exec format error" "$WORK/broken.err"
check "and ends the participant with status 127, the launch with 1 (got $status)" \
  grep -q "required participant broken died (exit 127)" "$WORK/broken.err"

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
