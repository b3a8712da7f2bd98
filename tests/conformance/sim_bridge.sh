#!/usr/bin/env bash
# The simulator bridge in lockstep with a controller participant: bit-identical
# ground truth twice; the sensors arrive at their configured rates in sim time; a
# NaN motor command is rejected and counted while the simulation goes on.
source "$(dirname "$0")/lib.sh"
HERE=$(cd "$(dirname "$0")" && pwd)
BRIDGE="$BIN/autotrans-sim-bridge"
OFF=(--set mismatch.mount_offset_x=0 --set mismatch.mount_offset_y=0 --set mismatch.mount_offset_z=0)

run_lockstep() {  # LOG
  "$BIN/lockstep_fixture" motors --clock sim --lockstep --log-level warn &
  local motors=$!
  local status=0
  "$BRIDGE" --scenario "$HERE/scenarios/open_room.yaml" --duration 2 --lockstep --participants uav0/motors \
    "${OFF[@]}" --log "$1" --log-level warn > "$1.out" || status=$?
  cat "$1.out"
  kill -INT $motors 2>/dev/null || true
  wait $motors 2>/dev/null || true
  return $status
}
check "lockstep run 1: every step answered" run_lockstep "$WORK/one.csv"
check "lockstep run 2: every step answered" run_lockstep "$WORK/two.csv"
check "the two runs are bit-identical" cmp -s "$WORK/one.csv" "$WORK/two.csv"
check "the controller lifted the payload from 1.0 to about 1.2 m" python3 - "$WORK/one.csv" <<'PY'
import csv, sys
rows = [r for r in csv.DictReader(l for l in open(sys.argv[1]) if not l.startswith("#"))]
z = float(rows[-1]["payload_z"])
print(f"payload height after 2 s: {z:.4f} m")
sys.exit(0 if abs(z - 1.2) < 0.03 else 1)
PY

# Real time: rates in the sensor topics.
"$BRIDGE" --scenario "$HERE/scenarios/open_room.yaml" --duration 6 "${OFF[@]}" --log-level warn > "$WORK/rt.out" &
bridge=$!
"$AUTOTRANS" topic hz uav0/mocap --duration 3 > "$WORK/mocap_hz.txt" &
"$AUTOTRANS" topic hz uav0/imu --duration 3 > "$WORK/imu_hz.txt" &
timeout 4 "$AUTOTRANS" topic echo uav0/depth_points -n 1 > "$WORK/depth.yaml" &
sleep 1
# 100 ms apart: the bridge's reader keeps only the newest command (the setpoint profile),
# so a delivered sample is replaced before it is taken only if the listener stalls for
# 0.1 s. 20 ms apart, one of the 5 was lost that way once under AddressSanitizer (CI,
# 2026-12-21, when the reader still kept 4).
check "a foreign writer sent 5 NaN motor commands and the bridge acknowledged them" \
  "$BIN/raw_publisher" uav0/motor_command 5 0 0 100
wait $bridge || true
rate_of() { grep -oE 'average rate [0-9.]+' "$1" | tail -n 1 | awk '{print $3}'; }
mocap_rate=$(rate_of "$WORK/mocap_hz.txt"); imu_rate=$(rate_of "$WORK/imu_hz.txt")
if [ -z "${ASAN_OPTIONS:-}" ]; then
  check "mocap at ${mocap_rate:-?} Hz (configured 200)" python3 -c "import sys; sys.exit(0 if abs(float('${mocap_rate:-0}') - 200) < 20 else 1)"
  check "imu at ${imu_rate:-?} Hz (configured 500)" python3 -c "import sys; sys.exit(0 if abs(float('${imu_rate:-0}') - 500) < 50 else 1)"
else
  # An AddressSanitizer build keeps neither real time nor up with best-effort sensor
  # streams on this machine: rates in wall time say nothing there; the plain build checks them.
  echo "SKIP: sensor rates not checked under AddressSanitizer (imu ${imu_rate:-?} Hz, mocap ${mocap_rate:-?} Hz)"
fi
cat "$WORK/rt.out"
check "a depth frame of the room arrived" python3 - "$WORK/depth.yaml" <<'PY'
import re, sys
text = open(sys.argv[1]).read()
values = re.search(r"points_xyz: \[([^\]]*)\]", text)
n = len(values.group(1).split(",")) // 3 if values else 0
print(f"{n} points")
sys.exit(0 if n > 1000 else 1)
PY
check "the 5 NaN motor commands were rejected and counted" grep -q "5 motor commands rejected" "$WORK/rt.out"
check "and the simulation went on to the end" grep -q "^sim: 6000 steps" "$WORK/rt.out"
finish
