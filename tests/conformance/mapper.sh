#!/usr/bin/env bash
# autotrans-mapper with the simulator bridge (depth_points from the warehouse scenario):
# in lockstep, the map on uav0/map holds occupied voxels on the wall 5 m ahead of the
# vehicle and none in the free space before it, and two runs publish the same map
# stream; in real time, a reader that joins late gets a full map and applies increments
# on it.
source "$(dirname "$0")/lib.sh"
SCENARIO="$(dirname "$0")/../../config/scenarios/warehouse.yaml"  # wall x in [5, 5.3], y < -0.2
WALL=(--box 4.9 -3.5 0.5 5.5 -0.6 2.5)
FREE=(--free-box 0.8 -3.0 0.5 4.0 -1.0 2.5)
# The fixture's motors hold the payload's height; with the true mount offset the vehicle
# would tip over (sim_bridge.sh does the same).
OFF=(--set mismatch.mount_offset_x=0 --set mismatch.mount_offset_y=0 --set mismatch.mount_offset_z=0)

run_lockstep() {  # NAME
  "$BIN/mapper_map_reader" --duration 60 "${WALL[@]}" "${FREE[@]}" --min-increments 5 --log-level warn \
    > "$WORK/$1.reader" 2>&1 &
  local reader=$!
  sleep 0.3
  "$BIN/lockstep_fixture" motors --clock sim --lockstep --log-level warn > "$WORK/$1.motors" 2>&1 &
  local motors=$!
  sleep 0.3
  "$BIN/autotrans-mapper" --clock sim --lockstep --log-level warn > "$WORK/$1.mapper" 2>&1 &
  local mapper=$!
  # The clock starts only once the reader has matched the mapper's map writer (and a
  # moment more for the writer's side of the match): the map is latched with depth 1,
  # so a reader matched after the first increments would get an increment first (a
  # fresh-clone CI run, 2026-12-21, saw 19 increments ignored that way).
  local i
  for i in $(seq 1 300); do grep -q '^matched$' "$WORK/$1.reader" && break; sleep 0.1; done
  grep -q '^matched$' "$WORK/$1.reader" || { echo "the reader did not match the mapper within 30 s"; return 1; }
  sleep 0.5
  local status=0
  "$BIN/autotrans-sim-bridge" --scenario "$SCENARIO" --duration 3 --lockstep --participants uav0/motors,uav0/mapper \
    "${OFF[@]}" --log-level warn > "$WORK/$1.bridge" 2>&1 || status=$?
  cat "$WORK/$1.bridge"
  sleep 1  # the last updates reach the reader
  stop_within 20 $mapper $motors
  kill -INT $reader 2>/dev/null || true
  local reader_status=0
  wait $reader || reader_status=$?
  cat "$WORK/$1.mapper"
  tail -5 "$WORK/$1.reader"
  [ $status -eq 0 ] && [ $reader_status -eq 0 ]
}

check "lockstep run 1: the reader applied a full map and increments, the wall occupied, the way before it free" \
  run_lockstep one
check "lockstep run 1 was reproducible" grep -q "reproducible$" "$WORK/one.bridge"
# 60 frames in 3 s at 20 Hz; a frame captured after step k is named by the clock of step
# k + 1, so the mapper's last period (t = 2.9 s) sees those up to t = 2.851 s: 58.
check "lockstep run 1: the mapper fused 58 frames and published updates" \
  grep -qE "^mapper: 58 frames fused, [1-9][0-9]* updates" "$WORK/one.mapper"
check "lockstep run 1: no update was ignored" grep -q "ignored: 0$" "$WORK/one.reader"
check "lockstep run 2" run_lockstep two
check "the two lockstep runs published the same map stream (versions, kinds, bases, sizes)" \
  cmp <(grep '^version' "$WORK/one.reader" | sed 's/ (at .*//') <(grep '^version' "$WORK/two.reader" | sed 's/ (at .*//')

# Real time: the mapper on the wall clock; a reader joins 4 s later. The vehicle hovers,
# so after the first frames little changes and increments are few; a full map follows
# the last increment within full_period_s (2 s), and the latched sample is a full map
# then.
"$BIN/lockstep_fixture" motors --log-level warn > "$WORK/rt.motors" 2>&1 &
motors=$!
"$BIN/autotrans-mapper" --log-level warn > "$WORK/rt.mapper" 2>&1 &
mapper=$!
sleep 0.3
"$BIN/autotrans-sim-bridge" --scenario "$SCENARIO" --duration 12 "${OFF[@]}" --log-level warn > "$WORK/rt.bridge" 2>&1 &
bridge=$!
sleep 4
check "real time: a late-joining reader gets a full map with the wall in it" \
  "$BIN/mapper_map_reader" --duration 7 "${WALL[@]}" --log-level warn > "$WORK/late.reader" 2>&1 ||
  { cat "$WORK/late.reader"; false; }
tail -4 "$WORK/late.reader"
# Counted, not timed (a slow machine, an ASan build, must not fail it): between two full
# maps the mapper sends at most rate_hz x full_period_s = 20 increments, so the late
# reader's first full map comes after the latched sample and at most 20 increments more:
# at most 21 other samples. (On 2026-12-21 under
# AddressSanitizer it came 3.2 s after the reader's start, after 1 other sample.)
check "real time: the late reader's full map came after at most 21 other samples" python3 - "$WORK/late.reader" <<'PY'
import re, sys
lines = [l for l in open(sys.argv[1]) if l.startswith("version ")]
full = [l for l in lines if " full on " in l and ": applied" in l]
if not full: sys.exit("no full map applied")
at = re.search(r"\(at ([0-9.]+) s\)", full[0])  # the reader prints the time only when it has one
print(f"first full map applied{f' at {float(at.group(1)):.3f} s' if at else ''}, after {lines.index(full[0])} other samples")
sys.exit(0 if lines.index(full[0]) <= 21 else 1)
PY
wait $bridge || true
kill -INT $mapper $motors 2>/dev/null || true
status=0; wait $mapper || status=$?
check "real time: SIGINT ends the mapper with exit 0 (got $status)" test $status -eq 0
wait $motors 2>/dev/null || true
check "nothing left in /dev/shm" test -z "$(dds_shm_files)"
finish
