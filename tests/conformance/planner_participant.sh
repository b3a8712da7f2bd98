#!/usr/bin/env bash
# autotrans-planner with a known map (--scenario): a state and a goal give a trajectory
# that starts at the payload and ends at the goal; a new goal mid-flight gives one that
# continues the reference; a goal inside an obstacle and a NaN goal are rejected (status,
# counters) without a new trajectory; SIGTERM ends the planner cleanly (exit 0, nothing
# left in /dev/shm). In map mode (a mapper's OctoMap), a wall that appears across the
# trajectory makes it replan around it, and a way that leaves the local field (an opening
# beyond map_margin) is found over the whole bounds.
source "$(dirname "$0")/lib.sh"
# The planner runs in real time here; its wall-clock search budget is off
# (participant.search_time_budget_ms=0) so that no check depends on this machine's speed.
SCENARIO="$(dirname "$0")/scenarios/low_ceiling.yaml"  # ceiling box [-1,1]^2 x [2.3,2.5]

# Shutdown with the default transports (shared memory + UDP): SIGTERM ends the planner
# with exit 0 and its shared-memory files go with it.
"$BIN/autotrans-planner" --set participant.search_time_budget_ms=0 --scenario "$SCENARIO" > "$WORK/planner_shm.log" 2>&1 &
planner=$!
end=$((SECONDS + 20))
while [ -z "$(dds_shm_files)" ] && [ $SECONDS -lt $end ]; do sleep 0.1; done
check "the planner uses shared memory while running" test -n "$(dds_shm_files)"
sleep 1
kill -TERM $planner
status=0; wait $planner || status=$?
check "SIGTERM: the planner exits 0 (got $status)" test $status -eq 0
check "SIGTERM: nothing left in /dev/shm" test -z "$(dds_shm_files)"

# The rest runs over UDP only: with many short-lived participants (each `topic pub`),
# Fast DDS's shared-memory transport here sometimes leaves a pair of participants
# unmatched for tens of seconds.
cp -r "${AUTOTRANS_CONFIG_DIR:-$(dirname "$0")/../../config}" "$WORK/config"
sed -i 's/^transport: default/transport: udp/' "$WORK/config/runtime.yaml"
export AUTOTRANS_CONFIG_DIR="$WORK/config"

# Trajectories are read by late joiners of the latched topic (each fetch a new reader):
# fetch_trajectory VEHICLE SEQ FILE appends the latest trajectory to FILE once its
# header.seq is SEQ (the planner's SEQ-th trajectory), trying for up to 40 s.
fetch_trajectory() {
  local end=$((SECONDS + 40))
  while [ $SECONDS -lt $end ]; do
    timeout 10 "$AUTOTRANS" topic echo trajectory --vehicle "$1" -n 1 > "$WORK/fetch.yaml" 2> /dev/null || true
    if grep -q "^  seq: $2\$" "$WORK/fetch.yaml"; then cat "$WORK/fetch.yaml" >> "$3"; return 0; fi
    sleep 0.2
  done
  return 1
}
"$AUTOTRANS" topic echo uav0/planner_status > "$WORK/status.yaml" 2> /dev/null &
echo_status=$!
sleep 0.3  # participants start one at a time (concurrent starts can pick the same participant id)
"$AUTOTRANS" topic echo health > "$WORK/health.yaml" 2> /dev/null &
echo_health=$!
sleep 0.3
"$AUTOTRANS" topic pub state '{quad_position: {x: -4.0, y: -4.0, z: 1.668}, quad_attitude: {w: 1.0},
  payload_position: {x: -4.0, y: -4.0, z: 1.0}, cable_direction: {z: -1.0}}' --rate 20 2> /dev/null &
