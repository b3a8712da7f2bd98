#!/usr/bin/env bash
# The control stack in lockstep with the simulator bridge: autotrans-state-estimator
# (the state from motion capture and both IMUs), autotrans-estimator,
# autotrans-nmpc and autotrans-indi (INDI mode) fly 3 s of hover at the start
# point, then a slow rest-to-rest segment (0.5 m along x in 4 s, a quintic) read
# by the NMPC from a trajectory file, and 1 s of hover at the end. Asserts: every
# lockstep step answered and no crash; the payload stays within 3 cm of the start
# during the hover (after 1 s of settling), tracks the segment within 5 cm and
# ends within 5 cm of its end; no participant rejected a sample or skipped a non-finite output; all exit 0
# on SIGINT; nothing is left in /dev/shm; no participant reads ground_truth.
source "$(dirname "$0")/lib.sh"
HERE=$(cd "$(dirname "$0")" && pwd)
SCENARIO="$HERE/scenarios/open_room.yaml"   # start payload (0, 0, 1)

# x(tau) = 0.5 (10 s^3 - 15 s^4 + 6 s^5), s = tau / 4: ascending coefficients in tau.
cat > "$WORK/segment.json" <<'JSON'
{"format": "autotrans-trajectory/1", "status": "ok", "reason": "", "scenario": "open-room", "backend": "test",
 "pieces": [{"duration": 4.0, "coeffs": [[0.0, 0.0, 0.0, 0.078125, -0.029296875, 0.0029296875],
                                         [0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
                                         [1.0, 0.0, 0.0, 0.0, 0.0, 0.0]]}],
 "yaw": {"mode": "constant", "value": 0.0}, "stats": {}}
JSON

start_control_stack "$WORK/segment.json" 3
state_estimator=$STATE_ESTIMATOR_PID estimator=$ESTIMATOR_PID nmpc=$NMPC_PID indi=$INDI_PID

sim_status=0
"$BIN/autotrans-sim-bridge" --scenario "$SCENARIO" --duration 8 --lockstep \
  --participants uav0/state_estimator,uav0/estimator,uav0/nmpc,uav0/indi --log "$WORK/truth.csv" --ground-truth-rate 100 \
  --log-level warn > "$WORK/sim.out" 2>&1 &
sim=$!
# While it flies: who reads what. No controller may read the exact ground truth; they
# get `state` from the state estimator, which reads the raw sensors.
timeout 60 "$AUTOTRANS" topic echo uav0/tracking_status -n 20 > "$WORK/tracking.yaml" 2> /dev/null &
tracking_echo=$!
# The bridge may take a while to start on a loaded machine: list again until its
# writers are seen, for as long as it runs.
for attempt in 1 2 3 4 5 6 7 8; do
  "$AUTOTRANS" topic list --endpoints --wait 2 > "$WORK/endpoints.txt" 2>&1 || true
  grep -A1 '^uav0/mocap ' "$WORK/endpoints.txt" | grep -q 'writers: uav0/sim;' && break
  kill -0 $sim 2>/dev/null || break
done
wait $sim || sim_status=$?
wait $tracking_echo || true
check "the NMPC's tracking_status: 20 samples, payload within 5 cm of its reference, bound 0.3 m, never exceeded" \
  python3 - "$WORK/tracking.yaml" <<'PY'
import sys, yaml
docs = [d for d in yaml.safe_load_all(open(sys.argv[1])) if d]
worst = max((d["payload_error"] for d in docs), default=float("nan"))
print(f"{len(docs)} samples, payload error at most {worst:.4f} m, quadrotor at most "
      f"{max((d['quad_error'] for d in docs), default=float('nan')):.4f} m")
sys.exit(0 if len(docs) == 20 and worst < 0.05 and all(d["bound"] == 0.3 and not d["exceeded"] for d in docs) else 1)
PY
cat "$WORK/endpoints.txt"
check "no participant reads uav0/ground_truth" bash -c \
  "grep -A1 '^uav0/ground_truth ' '$WORK/endpoints.txt' | grep -q 'readers: -\$'"
check "uav0/state: written by the state estimator alone, read by the NMPC, the force estimator and INDI (its failsafe)" \
  python3 - "$WORK/endpoints.txt" <<'PY'
import re, sys
lines = open(sys.argv[1]).read().splitlines()
i = next(k for k, l in enumerate(lines) if l.startswith("uav0/state "))
m = re.fullmatch(r"\s*writers: (.*); readers: (.*)", lines[i + 1])
sys.exit(0 if m and m.group(1) == "uav0/state_estimator" and
         set(m.group(2).split(", ")) == {"uav0/estimator", "uav0/nmpc", "uav0/indi"} else 1)
PY
check "uav0/mocap and uav0/cable_imu: written by the bridge, read by the state estimator" bash -c \
  "grep -A1 '^uav0/mocap ' '$WORK/endpoints.txt' | grep -q 'writers: uav0/sim; readers: uav0/state_estimator\$' &&
   grep -A1 '^uav0/cable_imu ' '$WORK/endpoints.txt' | grep -q 'writers: uav0/sim; readers: uav0/state_estimator\$'"
cat "$WORK/sim.out"
check "sim bridge: 8 s simulated, every lockstep step answered, no crash (exit $sim_status)" \
  bash -c "[ $sim_status -eq 0 ] && grep -q '^sim: 8000 steps.* 0 incomplete lockstep steps, 0 motor commands rejected' '$WORK/sim.out'"

stop_status() {  # PID NAME: SIGINT, exit status 0 within 10 s
  kill -INT "$1" 2>/dev/null || true
  local status=0
  timeout 10 tail --pid="$1" -f /dev/null || true
  wait "$1" || status=$?
  cat "$WORK/$2.out"
  [ "$status" -eq 0 ]
}
check "autotrans-nmpc exits cleanly" stop_status $nmpc nmpc
check "autotrans-indi exits cleanly" stop_status $indi indi
check "autotrans-estimator exits cleanly" stop_status $estimator estimator
check "autotrans-state-estimator exits cleanly" stop_status $state_estimator state_estimator
check "no sample rejected, no non-finite output skipped" bash -c \
  "grep -q '0 non-finite skipped.*, 0 samples rejected' '$WORK/nmpc.out' &&
   grep -q '0 non-finite skipped, 0 samples rejected' '$WORK/indi.out' &&
   grep -q '0 non-finite skipped, 0 samples rejected' '$WORK/estimator.out' &&
   grep -q '0 out of order, 0 samples rejected' '$WORK/state_estimator.out'"

check "hover within 3 cm of the start, segment tracked within 5 cm, its end within 5 cm" python3 - "$WORK/truth.csv" <<'PY'
import csv, math, sys
rows = [r for r in csv.DictReader(l for l in open(sys.argv[1]) if not l.startswith("#"))]
def err(r, x):
    return math.dist((float(r["payload_x"]), float(r["payload_y"]), float(r["payload_z"])), (x, 0.0, 1.0))
hover = max(err(r, 0.0) for r in rows if 1.0 <= float(r["t"]) <= 3.0)
end = max(err(r, 0.5) for r in rows if float(r["t"]) >= 7.5)
def reference_x(t):
    s = min(max((t - 3.0) / 4.0, 0.0), 1.0)
    return 0.5 * (10 * s**3 - 15 * s**4 + 6 * s**5)
moving = max(err(r, reference_x(float(r["t"]))) for r in rows if 3.0 <= float(r["t"]) <= 7.0)
print(f"payload: max hover error {100 * hover:.2f} cm (1-3 s), max tracking error {100 * moving:.2f} cm (3-7 s), "
      f"max error at the segment end {100 * end:.2f} cm (7.5-8 s)")
sys.exit(0 if hover < 0.03 and moving < 0.05 and end < 0.05 else 1)
PY
sleep 0.5
check "nothing left in /dev/shm" bash -c "[ -z \"\$(ls /dev/shm 2>/dev/null | grep -E '^((sem\\.)?fastrtps_|fast_datasharing)' || true)\" ]"
finish
