#!/usr/bin/env bash
# Planner gone (docs/reliability.md): the NMPC flies the trajectory it has to its end and
# holds there. The whole stack in lockstep (state estimator, NMPC, INDI, the planner on
# the open room); a goal 2 m away; the planner is killed with SIGKILL as soon as the NMPC
# reports the trajectory in force. Asserted: the kill came while that trajectory was still
# running; the run goes on without the planner (it is reported lost, no crash); the
# payload is within 5 cm of the goal and slower than 5 cm/s over the last 2 s of the 12.
source "$(dirname "$0")/lib.sh"
SCENARIO="$(dirname "$0")/scenarios/open_room.yaml"   # start payload (0, 0, 1)
common=(--clock sim --lockstep --log-level info)
"$BIN/autotrans-state-estimator" "${common[@]}" > "$WORK/state_estimator.out" 2>&1 &
state_estimator=$!
"$BIN/autotrans-nmpc" "${common[@]}" > "$WORK/nmpc.out" 2>&1 &
nmpc=$!
"$BIN/autotrans-indi" --set mode=indi "${common[@]}" > "$WORK/indi.out" 2>&1 &
indi=$!
# No wall-clock search budget: the plan must not depend on this machine's speed.
"$BIN/autotrans-planner" --scenario "$SCENARIO" --set participant.search_time_budget_ms=0 "${common[@]}" \
  > "$WORK/planner.out" 2>&1 &
planner=$!
( while ! grep -q "tracking a trajectory" "$WORK/nmpc.out" 2>/dev/null; do sleep 0.02; done; kill -KILL $planner ) &
killer=$!
"$AUTOTRANS" topic pub goal '{payload_position: {x: 2.0, y: 0.0, z: 1.0}, yaw: 0.0}' --count 1 --wait 10 \
  --clock sim --lockstep > "$WORK/goal.out" 2>&1
status=0
timeout 200 "$BIN/autotrans-sim-bridge" --scenario "$SCENARIO" --duration 12 --lockstep \
  --participants uav0/state_estimator,uav0/nmpc,uav0/indi --log "$WORK/truth.csv" --ground-truth-rate 100 \
  --log-level warn > "$WORK/sim.out" 2>&1 || status=$?
kill $killer 2>/dev/null || true
wait $killer 2>/dev/null || true
stop_within 20 $nmpc $indi $state_estimator
cat "$WORK/sim.out"
grep "tracking a trajectory" "$WORK/nmpc.out" || true
# "tracking a trajectory of N pieces, D s, from t = S s" and "lost at step K" (1 kHz).
read -r start duration <<< "$(grep -o 'tracking a trajectory of [0-9]* pieces, [0-9.]* s, from t = [0-9.]* s' "$WORK/nmpc.out" |
  head -1 | awk '{print $12, $7}')"
lost_step=$(grep -o 'uav0/planner was lost at step [0-9]*' "$WORK/sim.out" | head -1 | awk '{print $NF}')
echo "trajectory in force from t = ${start:-?} s for ${duration:-?} s; the planner lost at step ${lost_step:-?}"
check "the NMPC had one trajectory" test "$(grep -c 'tracking a trajectory' "$WORK/nmpc.out")" -eq 1
check "the planner died while it was being flown (step $lost_step < end $start + $duration s)" \
  python3 -c "import sys; sys.exit(0 if int('${lost_step:-0}') > 0 and int('${lost_step:-0}') / 1000 < float('${start:-0}') + float('${duration:-0}') else 1)"
check "the run went on without it: lost, no crash (exit $status)" bash -c \
  "[ $status -eq 1 ] && grep -q 'participants lost: uav0/planner' '$WORK/sim.out' && ! grep -q 'crash at' '$WORK/sim.out'"
check "the payload holds at the goal: within 5 cm and slower than 5 cm/s over 10-12 s" python3 - "$WORK/truth.csv" <<'PY'
import csv, math, sys
rows = [r for r in csv.DictReader(l for l in open(sys.argv[1]) if not l.startswith("#"))]
last = [r for r in rows if float(r["t"]) >= 10.0]
off = max(math.dist([float(r["payload_" + a]) for a in "xyz"], (2.0, 0.0, 1.0)) for r in last)
speed = max(math.sqrt(sum(float(r["payload_v" + a]) ** 2 for a in "xyz")) for r in last)
print(f"over 10-12 s: payload within {100 * off:.2f} cm of the goal, at most {100 * speed:.2f} cm/s")
sys.exit(0 if last and off < 0.05 and speed < 0.05 else 1)
PY
"$AUTOTRANS" doctor --fix > /dev/null 2>&1 || true
check "nothing left in /dev/shm after autotrans doctor --fix" test -z "$(dds_shm_files)"
finish