state_pub=$!
sleep 0.3
# Drift replans off: the published state stands still while the reference moves.
# The payload's speed limit is lowered to 0.8 m/s so that the first trajectory lasts about
# 15 s: the second goal then arrives mid-flight however slowly the machine runs.
{ cat "$SCENARIO"; printf 'limits:\n  v_max: 0.8\n'; } > "$WORK/slow_ceiling.yaml"
"$BIN/autotrans-planner" --set participant.search_time_budget_ms=0 --scenario "$WORK/slow_ceiling.yaml" --set participant.drift_threshold=1000 \
  > "$WORK/planner.log" 2>&1 &
planner=$!
sleep 1.5
check "goal published" "$AUTOTRANS" topic pub goal '{payload_position: {x: 4.0, y: 3.5, z: 1.2}, yaw: 0.0}'
check "a trajectory arrives" fetch_trajectory uav0 1 "$WORK/trajectory.yaml"

# Numbers: first piece at the state's payload position, last piece's end at the goal.
cat > "$WORK/check_trajectory.py" <<'PY'
import sys, yaml
docs = [d for d in yaml.safe_load_all(open(sys.argv[1])) if d]
want_count, start, goal = int(sys.argv[2]), [float(v) for v in sys.argv[3:6]], [float(v) for v in sys.argv[6:9]]
if len(docs) != want_count:
    sys.exit(f"{len(docs)} trajectories, expected {want_count}")
t = docs[0]
pieces = t["pieces"]
def axis(piece, k, tau):
    n = piece["degree"] + 1
    return sum(c * tau ** j for j, c in enumerate(piece["coeffs"][k * n:(k + 1) * n]))
first = [axis(pieces[0], k, 0.0) for k in range(3)]
last = [axis(pieces[-1], k, pieces[-1]["duration"]) for k in range(3)]
start_error = max(abs(a - b) for a, b in zip(first, start))
goal_error = sum((a - b) ** 2 for a, b in zip(last, goal)) ** 0.5
print(f"pieces {len(pieces)}, start error {start_error:.3g} m, goal error {goal_error:.3g} m, "
      f"start_time_ns {t['start_time_ns']}")
ok = start_error <= 1e-6 and goal_error <= 0.05 and t["start_time_ns"] > 0 and t["status"] == "PLAN_OK"
sys.exit(0 if ok else 1)
PY
check "first piece starts at the payload (1e-6 m), last ends at the goal (0.05 m)" \
  python3 "$WORK/check_trajectory.py" "$WORK/trajectory.yaml" 1 -4.0 -4.0 1.0 4.0 3.5 1.2
check "status says tracking" wait_for_text "$WORK/status.yaml" 'state: PLANNER_TRACKING' 5

# A new goal while the first trajectory is flown: the second starts from the reference
# at its start time, continuous in position, velocity, acceleration and jerk.
check "second goal published" "$AUTOTRANS" topic pub goal '{payload_position: {x: -1.5, y: 1.5, z: 1.0}, yaw: 0.0}'
check "a second trajectory arrives" fetch_trajectory uav0 2 "$WORK/trajectory.yaml"
cat > "$WORK/check_switch.py" <<'PY'
# check_switch.py FILE GX GY GZ [XMIN YMIN ZMIN XMAX YMAX ZMAX]: the last two trajectories
# of FILE switch continuously, the last ends at G and its payload keeps 0.12 m (its
# radius) from the box.
import math, sys, yaml
docs = [d for d in yaml.safe_load_all(open(sys.argv[1])) if d]
goal = [float(v) for v in sys.argv[2:5]]
box = [float(v) for v in sys.argv[5:11]]
if len(docs) < 2:
    sys.exit(f"{len(docs)} trajectories, expected 2 or more")
def derivative(trajectory, t, order):
    pieces = trajectory["pieces"]
    for i, piece in enumerate(pieces):
        if t <= piece["duration"] or i == len(pieces) - 1:
            tau = min(max(t, 0.0), piece["duration"])
            break
        t -= piece["duration"]
    n = piece["degree"] + 1
    out = []
    for k in range(3):
        c = piece["coeffs"][k * n:(k + 1) * n]
        out.append(sum(c[j] * math.perm(j, order) * tau ** (j - order) for j in range(order, n)))
    return out
