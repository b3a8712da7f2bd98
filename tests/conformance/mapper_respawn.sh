#!/usr/bin/env bash
# SIGKILL of the mapper mid-flight with the launcher's respawn, and its checkpoint
# (docs/reliability.md, "Respawn"; config/mapper.yaml checkpoint_*; mapper/checkpoint.hpp).
# A real-time unknown-map mission (`respawn: on-failure`): a floor-to-ceiling wall 5.5 m
# ahead, 10 cm thick (a panel: the camera sees its face from the start, so the first
# plan goes around it; a thicker wall's sides are seen only at a grazing angle, and the
# first plans cut the corner behind its face); goal 1 beyond the wall, goal 2 1.5 m to the side, goal 3 back near the
# start, straight through the wall from goal 2. The vehicle keeps its heading (yaw 0),
# so from goal 1 on the camera looks away from the wall: only the map remembers it. The
# mapper is SIGKILLed 1 s after goal 2 was sent, while the vehicle flies sideways; the
# launcher starts it again after 0.5 s and it goes on from its checkpoint
# (mapper.checkpoint in the report folder, written every checkpoint_period_s = 1 s).
# A mapper_map_reader beside the flight reads the map as the planner does.
# Asserted: the mission exits 0 with 3 of 3 goals and no contact; the launcher respawned
# the mapper once and the new one restored the checkpoint; the new mapper's versions go
# on above every version of the old one (so none of its increments names an old
# version as its base); the first map of the new mapper the reader applied holds at
# least 90 % of the occupied leaves the reader had before the kill, and of the wall's
# voxels; the kill to that map is under 5 s; the frames lost (the simulated time of the
# kill, estimated from the reader's stamps and wall clock, minus the newest frame in the
# restored tree) span at most 1.5 s; the planner refused no increment.
# The same flight once more with the checkpoint deleted at the kill (what a mapper
# without one does): printed, and asserted where it is deterministic: the new mapper's
# versions start again below the old one's, the first map of it the reader applied
# holds nothing of the wall, and the planner, whose map it replaced, plans goal 3
# straight through the wall (then the vehicle meets it).
# Then a damaged checkpoint: the mapper refuses it, names the file, exits 1.
# The camera is lighter than config/sim.yaml's (80 x 60 at 10 Hz): at 160 x 120, 20 Hz
# the mapper does not keep up in real time on a 2-core machine (docs/benchmarks.md,
# "Mapper") and the vehicle met the wall before its map showed it.
# Real time needs a build that keeps it: under AddressSanitizer the test skips.
source "$(dirname "$0")/lib.sh"
if [ -n "${ASAN_OPTIONS:-}" ]; then
  echo "SKIP: real-time flights are not measured under AddressSanitizer"
  exit 77
fi
cat > "$WORK/scenario.yaml" <<YAML
format: autotrans-scenario/1
name: wall-behind
bounds: {min: [-3.0, -4.0, 0.0], max: [12.0, 4.0, 3.0]}
start: {payload: [0.0, 0.0, 1.0]}
goal: {payload: [10.0, 0.0, 1.0]}
obstacles:
  - box: {min: [5.5, -1.2, 0.0], max: [5.6, 1.2, 3.0]}
YAML
cat > "$WORK/mission.yaml" <<YAML
format: autotrans-mission/1
name: mapper-respawn
scenario: scenario.yaml
map: unknown
clock: realtime
respawn: on-failure
time_limit_s: 60
seed: 4
disturbances:
  depth.width: 80
  depth.height: 60
  depth.rate_hz: 10
goals:
  - payload: [10.0, 0.0, 1.0]
    hold_s: 0.5
  - payload: [10.0, 1.5, 1.0]
    hold_s: 2.0
  - payload: [0.0, -0.5, 1.0]
YAML
# The wall's box for the reader: its face at x = 5.5 and the voxel on either side (depth
# noise), above the floor's voxels.
WALL=(--box 5.4 -1.2 0.3 5.7 1.2 2.7)

