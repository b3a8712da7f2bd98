#!/usr/bin/env bash
# A lab with a longer cable: config/ copied with cable_length 1.0 m, every participant
# started with AUTOTRANS_CONFIG_DIR pointing at it. Asserts: `autotrans plan` records
# the 1.0 m cable in the trajectory file; `autotrans check` judges it valid against that
# vehicle and refuses it against the default one (0.668 m), naming the cable; the NMPC
# on the default vehicle refuses to fly it (exit 2); the planned trajectory flown in
# lockstep by estimator, NMPC and INDI with the simulator: no crash, every step
# answered, the quadrotor 1.0 m (within the 3.2 cm mount offset of config/sim.yaml) from
# the payload, the payload within 8 cm of the trajectory and within 5 cm of the goal at
# the end; nothing left in /dev/shm.
source "$(dirname "$0")/lib.sh"
HERE=$(cd "$(dirname "$0")" && pwd)
SCENARIO="$HERE/scenarios/long_cable_room.yaml"
DEFAULT_CONFIG=${AUTOTRANS_CONFIG_DIR:?set by ctest}
LONG="$WORK/config"
mkdir -p "$LONG"
cp "$DEFAULT_CONFIG"/*.yaml "$LONG/"
sed -i 's/^cable_length:.*/cable_length: 1.0/' "$LONG/vehicle.yaml"

plan_status=0
AUTOTRANS_CONFIG_DIR="$LONG" "$AUTOTRANS" plan --scenario "$SCENARIO" --out "$WORK/traj.json" > "$WORK/plan.out" 2>&1 ||
  plan_status=$?
cat "$WORK/plan.out"
check "plan with the 1.0 m cable: ok, and the file records the vehicle" python3 - "$WORK/traj.json" "$plan_status" <<'PY'
import json, sys
t = json.load(open(sys.argv[1]))
v = t.get("vehicle", {})
print("recorded vehicle:", v)
sys.exit(0 if sys.argv[2] == "0" and t["status"] == "ok" and v.get("cable_length") == 1.0 and v.get("quad_radius") == 0.18 else 1)
PY

AUTOTRANS_CONFIG_DIR="$LONG" "$AUTOTRANS" check --scenario "$SCENARIO" --trajectory "$WORK/traj.json" > "$WORK/check_long.out" 2>&1 &&
  long_status=0 || long_status=$?
cat "$WORK/check_long.out"
check "check against the 1.0 m vehicle: valid (exit $long_status)" [ "$long_status" -eq 0 ]
default_status=0
"$AUTOTRANS" check --scenario "$SCENARIO" --trajectory "$WORK/traj.json" > "$WORK/check_default.out" 2>&1 ||
  default_status=$?
cat "$WORK/check_default.out"
check "check against the default vehicle: refused, naming the cable (exit $default_status)" bash -c \
  "[ $default_status -eq 1 ] && grep -q 'FAIL vehicle cable_length: planned for 1 m, this vehicle has 0.668 m' '$WORK/check_default.out'"

refuse_status=0
timeout 30 "$BIN/autotrans-nmpc" --set trajectory_file="$WORK/traj.json" --log-level warn > "$WORK/nmpc_default.out" 2>&1 ||
  refuse_status=$?
cat "$WORK/nmpc_default.out"
check "the NMPC on the default vehicle refuses the file (exit $refuse_status)" bash -c \
  "[ $refuse_status -eq 2 ] && grep -q 'planned for another vehicle' '$WORK/nmpc_default.out'"

# Fly it: 3 s of hover, the trajectory, 3 s at the goal.
DURATION=$(python3 -c "import json,sys; t=json.load(open(sys.argv[1])); print(round(3 + sum(p['duration'] for p in t['pieces']) + 3, 1))" "$WORK/traj.json")
export AUTOTRANS_CONFIG_DIR="$LONG"
start_control_stack "$WORK/traj.json" 3
sim_status=0
"$BIN/autotrans-sim-bridge" --scenario "$SCENARIO" --duration "$DURATION" --lockstep \
  --participants uav0/state_estimator,uav0/estimator,uav0/nmpc,uav0/indi --log "$WORK/truth.csv" --ground-truth-rate 100 \
  --log-level warn > "$WORK/sim.out" 2>&1 || sim_status=$?
cat "$WORK/sim.out"
check "sim bridge: $DURATION s with the 1.0 m cable, every lockstep step answered, no crash (exit $sim_status)" \
  bash -c "[ $sim_status -eq 0 ] && grep -q ' 0 incomplete lockstep steps, 0 motor commands rejected' '$WORK/sim.out'"
for pid in $NMPC_PID $INDI_PID $ESTIMATOR_PID $STATE_ESTIMATOR_PID; do kill -INT "$pid" 2>/dev/null || true; done
for pid in $NMPC_PID $INDI_PID $ESTIMATOR_PID $STATE_ESTIMATOR_PID; do timeout 10 tail --pid="$pid" -f /dev/null || true; done

check "cable 1.0 m in the simulator, payload tracks the plan within 8 cm and ends within 5 cm of the goal" \
  python3 - "$WORK/truth.csv" "$WORK/traj.json" <<'PY'
import csv, json, math, sys
rows = [r for r in csv.DictReader(l for l in open(sys.argv[1]) if not l.startswith("#"))]
pieces = json.load(open(sys.argv[2]))["pieces"]
def reference(tau):
    for p in pieces:
        if tau <= p["duration"] or p is pieces[-1]:
            tau = min(max(tau, 0.0), p["duration"])
            return [sum(c * tau**j for j, c in enumerate(axis)) for axis in p["coeffs"]]
        tau -= p["duration"]
def payload(r): return [float(r["payload_" + k]) for k in "xyz"]
def quad(r): return [float(r["quad_" + k]) for k in "xyz"]
lengths = sorted(math.dist(quad(r), payload(r)) for r in rows)
median_length = lengths[len(lengths) // 2]
duration = sum(p["duration"] for p in pieces)
tracking = max(math.dist(payload(r), reference(float(r["t"]) - 3.0)) for r in rows if 3.0 <= float(r["t"]) <= 3.0 + duration)
end = max(math.dist(payload(r), (2.0, 0.0, 1.0)) for r in rows if float(r["t"]) >= 3.0 + duration + 2.0)
print(f"quadrotor-payload distance: median {median_length:.3f} m (min {lengths[0]:.3f}, max {lengths[-1]:.3f}); "
      f"tracking max {100 * tracking:.2f} cm; at the goal max {100 * end:.2f} cm")
# The centre of mass is the mount offset of config/sim.yaml (|(0.01, -0.005, -0.03)| = 0.032 m) from the mount.
sys.exit(0 if abs(median_length - 1.0) < 0.033 and tracking < 0.08 and end < 0.05 else 1)
PY
sleep 0.5
check "nothing left in /dev/shm" test -z "$(dds_shm_files)"
finish