first, second = docs[-2], docs[-1]
switch = (second["start_time_ns"] - first["start_time_ns"]) * 1e-9
duration = sum(p["duration"] for p in first["pieces"])
jumps = [max(abs(a - b) for a, b in zip(derivative(first, switch, r), derivative(second, 0.0, r))) for r in range(4)]
speed = math.hypot(*derivative(first, switch, 1))
goal_error = math.dist(derivative(second, 1e9, 0), goal)
clearance = math.inf
if box:
    total = sum(p["duration"] for p in second["pieces"])
    for i in range(int(total / 0.01) + 1):
        p = derivative(second, i * 0.01, 0)
        outside = [max(box[k] - p[k], 0.0, p[k] - box[k + 3]) for k in range(3)]
        clearance = min(clearance, math.hypot(*outside))
print(f"switch at {switch:.3f} s of {duration:.3f} s, reference speed there {speed:.3f} m/s, jumps in p v a j "
      f"{', '.join(f'{j:.2g}' for j in jumps)}, new one ends {goal_error:.3g} m from its goal"
      + (f", payload centre {clearance:.3f} m from the box" if box else ""))
sys.exit(0 if all(j <= 1e-6 for j in jumps) and speed > 0.1 and goal_error <= 0.05 and clearance >= 0.12 else 1)
PY
check "the replanned trajectory continues the reference (p v a j within 1e-6) and ends at the new goal" \
  python3 "$WORK/check_switch.py" "$WORK/trajectory.yaml" -1.5 1.5 1.0

# A goal inside the ceiling box: rejected with the reason, no new trajectory.
check "obstacle goal published" "$AUTOTRANS" topic pub goal '{payload_position: {x: 0.0, y: 0.0, z: 2.4}, yaw: 0.0}'
check "status rejects the goal inside the obstacle" \
  wait_for_text "$WORK/status.yaml" 'reason: "goal rejected: \(0.000, 0.000, 2.400\) is inside an obstacle' 10
check "the rejection has state GOAL_REJECTED" grep -q 'state: PLANNER_GOAL_REJECTED' "$WORK/status.yaml"

# A NaN goal straight through Fast DDS: dropped by the runtime, counted, reported.
check "NaN goal written" "$BIN/planner_nan_goal" uav0
check "status reports the dropped non-finite goal" \
  wait_for_text "$WORK/status.yaml" 'reason: "goal rejected: 1 goal sample\(s\) with a non-finite' 10
cat > "$WORK/check_health.py" <<'PY'
import sys, yaml
docs = [d for d in yaml.safe_load_all(open(sys.argv[1])) if d and "planner" in str(d.get("participant", ""))]
rejected = max((d["samples_rejected"] for d in docs), default=-1)
print(f"planner heartbeats {len(docs)}, max samples_rejected {rejected}")
sys.exit(0 if rejected == 1 else 1)
PY
sleep 1.5  # one heartbeat period
check "the planner's heartbeat counts 1 rejected sample" python3 "$WORK/check_health.py" "$WORK/health.yaml"
sleep 1
timeout 10 "$AUTOTRANS" topic echo trajectory -n 1 > "$WORK/latest.yaml" 2> /dev/null || true
check "the latest trajectory is still the second one (rejections keep it)" grep -q '^  seq: 2$' "$WORK/latest.yaml"