# fly LABEL KEEP: the mission with a map reader beside it; the mapper killed 1 s after
# goal 2 was sent; KEEP=no deletes the checkpoint at the kill. Sets KILL_WALL (s since
# the epoch) and STATUS.
fly() {
  local label=$1 keep=$2 out="$WORK/$1"
  "$BIN/mapper_map_reader" --duration 150 "${WALL[@]}" --log-level warn > "$out.reader" 2>&1 &
  local reader=$!
  "$AUTOTRANS" mission "$WORK/mission.yaml" --out "$out" > "$out.out" 2>&1 &
  local runner=$!
  KILL_WALL=none
  if wait_for_text "$out.out" "goal 2 of 3 sent" 90; then
    sleep 1.0
    local pid
    pid=$(pgrep -f "bin/autotrans-mapper( |$)" | head -n 1 || true)
    if [ -n "$pid" ]; then
      KILL_WALL=$(date +%s.%N)
      kill -KILL "$pid"
      [ "$keep" = yes ] || rm -f "$out/mapper.checkpoint"
    fi
  fi
  STATUS=0
  wait $runner || STATUS=$?
  sleep 0.5
  kill -INT $reader 2>/dev/null || true
  wait $reader 2>/dev/null || true
}

# The reader's samples around the kill: prints "V_BEFORE V_AFTER FIRST_KIND KILL_TO_MAP
# OCC_BEFORE OCC_AFTER BOX_BEFORE BOX_AFTER LOST IGNORED_AFTER SAME_BASE": the largest version
# before the kill and the smallest from the new mapper, the kind of the new mapper's
# first sample the reader got, seconds from the kill to the first map of the new mapper
# the reader applied, the occupied leaves and wall voxels of the reader's map before the
# kill and after that map, the simulated seconds of frames lost (the kill's simulated
# time, from the wall clock and stamps of the last map before it and the first map after
# it with a frame newer than RESTORED_STAMP, minus RESTORED_STAMP, the newest frame in the
# restored tree; "-" without one), and the samples of the new mapper the reader ignored
# (an increment first, when it matched the new writer after its full map: it then waits
# for the next full map, as the planner does). Samples received less than 0.4 s after the
# kill are the old mapper's (the launcher waits 0.5 s before it starts the new one).
# Last, SAME_BASE: increments of the new mapper on a version the old one also published
# (a reader holding the old one's, that missed the new one's full maps, would apply them
# to the wrong base; only its waiting for a full map stops it).
around_kill() {  # around_kill READER_FILE KILL_WALL RESTORED_STAMP|-
  python3 - "$@" <<'PY'
import re, sys
kill = float(sys.argv[2])
restored = None if sys.argv[3] == "-" else float(sys.argv[3])
pattern = re.compile(r"^version (\d+) (full|incremental) on (\d+), \d+ bytes: (.*) \(at [0-9.]+ s\) "
                     r"occupied (\d+) stamp ([0-9.]+) wall ([0-9.]+) in box (\d+)$")
before, after = [], []
for line in open(sys.argv[1]):
    m = pattern.match(line.strip())
    if not m:
        continue
    s = dict(version=int(m[1]), kind=m[2], base=int(m[3]), what=m[4], occupied=int(m[5]), stamp=float(m[6]), wall=float(m[7]),
             box=int(m[8]))
    (before if s["wall"] < kill + 0.4 else after).append(s)
applied_before = [s for s in before if s["what"] == "applied"]
applied_after = [s for s in after if s["what"] == "applied"]
if not applied_before or not applied_after:
    print("none")
    sys.exit()
last, first = applied_before[-1], applied_after[0]
lost = "-"
if restored is not None:
    fresh = [s for s in after if s["stamp"] > restored + 1e-6]
    if fresh:
        rate = (fresh[0]["stamp"] - last["stamp"]) / (fresh[0]["wall"] - last["wall"])
        lost = f"{last['stamp'] + (kill - last['wall']) * rate - restored:.2f}"
print(max(s["version"] for s in before), min(s["version"] for s in after), after[0]["kind"],
      f"{first['wall'] - kill:.2f}", last["occupied"], first["occupied"], last["box"], first["box"], lost,
      sum(1 for s in after if s["what"] != "applied"),
      sum(1 for s in after if s["kind"] == "incremental" and s["base"] in {b["version"] for b in before}))
PY
}

