#!/usr/bin/env bash
# A goal survives a planner restart. The operator's one-shot `topic pub goal` has exited
# by the time the planner dies (SIGKILL), so no latched goal is left on the bus; the
# restarted planner takes up the goal it had accepted (participant.goal_memory_s) and
# plans to it again. A clean stop (SIGTERM) forgets it: the next start plans nothing.
source "$(dirname "$0")/lib.sh"
# The planner runs in real time here; its wall-clock search budget is off
# (participant.search_time_budget_ms=0) so that no check depends on this machine's speed.
SCENARIO="$(dirname "$0")/scenarios/open_room.yaml"   # start payload (0, 0, 1)
cp -r "${AUTOTRANS_CONFIG_DIR:-$(dirname "$0")/../../config}" "$WORK/config"
sed -i 's/^transport: default/transport: udp/' "$WORK/config/runtime.yaml"
export AUTOTRANS_CONFIG_DIR="$WORK/config"
GOAL_FILE="$WORK/goal"
PLANNER=("$BIN/autotrans-planner" --set participant.search_time_budget_ms=0 --scenario "$SCENARIO" --set participant.goal_file="$GOAL_FILE")

"$AUTOTRANS" topic echo planner_status > "$WORK/status.yaml" 2> /dev/null &
echo_status=$!
sleep 0.3
"$AUTOTRANS" topic pub state '{quad_position: {x: 0.0, y: 0.0, z: 1.668}, quad_attitude: {w: 1.0},
  payload_position: {x: 0.0, y: 0.0, z: 1.0}, cable_direction: {z: -1.0}}' --rate 20 2> /dev/null &
state_pub=$!
sleep 0.3
"${PLANNER[@]}" > "$WORK/planner_a.log" 2>&1 &
planner=$!
sleep 1
check "goal published (one shot; the tool exits)" "$AUTOTRANS" topic pub goal '{payload_position: {x: 2.0, y: 1.0, z: 1.0}, yaw: 0.0}'
check "first planner: tracking the new goal" wait_for_text "$WORK/status.yaml" 'reason: "tracking \(new goal\)"' 40
check "the accepted goal is remembered in the goal file" test -s "$GOAL_FILE"
kill -KILL $planner
wait $planner 2>/dev/null || true

"${PLANNER[@]}" > "$WORK/planner_b.log" 2>&1 &
planner=$!
check "restarted planner: takes up the goal and tracks it" \
  wait_for_text "$WORK/status.yaml" 'reason: "tracking \(the goal accepted before a restart\)"' 40
timeout 10 "$AUTOTRANS" topic echo trajectory -n 1 > "$WORK/trajectory.yaml" 2> /dev/null || true
check "its trajectory ends at the goal (2, 1, 1) within 5 cm" python3 - "$WORK/trajectory.yaml" <<'PY'
import math, sys, yaml
t = yaml.safe_load(open(sys.argv[1]))
last = t["pieces"][-1]
n = last["degree"] + 1
end = [sum(c * last["duration"] ** j for j, c in enumerate(last["coeffs"][k * n:(k + 1) * n])) for k in range(3)]
error = math.dist(end, (2.0, 1.0, 1.0))
print(f"trajectory ends at ({end[0]:.3f}, {end[1]:.3f}, {end[2]:.3f}), {100 * error:.2f} cm from the goal")
sys.exit(0 if error < 0.05 else 1)
PY
kill -TERM $planner
status=0; wait $planner || status=$?
check "clean stop exits 0 (got $status) and forgets the goal" bash -c "[ $status -eq 0 ] && [ ! -e '$GOAL_FILE' ]"

"${PLANNER[@]}" > "$WORK/planner_c.log" 2>&1 &
planner=$!
sleep 5
kill -TERM $planner
wait $planner 2>/dev/null || true
check "after a clean stop the next planner takes up no goal" bash -c "! grep -q 'took up the goal' '$WORK/planner_c.log'"
kill -INT $state_pub $echo_status 2>/dev/null || true
wait $state_pub $echo_status 2>/dev/null || true
finish