# The recovery handshake (docs/reliability.md): the NMPC's tracking_status. A status
# within its bound, and one past it but stamped long before the trajectory in force, are
# not acted upon; a fresh one past it makes the planner replan from the measured state
# (the published state stands at (-4, -4, 1) while the reference has moved on).
"$AUTOTRANS" topic pub tracking_status '{trajectory_seq: 2, payload_error: 0.05, quad_error: 0.04, bound: 0.3, exceeded: false}' 2> /dev/null
"$AUTOTRANS" topic pub tracking_status '{header: {stamp_ns: 1000}, trajectory_seq: 2, payload_error: 0.42, quad_error: 0.3, bound: 0.3, exceeded: true}' 2> /dev/null
sleep 1
timeout 10 "$AUTOTRANS" topic echo trajectory -n 1 > "$WORK/latest.yaml" 2> /dev/null || true
check "a status within the bound and an old one past it: no replan (still the second trajectory)" \
  grep -q '^  seq: 2$' "$WORK/latest.yaml"
check "a fresh status past the bound published" "$AUTOTRANS" topic pub tracking_status \
  '{trajectory_seq: 2, payload_error: 0.42, quad_error: 0.3, bound: 0.3, exceeded: true}'
check "handshake: a third trajectory arrives" fetch_trajectory uav0 3 "$WORK/handshake.yaml"
check "handshake: the status names the NMPC's report as the reason" \
  wait_for_text "$WORK/status.yaml" 'reason: "tracking \(the NMPC reports the payload 0.42 m from its reference \(bound 0.30 m\)\)"' 5
check "handshake: the new trajectory starts at the measured payload (1e-6 m)" python3 - "$WORK/handshake.yaml" <<'PY'
import sys, yaml
t = [d for d in yaml.safe_load_all(open(sys.argv[1])) if d][-1]
piece = t["pieces"][0]
n = piece["degree"] + 1
start = [piece["coeffs"][k * n] for k in range(3)]
error = max(abs(a - b) for a, b in zip(start, [-4.0, -4.0, 1.0]))
print(f"starts at {start}, {error:.2g} m from the measured payload")
sys.exit(0 if error <= 1e-6 else 1)
PY

# A stale state (uav4): a state stamped 0.8 s in the past, past state_max_age_s (0.5 s), is
# not planned from; the goal waits until a fresh state comes, and is then planned from it.
"$AUTOTRANS" topic echo planner_status --vehicle uav4 > "$WORK/status4.yaml" 2> /dev/null &
echo_status4=$!
sleep 0.3
"$BIN/autotrans-planner" --vehicle uav4 --set participant.search_time_budget_ms=0 --scenario "$SCENARIO" > "$WORK/planner4.log" 2>&1 &
planner4=$!
sleep 1
old_ns=$(python3 -c "import time; print(int((time.time() - 0.8) * 1e9))")
# Published as a stream with that one stamp (best effort: a single sample can be lost
# before the planner's reader has matched), so every sample the planner gets is stale.
"$AUTOTRANS" topic pub state --vehicle uav4 "{header: {stamp_ns: $old_ns}, quad_position: {x: -4.0, y: -4.0, z: 1.668},
  quad_attitude: {w: 1.0}, payload_position: {x: -4.0, y: -4.0, z: 1.0}, cable_direction: {z: -1.0}}" --rate 20 2> /dev/null &
stale_pub4=$!
sleep 1
check "stale state: an old state streamed and a goal published" \
  "$AUTOTRANS" topic pub goal --vehicle uav4 '{payload_position: {x: 4.0, y: 3.5, z: 1.2}, yaw: 0.0}'
check "stale state: the planner waits for a fresh one" \
  wait_for_text "$WORK/status4.yaml" 'reason: "waiting for a fresh vehicle state on uav4/state"' 10
check "stale state: the log gives its age and the limit" grep -qE "state [0-9]+\.[0-9]+ s old \(limit 0\.50 s\): not planned from" "$WORK/planner4.log"
kill -INT $stale_pub4 2>/dev/null || true
wait $stale_pub4 2>/dev/null || true
"$AUTOTRANS" topic pub state --vehicle uav4 '{quad_position: {x: -3.0, y: -4.0, z: 1.668}, quad_attitude: {w: 1.0},
  payload_position: {x: -3.0, y: -4.0, z: 1.0}, cable_direction: {z: -1.0}}' --rate 20 2> /dev/null &