# Plans to goal 3 (those ending at it) in DIR/plans.csv, and how many of them pass
# through the wall (a segment between two samples crossing its plane x = 5.55 within
# |y| < 1.2): prints "PLANS THROUGH".
plans_to_goal3() {  # plans_to_goal3 DIR
  python3 - "$1" <<'PY'
import csv, sys
plans = {}
try:
    for r in csv.DictReader(open(sys.argv[1] + "/plans.csv")):
        plans.setdefault(int(r["plan"]), []).append((float(r["x"]), float(r["y"])))
except OSError:
    pass
def through(path):
    for (x1, y1), (x2, y2) in zip(path, path[1:]):
        if (x1 - 5.55) * (x2 - 5.55) <= 0 and x1 != x2:
            y = y1 + (y2 - y1) * (5.55 - x1) / (x2 - x1)
            if abs(y) < 1.2:
                return True
    return False
to_goal3 = [p for p in plans.values() if abs(p[-1][0]) < 0.2 and abs(p[-1][1] + 0.5) < 0.2]
print(len(to_goal3), sum(through(p) for p in to_goal3))
PY
}

echo "== with the checkpoint"
fly checkpoint yes
R="$WORK/checkpoint/report.json"
log="$WORK/checkpoint/launch.log"
cat "$WORK/checkpoint.out"
check "with the checkpoint: the mapper was killed" test "$KILL_WALL" != none
check "with the checkpoint: the mission exits 0 with 3 of 3 goals (exit $STATUS)" \
  test "$STATUS" -eq 0 -a -s "$R" -a "$(json "$R" "r['goals']['reached']" 2>/dev/null)" = 3
check "with the checkpoint: no contact (every clearance > 0: $(json "$R" "r['min_clearance_m']" 2>/dev/null))" \
  test "$(json "$R" "min(r['min_clearance_m'].values()) > 0" 2>/dev/null)" = True
respawns=$(grep -cE " mapper \([0-9]+\) ended: .*respawning" "$log" 2>/dev/null || true)
check "with the checkpoint: the launcher respawned the mapper once ($respawns)" test "${respawns:-0}" -eq 1
grep -E "restored the map from checkpoint|no checkpoint .* yet|checkpoints written" "$log" || true
check "with the checkpoint: the new mapper restored the checkpoint" \
  grep -qE "uav0/mapper\].*restored the map from checkpoint .*/mapper.checkpoint" "$log"
restored_stamp=$(grep -oE "restored the map from checkpoint .*newest frame at t = [0-9.]+ s" "$log" | \
  grep -oE "[0-9.]+ s$" | cut -d' ' -f1 | head -n 1)
read -r v_before v_after first_kind kill_to_map occ_before occ_after box_before box_after lost ignored_after same_base \
  <<< "$(around_kill "$WORK/checkpoint.reader" "$KILL_WALL" "${restored_stamp:--}" 2>/dev/null || echo none)"
echo "reader: versions up to $v_before before the kill, from $v_after after it (first sample: $first_kind," \
  "$ignored_after ignored); occupied leaves $occ_before -> $occ_after, wall voxels $box_before -> $box_after;" \
  "kill to the first map of the new mapper applied ${kill_to_map} s; frames lost: ${lost} s of simulated time" \
  "(the restored tree's newest frame at ${restored_stamp:-?} s)"
check "with the checkpoint: versions go on rising across the respawn (<= $v_before before, >= $v_after after)" \
  test "${v_after:-0}" -gt "${v_before:-0}"
check "with the checkpoint: no increment of the new mapper names a version of the old one as its base ($same_base)" \
  test "${same_base:-1}" -eq 0
check "with the checkpoint: its first map keeps >= 90 % of the occupied leaves ($occ_before -> $occ_after)" \
  python3 -c "import sys; sys.exit(0 if $occ_after >= 0.9 * $occ_before else 1)"
check "with the checkpoint: ... and the wall ($box_before -> $box_after voxels, > 0)" \
  python3 -c "import sys; sys.exit(0 if $box_after > 0 and $box_after >= 0.9 * $box_before else 1)"
