#!/usr/bin/env bash
# The rate loop's maximum input ages (docs/contract.md "Maximum ages", input_selection.hpp):
# two lockstep hovers of 7 s (state estimator, force estimator, NMPC, INDI, simulator
# bridge) with the simulator's sensor faults (config/sim.yaml `faults.*`):
#   R: no rotor speed telemetry over [3.0, 4.0) s. INDI falls back to the rate PID once
#      the newest speeds are older than rotor_speeds_max_age_s (0.02 s), says so in its log
#      and heartbeat (DEGRADED), and flies INDI again with the first sample after the gap;
#      the payload stays within 3 cm of its hover point and the bridge's failsafe never
#      flies.
#   I: no quadrotor IMU sample over [3.0, 3.3) s. INDI commands nothing once the newest
#      gyro sample is older than imu_max_age_s (0.02 s); the bridge's failsafe (a flight
#      controller's: INDI gone) takes over 0.1 s after the last motor command, and the
#      stack flies again when the IMU is back: no crash, the payload within 10 cm of its
#      hover point throughout and within 2 cm over the last second.
# Lockstep: every figure is the same on any machine.
source "$(dirname "$0")/lib.sh"
HERE=$(cd "$(dirname "$0")" && pwd)
SCENARIO="$HERE/scenarios/open_room.yaml"   # start payload (0, 0, 1)
DURATION=7

fly() {  # fly NAME SIM_SETTINGS...: heartbeats to $WORK/NAME.health.yaml
  local name=$1; shift
  local sets=() s
  for s in "$@"; do sets+=(--set "$s"); done
  "$AUTOTRANS" topic echo health > "$WORK/$name.health.yaml" 2> /dev/null &
  local echo_pid=$!
  local common=(--clock sim --lockstep)
  "$BIN/autotrans-state-estimator" "${common[@]}" --log-level warn > "$WORK/$name.state_estimator.out" 2>&1 &
  local state_estimator=$!
  "$BIN/autotrans-estimator" "${common[@]}" --log-level warn > "$WORK/$name.estimator.out" 2>&1 &
  local estimator=$!
  "$BIN/autotrans-nmpc" "${common[@]}" --log-level warn > "$WORK/$name.nmpc.out" 2>&1 &
  local nmpc=$!
  "$BIN/autotrans-indi" --set mode=indi "${common[@]}" --log-level info > "$WORK/$name.indi.out" 2>&1 &
  local indi=$!
  wait_for_text "$WORK/$name.health.yaml" '^participant: "indi"$' 30 ||
    echo "note: no heartbeat of INDI seen within 30 s"
  local sim_status=0
  "$BIN/autotrans-sim-bridge" --scenario "$SCENARIO" --duration $DURATION --lockstep \
    --participants uav0/state_estimator,uav0/estimator,uav0/nmpc,uav0/indi "${sets[@]}" \
    --log "$WORK/$name.truth.csv" --ground-truth-rate 100 --log-level warn > "$WORK/$name.sim.out" 2>&1 || sim_status=$?
  echo "$sim_status" > "$WORK/$name.sim.status"
  stop_within 20 $nmpc $indi $estimator $state_estimator
  stop_within 10 $echo_pid
  cat "$WORK/$name.sim.out"
  grep -E "t = |indi \(" "$WORK/$name.indi.out" | sed "s/^/$name: /" || true
}

# payload_offsets TRUTH T0 T1: the payload's largest distance (m) from its hover point
# (0, 0, 1) over [T0, T1] s.
payload_offset() {
  python3 - "$@" <<'PY'
import csv, math, sys
rows = [r for r in csv.DictReader(l for l in open(sys.argv[1]) if not l.startswith("#"))]
t0, t1 = float(sys.argv[2]), float(sys.argv[3])
print(max(math.dist((float(r["payload_x"]), float(r["payload_y"]), float(r["payload_z"])), (0.0, 0.0, 1.0))
          for r in rows if t0 <= float(r["t"]) <= t1))
PY
}
below() { python3 -c "import sys; sys.exit(0 if float(sys.argv[1]) < float(sys.argv[2]) else 1)" "$1" "$2"; }
# the times (s) of INDI's log lines matching PATTERN, space-separated
times_of() { sed -nE "s/.*at t = ([0-9.]+) s: $2.*/\1/p" "$WORK/$1.indi.out" | tr '\n' ' '; }
# heartbeat_changes NAME: INDI's distinct (state, detail) in order, one per line
heartbeat_changes() {
  python3 - "$WORK/$1.health.yaml" <<'PY'
import sys, yaml
last = None
for b in yaml.safe_load_all(open(sys.argv[1])):
    if b and b.get("participant") == "indi" and (b["state"], b["detail"]) != last:
        last = (b["state"], b["detail"])
        print(*last, sep=" | ")
PY
}

fly R faults.rotor_speeds_dropout_start_s=3.0 faults.rotor_speeds_dropout_duration_s=1.0
fly I faults.imu_dropout_start_s=3.0 faults.imu_dropout_duration_s=0.3

check "R: 7 s simulated, every lockstep step answered, no failsafe step of the bridge" bash -c \
  "[ \$(cat '$WORK/R.sim.status') -eq 0 ] &&
   grep -q '^sim: 7000 steps.* 0 incomplete lockstep steps, 0 motor commands rejected, 0 failsafe steps; reproducible' '$WORK/R.sim.out'"
