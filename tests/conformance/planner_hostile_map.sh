#!/usr/bin/env bash
# A stranger on the domain plays the mapper. After a valid map and a trajectory, the
# planner (map mode) receives: an incremental MapUpdate of 61 bytes whose root is one
# leaf (65536^3 finest voxels: before the limits of MapUpdateLimits the planner looped on
# it forever), then a full map whose message resolution (0.2 m) is not its blob's
# (0.1 m). Asserts: the second is dropped on receive and counted; the planner still
# answers a new goal within 20 s (a status for that goal); its heartbeat never says
# degraded; SIGTERM exits 0.
source "$(dirname "$0")/lib.sh"
# The planner runs in real time here; its wall-clock search budget is off
# (participant.search_time_budget_ms=0) so that no check depends on this machine's speed.
cp -r "${AUTOTRANS_CONFIG_DIR:-$(dirname "$0")/../../config}" "$WORK/config"
sed -i 's/^transport: default/transport: udp/' "$WORK/config/runtime.yaml"
export AUTOTRANS_CONFIG_DIR="$WORK/config"

"$AUTOTRANS" topic echo planner_status > "$WORK/status.yaml" 2> /dev/null &
echo_status=$!
sleep 0.3
"$AUTOTRANS" topic echo health > "$WORK/health.yaml" 2> /dev/null &
echo_health=$!
sleep 0.3
"$AUTOTRANS" topic pub state '{quad_position: {x: -8.0, y: 0.0, z: 1.668}, quad_attitude: {w: 1.0},
  payload_position: {x: -8.0, y: 0.0, z: 1.0}, cable_direction: {z: -1.0}}' --rate 20 2> /dev/null &
state_pub=$!
sleep 0.3
"$BIN/autotrans-planner" --set participant.search_time_budget_ms=0 --set participant.bounds.max.z=4 > "$WORK/planner.log" 2>&1 &
planner=$!
check "the planner waits for a map" wait_for_text "$WORK/status.yaml" 'reason: "waiting for a map on uav0/map"' 20
check "map version 1 published" "$BIN/planner_map_publisher" 1 -9.5 -9.5 0 -9 -9 1
check "goal 1 published" "$AUTOTRANS" topic pub goal '{payload_position: {x: 8.5, y: 0.0, z: 1.0}, yaw: 0.0}'
check "goal 1: a trajectory" wait_for_text "$WORK/status.yaml" 'state: PLANNER_TRACKING' 40

check "hostile: the 61-byte incremental update whose root is one leaf, published" \
  "$BIN/planner_map_publisher" 2 --root-leaf 1
check "hostile: a full map whose message says 0.2 m for 0.1 m leaves, published" \
  "$BIN/planner_map_publisher" 3 -1 -1 0 1 1 1 --resolution 0.2
check "the resolution mismatch is dropped on receive and says why" \
  wait_for_text "$WORK/planner.log" "octomap_binary: resolution 0.100000 m, the message says 0.200000 m" 20
before=$(grep -c '^state:' "$WORK/status.yaml" || true)
check "goal 2 published" "$AUTOTRANS" topic pub goal '{payload_position: {x: 6.0, y: 2.0, z: 1.0}, yaw: 0.0}'
check "the planner answers goal 2 within 20 s" python3 - "$WORK/status.yaml" "$before" <<'PY'
import sys, time, yaml
end = time.time() + 20
while time.time() < end:
    text = open(sys.argv[1]).read()
    try:
        docs = [d for d in yaml.safe_load_all(text[: text.rfind("\n---")]) if d]
    except yaml.YAMLError:
        docs = []
    for d in docs[int(sys.argv[2]):]:
        if "6.000, 2.000, 1.000" in d["reason"] or "new goal" in d["reason"]:
            print(f"answered: {d['state']}: {d['reason']}")
            sys.exit(0)
    time.sleep(0.2)
print("no status for goal 2")
sys.exit(1)
PY
sleep 1.5
kill -TERM $planner
status=0; wait $planner || status=$?
check "SIGTERM exits 0 (got $status)" test $status -eq 0
kill -INT $state_pub $echo_status $echo_health 2>/dev/null || true
wait $state_pub $echo_status $echo_health 2>/dev/null || true
check "the planner's heartbeats: never degraded, one sample rejected" python3 - "$WORK/health.yaml" <<'PY'
import sys, yaml
docs = [d for d in yaml.safe_load_all(open(sys.argv[1])) if d and d.get("participant") == "planner"]
states = {str(d["state"]) for d in docs}
rejected = max((d["samples_rejected"] for d in docs), default=-1)
print(f"{len(docs)} heartbeats, states {sorted(states)}, samples_rejected {rejected}")
sys.exit(0 if docs and "PARTICIPANT_DEGRADED" not in states and rejected == 1 else 1)
PY
finish
