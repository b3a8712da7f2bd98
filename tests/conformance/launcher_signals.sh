#!/usr/bin/env bash
# However `autotrans launch` ends, no participant and no shared-memory file of theirs
# outlives it: SIGINT; SIGINT with a hung participant (killed after the 5 s grace);
# SIGINT twice (the second kills at once); SIGTERM; SIGHUP (the terminal closed); and
# SIGKILL (nothing can be forwarded: the participants' parent-death signal stops them).
# A participant killed with SIGKILL cannot remove its shared memory: the launcher must.
source "$(dirname "$0")/lib.sh"

# Real participants using shared memory: a publisher and its data-sharing reader, and for
# INT-INT one deaf to SIGINT, SIGTERM and SIGHUP.
write_launch() {  # write_launch FILE [stubborn]
  cat > "$1" <<YAML
format: autotrans-launch/1
participants:
  - name: motors
    exec: autotrans
    args: [topic, pub, motor_command, "{rotor_speeds: [9, 9, 9, 9]}", --rate, "20"]
  - name: echo
    exec: autotrans
    args: [topic, echo, motor_command]
YAML
  if [ "${2:-}" = stubborn ]; then
    cat >> "$1" <<YAML
  - name: stubborn
    exec: /bin/sh
    args: [-c, "trap '' INT TERM HUP; while :; do sleep 0.2; done"]
YAML
  fi
}
# Waits up to SECONDS for every pid listed to be gone; prints those left.
wait_gone() {
  local seconds=$1; shift
  local end=$((SECONDS + seconds)) left
  while :; do
    left=""
    for pid in "$@"; do kill -0 "$pid" 2>/dev/null && left="$left $pid"; done
    [ -z "$left" ] && return 0
    [ $SECONDS -ge $end ] && { echo "$left"; return 1; }
    sleep 0.1
  done
}
# Waits up to SECONDS for /dev/shm to hold no Fast DDS file.
wait_shm_empty() {
  local end=$((SECONDS + $1))
  while [ -n "$(dds_shm_files)" ]; do
    [ $SECONDS -ge $end ] && return 1
    sleep 0.1
  done
}

# Each way: start, wait until the participants run (their heartbeats in the table), end
# the launcher that way, then look for what is left. "hung": the echo participant is
# stopped (SIGSTOP) first, so it can act on no signal but SIGKILL.
for way in INT INT-hung INT-INT-hung TERM HUP KILL; do
  file="$WORK/$way.yaml"
  expected=2
  if [ "$way" = INT-INT-hung ]; then write_launch "$file" stubborn; expected=3; else write_launch "$file"; fi
  "$AUTOTRANS" launch "$file" --status-period 0.5 > "$WORK/$way.out" 2> "$WORK/$way.err" &
  launcher=$!
  wait_for_text "$WORK/$way.out" '^echo +[0-9]+ up +running' 60 || true
  wait_for_text "$WORK/$way.out" '^motors +[0-9]+ up +running' 60 || true
  children=$(pgrep -P $launcher | tr '\n' ' ')
  check "$way: the launcher runs its $expected participants (pids: $children)" test "$(echo $children | wc -w)" -eq $expected
  check "$way: they use shared memory ($(dds_shm_files | wc -l) files)" test -n "$(dds_shm_files)"
  case $way in
    *-hung) kill -STOP "$(pgrep -P $launcher -f 'topic echo')" ;;
  esac
  signalled=$SECONDS
  case $way in
    INT-INT-hung) kill -INT $launcher; sleep 1; kill -INT $launcher ;;  # apart: signals pending together merge
    INT-hung) kill -INT $launcher ;;
    *) kill -$way $launcher ;;
  esac
  status=0; wait $launcher || status=$?
  took=$((SECONDS - signalled))
  case $way in
    KILL) check "$way: the launcher was killed (status $status)" test $status -eq 137 ;;
    *) check "$way: the launcher exits 0 (got $status)" test $status -eq 0 ;;
  esac
  case $way in
    INT-hung) check "$way: the hung participant was killed after the grace" grep -q "echo did not stop within 5 s; killing it" "$WORK/$way.err" ;;
    # Without the second signal the stubborn and the hung one would get 5 s of grace.
    INT-INT-hung) check "$way: the second signal ended the launch at once (${took} s after the first, grace 5 s)" test $took -lt 4 ;;
  esac
  gone=0; left=$(wait_gone 15 $children) || gone=$?
  check "$way: no participant is left within 15 s (left:${left:- none})" test $gone -eq 0
  empty=0; wait_shm_empty 15 || empty=$?
  check "$way: no shared-memory file is left within 15 s ($(dds_shm_files | wc -l) left)" test $empty -eq 0
  # Whatever was left must not spoil the next way.
  for pid in $children; do kill -KILL -$pid 2>/dev/null || true; done
  rm -f /dev/shm/fastrtps_* /dev/shm/sem.fastrtps_* /dev/shm/fast_datasharing* 2>/dev/null || true
done
finish