# The last speeds before the gap are output at 2.998 s and stamped 2 ms earlier (the
# telemetry's delay): older than 0.02 s from 3.016 s on; the first after it at 4.0 s.
fallback=$(times_of R "rotor_speeds .* old \(limit 0.020 s\): flying the rate PID instead of INDI")
again=$(times_of R "imu and rotor_speeds fresh again: flying INDI")
echo "R: fell back to the rate PID at t = ${fallback:-never}s, INDI again at t = ${again:-never}s"
check "R: the rate PID takes over once the speeds are 0.02 s old (3.016 to 3.022 s: $fallback), once" \
  python3 -c "import sys; t = '$fallback'.split(); sys.exit(0 if len(t) == 1 and 3.016 <= float(t[0]) <= 3.022 else 1)"
check "R: INDI flies again within 4 ms of the first sample after the gap (4.000 to 4.004 s: $again), once" \
  python3 -c "import sys; t = '$again'.split(); sys.exit(0 if len(t) == 1 and 4.0 <= float(t[0]) <= 4.004 else 1)"
cycles=$(sed -nE 's/.* ([0-9]+) rate PID fallback cycles.*/\1/p' "$WORK/R.indi.out")
check "R: INDI counted its rate PID cycles: 488 to 494 in the 0.98 s ($cycles)" \
  bash -c "[ -n '$cycles' ] && [ '$cycles' -ge 488 ] && [ '$cycles' -le 494 ]"
heartbeat_changes R > "$WORK/R.changes"
sed 's/^/R heartbeat: /' "$WORK/R.changes"
degraded='PARTICIPANT_DEGRADED | rotor_speeds stale: flying the rate PID'
check "R: the heartbeat went DEGRADED naming the rotor speeds, once, then RUNNING" bash -c \
  "[ \"\$(grep -cxF '$degraded' '$WORK/R.changes' || true)\" = 1 ] &&
   [ \"\$(grep -A1 -xF '$degraded' '$WORK/R.changes' | tail -n 1)\" = 'PARTICIPANT_RUNNING | indi' ]"
offset=$(payload_offset "$WORK/R.truth.csv" 1 7)
echo "R: the payload's largest offset from its hover point over 1-7 s: $offset m"
check "R: the payload stays within 3 cm of its hover point over 1-7 s ($offset m)" below "$offset" 0.03

check "I: 7 s simulated, no crash, every lockstep step answered" bash -c \
  "[ \$(cat '$WORK/I.sim.status') -eq 0 ] && grep -q '^sim: 7000 steps.* 0 incomplete lockstep steps' '$WORK/I.sim.out'"
stopped=$(times_of I "imu .* old \(limit 0.020 s\): not commanding; the flight controller's failsafe takes over")
resumed=$(times_of I "imu and rotor_speeds fresh again: flying INDI")
echo "I: INDI stopped commanding at t = ${stopped:-never}s, flew again at t = ${resumed:-never}s"
# The last gyro sample before the gap is output at 2.998 s: older than 0.02 s from 3.018 s.
check "I: INDI stops commanding once the gyro is 0.02 s old (3.018 to 3.022 s: $stopped), once" \
  python3 -c "import sys; t = '$stopped'.split(); sys.exit(0 if len(t) == 1 and 3.018 <= float(t[0]) <= 3.022 else 1)"
check "I: and flies again within 4 ms of the IMU's return (3.300 to 3.304 s: $resumed)" \
  python3 -c "import sys; t = '$resumed'.split(); sys.exit(0 if len(t) == 1 and 3.3 <= float(t[0]) <= 3.304 else 1)"
steps=$(sed -nE 's/^sim: .* ([0-9]+) failsafe steps.*/\1/p' "$WORK/I.sim.out")
# The last motor command is stamped about 3.018 s: the bridge's failsafe flies from
# 0.1 s after it until INDI's first command after the gap, about 3.30 s.
check "I: the bridge's failsafe flew the gap from 0.1 s after the last motor command: 170 to 190 steps ($steps)" \
  bash -c "[ -n '$steps' ] && [ '$steps' -ge 170 ] && [ '$steps' -le 190 ]"
heartbeat_changes I > "$WORK/I.changes"
sed 's/^/I heartbeat: /' "$WORK/I.changes"
check "I: INDI's heartbeat named the IMU (DEGRADED) and was RUNNING at the end" bash -c \
  "grep -qxF \"PARTICIPANT_DEGRADED | imu stale: not commanding (the flight controller's failsafe flies)\" '$WORK/I.changes' &&
   [ \"\$(grep -v '^PARTICIPANT_STOPPING' '$WORK/I.changes' | tail -n 1)\" = 'PARTICIPANT_RUNNING | indi' ]"
worst=$(payload_offset "$WORK/I.truth.csv" 1 7)
settled=$(payload_offset "$WORK/I.truth.csv" 6 7)
echo "I: the payload's largest offset from its hover point: $worst m over 1-7 s, $settled m over 6-7 s"
check "I: the payload within 10 cm of its hover point throughout ($worst m)" below "$worst" 0.10
check "I: and within 2 cm over the last second ($settled m)" below "$settled" 0.02
sleep 0.5
check "nothing left in /dev/shm" bash -c "[ -z \"\$(ls /dev/shm 2>/dev/null | grep -E '^((sem\\.)?fastrtps_|fast_datasharing)' || true)\" ]"
finish
