#!/usr/bin/env bash
# Estimator gone: the NMPC drops an external force older than external_forces_max_age_s
# (0.5 s, by the clock in use). Without an estimator, one bogus force sample (5 N
# sideways on the quadrotor, stamped at t = 0 of the simulated clock) reaches the NMPC
# before a 6 s lockstep hover. With the age limit the NMPC flies with the force only until
# t = 0.5 s, says so, and the payload is back within 3 cm of the start from t = 4 s on;
# with the limit lifted (1000 s) it keeps compensating a force that is not there and
# the payload stays off by more than 10 cm (the figure the limit removes).
source "$(dirname "$0")/lib.sh"
HERE=$(cd "$(dirname "$0")" && pwd)
SCENARIO="$HERE/scenarios/open_room.yaml"   # start payload (0, 0, 1)

fly() {  # fly NAME MAX_AGE: prints the payload's largest distance from the start over 4-6 s
  local name=$1 age=$2 common=(--clock sim --lockstep --log-level info)
  "$BIN/autotrans-state-estimator" "${common[@]}" > "$WORK/$name.state_estimator.out" 2>&1 &
  local state_estimator=$!
  "$BIN/autotrans-nmpc" --set external_forces_max_age_s="$age" "${common[@]}" > "$WORK/$name.nmpc.out" 2>&1 &
  local nmpc=$!
  "$BIN/autotrans-indi" --set mode=indi "${common[@]}" > "$WORK/$name.indi.out" 2>&1 &
  local indi=$!
  "$AUTOTRANS" topic pub external_forces \
    '{header: {stamp_ns: 1}, force_quad: {x: 0.0, y: 5.0, z: 0.0}, force_payload: {x: 0.0, y: 0.0, z: 0.0}}' \
    --count 1 --wait 10 --clock sim --lockstep > "$WORK/$name.pub.out" 2>&1
  local sim_status=0
  "$BIN/autotrans-sim-bridge" --scenario "$SCENARIO" --duration 6 --lockstep --participants uav0/state_estimator,uav0/nmpc,uav0/indi \
    --log "$WORK/$name.truth.csv" --ground-truth-rate 100 --log-level warn > "$WORK/$name.sim.out" 2>&1 || sim_status=$?
  stop_within 20 $nmpc $indi $state_estimator
  [ $sim_status -eq 0 ] || { cat "$WORK/$name.sim.out" >&2; echo "sim bridge exit $sim_status" >&2; }
  python3 - "$WORK/$name.truth.csv" <<'PY'
import csv, math, sys
rows = [r for r in csv.DictReader(l for l in open(sys.argv[1]) if not l.startswith("#"))]
print(max(math.dist((float(r["payload_x"]), float(r["payload_y"]), float(r["payload_z"])), (0.0, 0.0, 1.0))
          for r in rows if 4.0 <= float(r["t"]) <= 6.0))
PY
}

limited=$(fly limited 0.5)
lifted=$(fly lifted 1000)
cat "$WORK/limited.pub.out"
echo "payload's largest offset over 4-6 s: $limited m with the 0.5 s age limit, $lifted m without it"
check "the NMPC says it flies without the stale force" \
  grep -q "external forces .* old (limit 0.50 s): flying without them" "$WORK/limited.nmpc.out"
check "with the age limit the payload is back within 3 cm ($limited m)" \
  python3 -c "import sys; sys.exit(0 if float('$limited') < 0.03 else 1)"
check "without it the stale force keeps it off by more than 10 cm ($lifted m)" \
  python3 -c "import sys; sys.exit(0 if float('$lifted') > 0.10 else 1)"
sleep 0.5
check "nothing left in /dev/shm" bash -c "[ -z \"\$(ls /dev/shm 2>/dev/null | grep -E '^((sem\\.)?fastrtps_|fast_datasharing)' || true)\" ]"
finish