state_pub4=$!
check "stale state: with a fresh state the goal is planned from it" fetch_trajectory uav4 1 "$WORK/trajectory4.yaml"
check "stale state: the trajectory starts at the fresh state's payload (1e-6 m)" \
  python3 "$WORK/check_trajectory.py" "$WORK/trajectory4.yaml" 1 -3.0 -4.0 1.0 4.0 3.5 1.2
kill -TERM $planner4 2>/dev/null || true
kill -INT $state_pub4 $echo_status4 2>/dev/null || true
wait $planner4 $state_pub4 $echo_status4 2>/dev/null || true

# Map mode (uav1, no --scenario): the map comes from the mapper. A new map version with a
# wall across the trajectory being flown makes the planner replan around it.
# limit_fraction 0.5: the planner flies at half of the limits, so the first trajectory lasts
# long enough for the wall to appear ahead of the payload however slowly the machine runs.
planner1_args=(--vehicle uav1 --set participant.drift_threshold=1000 --set limit_fraction=0.5)
"$AUTOTRANS" topic echo planner_status --vehicle uav1 > "$WORK/status1.yaml" 2> /dev/null &
echo_status1=$!
sleep 0.3
"$AUTOTRANS" topic pub state --vehicle uav1 '{quad_position: {x: -8.0, y: 0.0, z: 1.668}, quad_attitude: {w: 1.0},
  payload_position: {x: -8.0, y: 0.0, z: 1.0}, cable_direction: {z: -1.0}}' --rate 20 2> /dev/null &
state_pub1=$!
sleep 0.3
"$BIN/autotrans-planner" --set participant.search_time_budget_ms=0 "${planner1_args[@]}" --set participant.bounds.max.z=4 > "$WORK/planner1.log" 2>&1 &
planner1=$!
check "map mode: the planner waits for a map" \
  wait_for_text "$WORK/status1.yaml" 'reason: "waiting for a map on uav1/map"' 20
FAR_BOX="-9.5 -9.5 0 -9 -9 1"
WALL="6.0 -0.8 0 6.4 0.8 2.4"
check "map version 1 published" "$BIN/planner_map_publisher" 1 $FAR_BOX --vehicle uav1
check "map mode: goal published" "$AUTOTRANS" topic pub goal --vehicle uav1 '{payload_position: {x: 8.5, y: 0.0, z: 1.0}, yaw: 0.0}'
check "map mode: a trajectory arrives" fetch_trajectory uav1 1 "$WORK/trajectory1.yaml"
check "map version 2 with a wall across the trajectory published" \
  "$BIN/planner_map_publisher" 2 $FAR_BOX $WALL --vehicle uav1
check "map mode: a replanned trajectory arrives" fetch_trajectory uav1 2 "$WORK/trajectory1.yaml"
check "the status names the map collision as the reason" \
  wait_for_text "$WORK/status1.yaml" 'reason: "tracking \(the map \(version [0-9]+\) shows the trajectory in collision\)"' 5
check "the replanned trajectory continues the reference, ends at the goal, its payload clears the wall" \
  python3 "$WORK/check_switch.py" "$WORK/trajectory1.yaml" 8.5 0.0 1.0 $WALL
kill -TERM $planner1
status=0; wait $planner1 || status=$?
check "map mode: SIGTERM exits 0 (got $status)" test $status -eq 0
kill -INT $state_pub1 $echo_status1 2>/dev/null || true
wait $state_pub1 $echo_status1 2>/dev/null || true

