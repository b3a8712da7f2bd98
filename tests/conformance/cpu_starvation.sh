#!/usr/bin/env bash
# CPU starvation (docs/reliability.md, "Overload"): in a real-time mission (the whole
# stack, known map, two goals in the open room) the NMPC is starved the way cpulimit does
# it: SIGSTOP for 60 ms of every 100 ms, 25 times (some 3 s) from 1 s after the first goal was sent.
# Asserted: its heartbeat counts missed deadlines (a control period found a whole period
# late); INDI sees its commands go stale and flies its failsafe through the gaps; after
# each stop the NMPC skips the clock ticks it missed and computes its next command on the
# newest state (its readers keep the latest sample only), so INDI takes it up again; the
# mission still exits 0 with both goals reached, no contact and payload RMSE under 5 cm.
# When the NMPC worked through the missed ticks instead, its commands carried past stamps,
# INDI found them all stale for the whole 3 s (2 failsafe entries, 1565 cycles) and the
# payload was 56 cm off at worst, 12.2 cm RMSE (2026-12-21). Real time needs a build that keeps it: skipped under ASan.
source "$(dirname "$0")/lib.sh"
if [ -n "${ASAN_OPTIONS:-}" ]; then
  echo "SKIP: real-time flights are not measured under AddressSanitizer"
  exit 77
fi
realtime_mission "$WORK/mission.yaml" cpu-starvation "time_limit_s: 40"
"$AUTOTRANS" mission "$WORK/mission.yaml" --out "$WORK/flight" > "$WORK/flight.out" 2>&1 &
runner=$!
stops=0
if wait_for_text "$WORK/flight.out" "goal 1 of 2 sent" 60; then
  sleep 1
  nmpc=$(pgrep -f "bin/autotrans-nmpc( |$)" | head -n 1 || true)
  # The NMPC's heartbeats while it is starved and after (the monitor outside the flight).
  timeout 8 "$AUTOTRANS" topic echo health > "$WORK/health.yaml" 2> /dev/null &
  monitor=$!
  if [ -n "$nmpc" ]; then
    # 25 cycles (some 3 s): counted, not timed, so that a slow machine starves it as often.
    for _ in $(seq 25); do
      kill -STOP "$nmpc" && stops=$((stops + 1)); sleep 0.06; kill -CONT "$nmpc"; sleep 0.04
    done
  fi
  wait $monitor || true
fi
status=0
wait $runner || status=$?
R="$WORK/flight/report.json"
log="$WORK/flight/launch.log"
tail -n 3 "$WORK/flight.out"
check "the NMPC was stopped and continued ($stops times of 25)" test "$stops" -eq 25
check "its heartbeat counts missed deadlines" python3 - "$WORK/health.yaml" <<'PY'
import sys, yaml
docs = [d for d in yaml.safe_load_all(open(sys.argv[1])) if d and d.get("participant") == "nmpc" and d.get("vehicle") == "uav0"]
missed = max((d["deadlines_missed"] for d in docs), default=0)
print(f"{len(docs)} NMPC heartbeats, deadlines missed up to {missed}")
sys.exit(0 if missed > 0 else 1)
PY
entries=$(grep -c "uav0/indi.*rate_thrust_command .* old (limit" "$log" || true)
returns=$(grep -c "uav0/indi.*rate_thrust_command fresh again" "$log" || true)
check "INDI flew its failsafe through the gaps and took the commands up again ($entries stale, $returns fresh again)" \
  test "${entries:-0}" -ge 10 -a "${returns:-0}" -ge "$((entries - 1))"
check "the mission exits 0 with both goals reached (exit $status)" \
  test "$status" -eq 0 -a -s "$R" -a "$(json "$R" "r['goals']['reached']" 2>/dev/null)" = 2
check "no contact (every clearance > 0)" test "$(json "$R" "min(r['min_clearance_m'].values()) > 0" 2>/dev/null)" = True
check "payload tracking RMSE under 5 cm ($(json "$R" "'%.2f cm, max %.2f cm' % (r['tracking_cm']['payload']['rmse'], r['tracking_cm']['payload']['max'])" 2>/dev/null))" \
  test "$(json "$R" "r['tracking_cm']['payload']['rmse'] < 5" 2>/dev/null)" = True
finish
