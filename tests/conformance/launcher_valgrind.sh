#!/usr/bin/env bash
# The launcher under valgrind (memcheck): no error in its whole life, its end included,
# when its node's last heartbeat reaches the health table from the node's destructor (the
# table must outlive the node). Skipped where valgrind is not installed.
source "$(dirname "$0")/lib.sh"
if ! command -v valgrind > /dev/null; then
  echo "SKIP: valgrind is not installed (apt-get install valgrind): the launcher's memory use is not checked"
  exit 77
fi
if [ -n "${ASAN_OPTIONS:-}" ]; then
  echo "SKIP: an AddressSanitizer build (valgrind cannot run it); the plain build runs this test"
  exit 77
fi
cat > "$WORK/launch.yaml" <<YAML
format: autotrans-launch/1
participants:
  - name: motors
    exec: autotrans
    args: [topic, pub, motor_command, "{rotor_speeds: [3, 3, 3, 3]}", --rate, "20"]
YAML
valgrind --log-file="$WORK/valgrind.txt" "$AUTOTRANS" launch "$WORK/launch.yaml" --status-period 1 \
  > "$WORK/launch.out" 2> "$WORK/launch.err" &
launcher=$!
# Slow under valgrind: wait until the table shows the participant's heartbeats (and the
# launcher's own have reached the table too).
wait_for_text "$WORK/launch.out" '^motors +[0-9]+ up +running' 180 || true
check "the launcher ran under valgrind and saw the participant's heartbeats" \
  grep -qE '^motors +[0-9]+ up +running' "$WORK/launch.out"
sleep 2
kill -INT $launcher
status=0; wait $launcher || status=$?
check "the launcher exits 0 (got $status)" test $status -eq 0
errors=$(grep -oE 'ERROR SUMMARY: [0-9]+' "$WORK/valgrind.txt" | awk '{print $3}')
check "valgrind checked it to the end" test -n "$errors"
invalid=$(grep -cE 'Invalid (read|write|free)' "$WORK/valgrind.txt" || true)
check "no invalid read, write or free ($invalid)" test "$invalid" -eq 0
check "no memcheck error at all (${errors:-?})" test "${errors:-1}" -eq 0
if [ "${errors:-1}" != 0 ]; then grep -m1 -A14 -E '^==[0-9]+== [A-Z][a-z]+ .*(of size|uninitialised|Invalid|Mismatched)' "$WORK/valgrind.txt" || true; fi
finish