# Map mode, a way outside the local field (uav2): a wall across the whole straight line,
# its only opening 5 to 10 m to the side, beyond map_margin (3 m) of the start-goal box.
# The local field has no path; the planner plans again over the whole bounds and goes
# through the opening.
cat > "$WORK/check_opening.py" <<'PY'
# check_opening.py FILE: the trajectory ends at (8, 0, 1) and its payload crosses x = 0
# (the wall's plane) at y > 5.12 (in the opening, which starts at y = 5, by its radius).
import math, sys, yaml
docs = [d for d in yaml.safe_load_all(open(sys.argv[1])) if d]
if not docs: sys.exit("no trajectory")
trajectory = docs[-1]
def position(t):
    for i, piece in enumerate(trajectory["pieces"]):
        if t <= piece["duration"] or i == len(trajectory["pieces"]) - 1:
            tau = min(max(t, 0.0), piece["duration"]); break
        t -= piece["duration"]
    n = piece["degree"] + 1
    return [sum(piece["coeffs"][k * n + j] * tau ** j for j in range(n)) for k in range(3)]
total = sum(p["duration"] for p in trajectory["pieces"])
points = [position(i * 0.01) for i in range(int(total / 0.01) + 1)]
crossing = [p[1] for a, p in zip(points, points[1:]) if a[0] < 0.0 <= p[0]]
end_error = math.dist(points[-1], [8.0, 0.0, 1.0])
print(f"crosses x = 0 at y = {crossing}, ends {end_error:.3g} m from the goal")
sys.exit(0 if crossing and all(y > 5.12 for y in crossing) and end_error <= 0.05 else 1)
PY
"$AUTOTRANS" topic echo planner_status --vehicle uav2 > "$WORK/status2.yaml" 2> /dev/null &
echo_status2=$!
"$AUTOTRANS" topic pub state --vehicle uav2 '{quad_position: {x: -8.0, y: 0.0, z: 1.668}, quad_attitude: {w: 1.0},
  payload_position: {x: -8.0, y: 0.0, z: 1.0}, cable_direction: {z: -1.0}}' --rate 20 2> /dev/null &
state_pub2=$!
sleep 0.3
"$BIN/autotrans-planner" --set participant.search_time_budget_ms=0 --vehicle uav2 --set participant.drift_threshold=1000 --set participant.bounds.max.z=4 \
  > "$WORK/planner2.log" 2>&1 &
planner2=$!
check "opening map published" "$BIN/planner_map_publisher" 1 -0.2 -10 0 0.2 5 4 --vehicle uav2
check "opening: goal published" "$AUTOTRANS" topic pub goal --vehicle uav2 '{payload_position: {x: 8.0, y: 0.0, z: 1.0}, yaw: 0.0}'
check "opening: a trajectory arrives" fetch_trajectory uav2 1 "$WORK/trajectory2.yaml"
check "opening: it passes the wall through the far opening and ends at the goal" \
  python3 "$WORK/check_opening.py" "$WORK/trajectory2.yaml"
check "opening: the local field had no path, the whole bounds had one" \
  grep -q "no path in the local map field" "$WORK/planner2.log"
kill -TERM $planner2
status=0; wait $planner2 || status=$?
check "opening: SIGTERM exits 0 (got $status)" test $status -eq 0
kill -INT $state_pub2 $echo_status2 2>/dev/null || true
wait $state_pub2 $echo_status2 2>/dev/null || true

kill -TERM $planner
status=0; wait $planner || status=$?
check "UDP: SIGTERM: the planner exits 0 (got $status)" test $status -eq 0
kill -INT $state_pub $echo_status $echo_health 2>/dev/null || true
wait $state_pub $echo_status $echo_health 2>/dev/null || true
if [ "$FAILED" -ne 0 ]; then tail -n 30 "$WORK/planner.log" "$WORK/planner1.log" "$WORK/planner2.log"; cat "$WORK/status.yaml" "$WORK/status1.yaml" "$WORK/status2.yaml"; head -c 300 "$WORK/trajectory.yaml" "$WORK/trajectory1.yaml"; fi
finish