check "with the checkpoint: kill to the first map of the new mapper ${kill_to_map} s (under 5 s)" \
  python3 -c "import sys; sys.exit(0 if float('$kill_to_map') < 5 else 1)"
check "with the checkpoint: frames lost over ${lost} s (at most 1.5 s: the period, 1 s, a map period and the estimate's error)" \
  python3 -c "import sys; sys.exit(0 if '$lost' != '-' and float('$lost') <= 1.5 else 1)"
read -r goal3_plans goal3_through <<< "$(plans_to_goal3 "$WORK/checkpoint")"
check "with the checkpoint: the plans to goal 3 go around the remembered wall ($goal3_through of $goal3_plans through it)" \
  test "$goal3_plans" -ge 1 -a "$goal3_through" -eq 0
check "with the checkpoint: the planner never refused an increment" \
  bash -c "! grep -q 'applies to version' '$log'"
tail -n 3 "$WORK/checkpoint.reader"

echo "== without the checkpoint (deleted at the kill)"
fly without no
R="$WORK/without/report.json"
log="$WORK/without/launch.log"
tail -n 4 "$WORK/without.out"
read -r nv_before nv_after nfirst_kind nkill_to_map nocc_before nocc_after nbox_before nbox_after nlost nignored_after \
  nsame_base \
  <<< "$(around_kill "$WORK/without.reader" "$KILL_WALL" - 2>/dev/null || echo none)"
echo "without: exit $STATUS, goals $(json "$R" "'%d/%d' % (r['goals']['reached'], r['goals']['total'])" 2>/dev/null)," \
  "clearances $(json "$R" "r['min_clearance_m']" 2>/dev/null);" \
  "reader: versions up to $nv_before before, from $nv_after after (first sample: $nfirst_kind, $nignored_after ignored);" \
  "occupied leaves $nocc_before -> $nocc_after, wall voxels $nbox_before -> $nbox_after;" \
  "kill to the first map applied ${nkill_to_map} s; $nsame_base increments of the new mapper on a version the" \
  "old one published"
grep -E "crash|mission failed" "$WORK/without.out" | head -n 2 || true
check "without the checkpoint: the mapper was killed and respawned" \
  grep -qE " mapper \([0-9]+\) ended: .*respawning" "$log"
check "without the checkpoint: the new mapper starts again below the old one's versions ($nv_after <= $nv_before)" \
  test "${nv_after:-1000000}" -le "${nv_before:-0}"
check "without the checkpoint: the first map of the new mapper the reader applied holds none of the wall ($nbox_after)" \
  test "${nbox_after:-1}" = 0
# The planner replaced its map by the new mapper's, which never saw the wall (the camera
# looks away from it): goal 3 is planned straight through it, and the vehicle meets it.
# Asserted when the flight got as far as goal 3 (a real-time flight on a loaded machine
# can end before, starved of CPU: then it is only printed).
read -r goal3_plans goal3_through <<< "$(plans_to_goal3 "$WORK/without")"
if grep -q "goal 3 of 3 sent" "$WORK/without.out"; then
  check "without the checkpoint: the plan to goal 3 goes through the forgotten wall ($goal3_through of $goal3_plans)" \
    test "$goal3_through" -ge 1
  grep -qE "mission failed: crash: .*touched obstacle 0" "$WORK/without.out" &&
    echo "without the checkpoint: the vehicle met the wall"
else
  echo "NOTE: without the checkpoint the flight ended before goal 3 ($(grep -oE 'mission failed: .*' "$WORK/without.out" | head -n 1)); the plan through the wall is not evaluated"
fi

echo "== a damaged checkpoint"
head -c 300 "$WORK/checkpoint/mapper.checkpoint" > "$WORK/damaged.checkpoint"
status=0
timeout 30 "$BIN/autotrans-mapper" --set checkpoint_file="$WORK/damaged.checkpoint" --log-level warn \
  > "$WORK/damaged.out" 2>&1 || status=$?
cat "$WORK/damaged.out"
check "a truncated checkpoint: the mapper exits 1 (got $status) naming the file and refusing it" \
  test $status -eq 1 -a -n "$(grep -F "$WORK/damaged.checkpoint: truncated" "$WORK/damaged.out" | grep refused)"
finish
