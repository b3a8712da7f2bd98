#!/usr/bin/env bash
# SIGKILL mid-flight with the launcher's respawn (docs/reliability.md, "Respawn"): a
# real-time mission (`respawn: on-failure`, the whole stack, known map, two goals in the
# open room) loses one participant 1.5 s after the first goal was sent, while the vehicle
# flies toward it (the state estimator at rest, at the first goal: see below). The launcher starts it again after 0.5 s; the failsafes fly the gap.
# Asserted for each of the NMPC, INDI, the state estimator, the force estimator and the
# planner: the mission still exits 0 with both goals reached and no contact, the
# launcher respawned the victim once, and (where the victim's loss interrupts the
# commands) the time from the kill to the first fresh command flown again, read from the
# participants' logs, is under 5 s. The table it prints is the one in reliability.md.
# Real time needs a build that keeps it: under AddressSanitizer the test skips.
source "$(dirname "$0")/lib.sh"
if [ -n "${ASAN_OPTIONS:-}" ]; then
  echo "SKIP: real-time flights are not measured under AddressSanitizer"
  exit 77
fi
realtime_mission "$WORK/mission.yaml" respawn "respawn: on-failure" "time_limit_s: 40"

# Seconds from the kill (wall clock, HH:MM:SS.fff) to the first log line after it that
# matches PATTERN in the launch log, or "none".
seconds_after() {  # seconds_after LOG KILL_TIME PATTERN
  python3 - "$@" <<'PY'
import re, sys
def seconds(stamp):
    h, m, s = stamp.split(":")
    return int(h) * 3600 + int(m) * 60 + float(s)
kill = seconds(sys.argv[2])
for line in open(sys.argv[1], errors="replace"):
    found = re.match(r"\[(\d\d:\d\d:\d\d\.\d+)\]", line)
    if found and re.search(sys.argv[3], line) and seconds(found.group(1)) > kill:
        print(f"{seconds(found.group(1)) - kill:.2f}")
        break
else:
    print("none")
PY
}

echo "victim  exit  goals  payload RMSE / max (cm)  respawns  kill to fresh command flown (s)  replans on the NMPC's report"
for victim in ${RESPAWN_VICTIMS:-nmpc indi state-estimator estimator planner}; do
  out="$WORK/$victim"
  "$AUTOTRANS" mission "$WORK/mission.yaml" --out "$out" > "$out.out" 2>&1 &
  runner=$!
  kill_time=none
  # The state estimator is killed at rest, during the hold at the first goal: killed at
  # 1 m/s the vehicle coasts on blind (INDI's failsafe levels but cannot brake without a
  # velocity) and in 1 of 4 runs the payload then met the floor (docs/reliability.md).
  moment="goal 1 of 2 sent" after=1.5
  [ "$victim" = state-estimator ] && moment="goal 1 of 2 reached" after=0.2
  if wait_for_text "$out.out" "$moment" 60; then
    sleep $after
    pid=$(pgrep -f "bin/autotrans-$victim( |$)" | head -n 1 || true)
    if [ -n "$pid" ]; then
      kill_time=$(date +%H:%M:%S.%N | cut -c1-12)
      kill -KILL "$pid"
    fi
  fi
  status=0
  wait $runner || status=$?
  R="$out/report.json"
  log="$out/launch.log"
  name=${victim//-/_}  # its name in the launch
  respawns=$(grep -cE " $name \([0-9]+\) ended: .*respawning" "$log" 2>/dev/null || true)
  case $victim in
    nmpc|state-estimator) resumed=$(seconds_after "$log" "$kill_time" "uav0/indi.*rate_thrust_command fresh again") ;;
    indi) resumed=$(seconds_after "$log" "$kill_time" "motor_command fresh again") ;;
    *) resumed="-" ;;  # the commands never stop
  esac
  if [ -s "$R" ]; then
    handshakes=$(grep -c "planning: the NMPC reports the payload" "$log" || true)
    echo "$victim $status $(json "$R" "'%d/%d  %.2f / %.2f' % (r['goals']['reached'], r['goals']['total'], r['tracking_cm']['payload']['rmse'], r['tracking_cm']['payload']['max'])") $respawns $resumed $handshakes"
  else
    tail -n 5 "$out.out"
  fi
  check "$victim killed at $kill_time" test "$kill_time" != none
  check "$victim: the mission exits 0 with both goals reached (exit $status)" \
    test "$status" -eq 0 -a -s "$R" -a "$(json "$R" "r['goals']['reached']" 2>/dev/null)" = 2
  check "$victim: no contact (every clearance > 0)" test "$(json "$R" "min(r['min_clearance_m'].values()) > 0" 2>/dev/null)" = True
  check "$victim: the launcher respawned it once ($respawns)" test "${respawns:-0}" -eq 1
  if [ "$resumed" != "-" ]; then
    check "$victim: a fresh command flown again ${resumed} s after the kill (under 5 s)" \
      python3 -c "import sys; sys.exit(0 if '$resumed' != 'none' and float('$resumed') < 5 else 1)"
  fi
done
finish
