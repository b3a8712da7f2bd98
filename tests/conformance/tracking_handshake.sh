#!/usr/bin/env bash
# The recovery handshake in flight (docs/reliability.md): a lockstep mission (the whole
# stack, every participant its own process, known map, the open room) whose payload is
# pushed sideways mid-flight by the simulator (config/sim.yaml `faults.push_*`: 1.3 N
# along +y for 0.4 s, from t = 3 s, while the vehicle flies to its first goal; 0.52 N s,
# enough to carry the payload past the NMPC's 0.3 m bound). Asserted: the NMPC reports
# the payload past its tracking bound, the planner replans from the measured payload
# state for that reason (its log names the NMPC's report), and the mission still reaches
# both goals with no contact; the same mission without the push exits 0 with no such
# replan. (The push costs a slack event, so the pushed mission itself exits 1; stronger
# pushes and what the handshake does there: docs/reliability.md.) Lockstep: the figures
# are the same on any machine.
source "$(dirname "$0")/lib.sh"
HERE=$(cd "$(dirname "$0")" && pwd)

mission() {  # mission FILE NAME [DISTURBANCE_LINE...]
  local file=$1 name=$2; shift 2
  {
    echo "format: autotrans-mission/1"
    echo "name: $name"
    echo "scenario: $HERE/scenarios/open_room.yaml"
    echo "map: known"
    echo "time_limit_s: 40"
    echo "seed: 1"
    if [ $# -gt 0 ]; then
      echo "disturbances:"
      for line in "$@"; do echo "  $line"; done
    fi
    printf '%s\n' "goals:" "  - payload: [3.0, 0.0, 1.2]" "    hold_s: 1.0" "  - payload: [0.0, 0.0, 1.0]"
  } > "$file"
}
PUSH_S=${PUSH_S:-0.4} PUSH_N=${PUSH_N:-1.3}
mission "$WORK/pushed.yaml" pushed "faults.push_start_s: 3.0" "faults.push_duration_s: $PUSH_S" "faults.push_force_y: $PUSH_N"
mission "$WORK/calm.yaml" calm

report_line() {  # report_line NAME: exit, goals, payload RMSE/max, replans, handshake replans
  local R="$WORK/$1/report.json"
  local handshakes
  handshakes=$(grep -c "planning: the NMPC reports the payload" "$WORK/$1/launch.log" || true)
  echo "$1: exit $2, $(json "$R" "'%d/%d goals, payload RMSE %.2f cm, max %.2f cm, %d replans' % (r['goals']['reached'], r['goals']['total'], r['tracking_cm']['payload']['rmse'], r['tracking_cm']['payload']['max'], r['replans'])"), $handshakes on the NMPC's report"
}
for name in pushed calm; do
  status=0
  "$AUTOTRANS" mission "$WORK/$name.yaml" --out "$WORK/$name" > "$WORK/$name.out" 2>&1 || status=$?
  echo "$status" > "$WORK/$name.status"
  if [ -s "$WORK/$name/report.json" ]; then report_line "$name" "$status"; else tail -n 20 "$WORK/$name.out"; fi
done
grep -h "planning: the NMPC reports the payload\|exceeded\|tracking bound" "$WORK/pushed/launch.log" | head -n 5 || true

echo "pushed: $(json "$WORK/pushed/report.json" "'%s; %d slack events' % (r['failure'], r['slack_events'])" 2>/dev/null || true)"
check "calm: the mission exits 0 (got $(cat "$WORK/calm.status"))" test "$(cat "$WORK/calm.status")" -eq 0
for name in pushed calm; do
  R="$WORK/$name/report.json"
  check "$name: both goals reached" test -s "$R" -a "$(json "$R" "r['goals']['reached']" 2>/dev/null)" = 2
  check "$name: no contact (every clearance > 0)" test "$(json "$R" "min(r['min_clearance_m'].values()) > 0" 2>/dev/null)" = True
done
pushed_handshakes=$(grep -c "planning: the NMPC reports the payload .* from its reference (bound 0.30 m)" "$WORK/pushed/launch.log" || true)
calm_handshakes=$(grep -c "planning: the NMPC reports the payload" "$WORK/calm/launch.log" || true)
check "pushed: the planner replanned on the NMPC's report of the payload past its 0.3 m bound ($pushed_handshakes times)" \
  test "${pushed_handshakes:-0}" -ge 1
check "calm: no replan on the NMPC's report ($calm_handshakes)" test "${calm_handshakes:-0}" -eq 0
check "pushed: the payload's maximum tracking error shows the push (over 30 cm)" \
  test "$(json "$WORK/pushed/report.json" "r['tracking_cm']['payload']['max'] > 30" 2>/dev/null)" = True
sleep 0.5
check "nothing left in /dev/shm" test -z "$(dds_shm_files)"
finish
