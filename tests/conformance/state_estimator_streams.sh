#!/usr/bin/env bash
# The state estimator's rule for bad input (docs/state_estimator.md, "Stream faults"):
# a stream that stops is reported, and `state` stops rather than being extrapolated past
# the stream's horizon; a motion-capture outlier is rejected and counted. Two lockstep
# hovers of 7 s (state estimator, force estimator, NMPC, INDI, simulator bridge) with the
# simulator's faults (config/sim.yaml `faults.*`):
#   A: no motion capture output over [3.0, 3.5) s, and the frame output at 5.0 s with its
#      quadrotor position 0.3 m off along y;
#   B: the same dropout, no outlier.
# Asserted on A: the estimator stops publishing at its first task after its newest frame
# (stamped 2.991 s: output at 2.995 s, 4 ms latency) is 0.1 s old, i.e. after 3.091 s,
# and logs it with the time; no `state` on the bus is stamped in (3.091, 3.5) s, with
# samples on both sides of that gap; `state` is published again within 10 ms of the first
# frame after the dropout; the heartbeats go DEGRADED naming both motion-capture parts
# (and no other stream) and then RUNNING; the payload stays within 5 cm of its hover
# point throughout and within 1.5 cm from 1.5 s after the dropout on. Against B: exactly
# one more quadrotor frame rejected, none more of the payload, the payload within 0.5 mm
# of B's at every step (the outlier cost one frame's information, not 0.3 m); no
# re-initialisation in either. Lockstep: every figure is the same on any machine.
source "$(dirname "$0")/lib.sh"
HERE=$(cd "$(dirname "$0")" && pwd)
SCENARIO="$HERE/scenarios/open_room.yaml"   # start payload (0, 0, 1)
DROPOUT_START=3.0 DROPOUT_S=0.5 OUTLIER_T=5.0 OUTLIER_Y=0.3 DURATION=7

fly() {  # fly NAME OBSERVE SIM_SETTINGS...: OBSERVE=1 also echoes `state` and `health` to $WORK/NAME.*.yaml
  local name=$1 observe=$2; shift 2
  local sets=() s
  for s in "$@"; do sets+=(--set "$s"); done
  local echoes=()
  if [ "$observe" = 1 ]; then
    "$AUTOTRANS" topic echo health > "$WORK/$name.health.yaml" 2> /dev/null &
    echoes+=($!)
    "$AUTOTRANS" topic echo state > "$WORK/$name.state.yaml" 2> /dev/null &
    echoes+=($!)
  fi
  local common=(--clock sim --lockstep)
  "$BIN/autotrans-state-estimator" "${common[@]}" --log-level info > "$WORK/$name.state_estimator.out" 2>&1 &
  local state_estimator=$!
  "$BIN/autotrans-estimator" "${common[@]}" --log-level warn > "$WORK/$name.estimator.out" 2>&1 &
  local estimator=$!
  "$BIN/autotrans-nmpc" "${common[@]}" --log-level warn > "$WORK/$name.nmpc.out" 2>&1 &
  local nmpc=$!
  "$BIN/autotrans-indi" --set mode=indi "${common[@]}" --log-level warn > "$WORK/$name.indi.out" 2>&1 &
  local indi=$!
  if [ "$observe" = 1 ]; then
    # The estimator's first heartbeat reaching the echo shows the observers are matched
    # before the flight starts (the flight's heartbeats come from the same writer).
    wait_for_text "$WORK/$name.health.yaml" '^participant: "state_estimator"$' 30 ||
      echo "note: no heartbeat of the state estimator seen within 30 s"
  fi
  local sim_status=0
  "$BIN/autotrans-sim-bridge" --scenario "$SCENARIO" --duration $DURATION --lockstep \
    --participants uav0/state_estimator,uav0/estimator,uav0/nmpc,uav0/indi "${sets[@]}" \
    --log "$WORK/$name.truth.csv" --ground-truth-rate 100 --log-level warn > "$WORK/$name.sim.out" 2>&1 || sim_status=$?
  echo "$sim_status" > "$WORK/$name.sim.status"
  stop_within 20 $nmpc $indi $estimator $state_estimator
  # Heartbeats in flight are delivered by now (reliable); the last one says STOPPING.
  [ ${#echoes[@]} -eq 0 ] || stop_within 10 "${echoes[@]}"
}

dropout=(faults.mocap_dropout_start_s=$DROPOUT_START faults.mocap_dropout_duration_s=$DROPOUT_S)
fly A 1 "${dropout[@]}" faults.mocap_outlier_time_s=$OUTLIER_T faults.mocap_outlier_jump_y=$OUTLIER_Y
fly B 0 "${dropout[@]}"

for name in A B; do
  cat "$WORK/$name.sim.out"
  check "flight $name: $DURATION s simulated, every lockstep step answered, reproducible" bash -c \
    "[ \$(cat '$WORK/$name.sim.status') -eq 0 ] &&
     grep -q '^sim: 7000 steps.* 0 incomplete lockstep steps, 0 motor commands rejected, 0 failsafe steps; reproducible' '$WORK/$name.sim.out'"
  grep -E "t = |state estimator:" "$WORK/$name.state_estimator.out" | sed "s/^/$name: /" || true
done

check "A: state withheld at its first task after the horizon (newest frame 2.991 s + 0.1 s), and published again within 10 ms of the first frame after the dropout" \
  python3 - "$WORK/A.state_estimator.out" $DROPOUT_START $DROPOUT_S <<'PY'
import re, sys
log, start, length = open(sys.argv[1]).read(), float(sys.argv[2]), float(sys.argv[3])
newest = start - 0.005 - 0.004          # last frame output before the dropout (200 Hz), its stamp (4 ms)
horizon = newest + 0.1                  # timeout.mocap_s
back = start + length                   # first frame output after it
stale = [float(t) for t in re.findall(r"t = ([0-9.]+) s: stale: ", log)]
reasons = re.findall(r"t = [0-9.]+ s: stale: (.*)", log)
again = re.findall(r"t = ([0-9.]+) s: healthy again, state published \(withheld for ([0-9.]+) s\)", log)
print(f"stale at {stale} ({reasons}); healthy again at {again}; horizon {horizon:.3f} s, motion capture back at {back:.3f} s")
ok = (len(stale) == 1 and reasons == ["mocap (quadrotor), mocap (payload); state not published"]
      and horizon < stale[0] <= horizon + 0.002 + 1e-9
      and len(again) == 1 and back <= float(again[0][0]) <= back + 0.010)
sys.exit(0 if ok else 1)
PY

check "A: no state on the bus stamped after the horizon until motion capture is back, samples within 20 ms on both sides" \
  python3 - "$WORK/A.state.yaml" $DROPOUT_START $DROPOUT_S <<'PY'
import re, sys
start, length = float(sys.argv[2]), float(sys.argv[3])
horizon, back = start - 0.009 + 0.1, start + length
# Each sample's header comes first: its stamp, frame and sequence number.
samples = [(int(stamp) * 1e-9, int(seq)) for stamp, seq in
           re.findall(r'^header:\n  stamp_ns: (\d+)\n  frame_id: "world"\n  seq: (\d+)$', open(sys.argv[1]).read(), re.M)]
inside = [s for s in samples if horizon < s[0] < back]
before = max((s for s in samples if s[0] <= horizon), default=None)
after = min((s for s in samples if s[0] >= back), default=None)
print(f"{len(samples)} state samples echoed; last before the gap {before}, first after {after}; "
      f"{len(inside)} inside (horizon {horizon:.3f} s, back {back:.3f} s)")
if before and after:
    print(f"sequence numbers across the gap: {before[1]} -> {after[1]} "
          f"({after[1] - before[1] - 1} samples between them published or lost on the way)")
sys.exit(0 if not inside and before and after and before[0] >= horizon - 0.02 and after[0] <= back + 0.02 else 1)
PY

check "A: heartbeats go DEGRADED naming both motion-capture parts and nothing else, then RUNNING again" \
  python3 - "$WORK/A.health.yaml" <<'PY'
import sys, yaml
beats = [b for b in yaml.safe_load_all(open(sys.argv[1])) if b and b.get("participant") == "state_estimator"]
changes = []
for b in beats:  # the sequence of distinct (state, detail)
    if not changes or changes[-1] != (b["state"], b["detail"]):
        changes.append((b["state"], b["detail"]))
for c in changes:
    print("  ", *c)
degraded = [i for i, c in enumerate(changes) if c[0] == "PARTICIPANT_DEGRADED"]
ok = (len(degraded) == 1
      and changes[degraded[0]][1] == "stale: mocap (quadrotor), mocap (payload); state not published"
      and degraded[0] > 0 and changes[degraded[0] - 1][0] == "PARTICIPANT_RUNNING"
      and degraded[0] + 1 < len(changes) and changes[degraded[0] + 1][0] == "PARTICIPANT_RUNNING")
sys.exit(0 if ok else 1)
PY

counts() {  # counts NAME: "quadrotor payload re-initialisations" rejected, from the exit line
  sed -nE 's/.* outliers rejected \(quadrotor ([0-9]+), payload ([0-9]+)\), ([0-9]+) re-initialisations.*/\1 \2 \3/p' \
    "$WORK/$1.state_estimator.out"
}
read -r a_quad a_payload a_reinit <<< "$(counts A)"
read -r b_quad b_payload b_reinit <<< "$(counts B)"
echo "frames rejected (quadrotor, payload), re-initialisations: A $a_quad $a_payload $a_reinit, B $b_quad $b_payload $b_reinit"
check "the outlier is rejected and counted: one more quadrotor frame rejected in A than in B ($a_quad vs $b_quad), payload alike ($a_payload vs $b_payload)" \
  bash -c "[ -n '$a_quad' ] && [ -n '$b_quad' ] && [ $a_quad -eq $((b_quad + 1)) ] && [ $a_payload -eq $b_payload ]"
# Over the dropout the covariance grows on the IMUs alone, so the first frame after it
# passes the gate: a re-initialisation would mean the estimate drifted beyond its own
# uncertainty.
check "no re-initialisation in either flight (A $a_reinit, B $b_reinit): the first frame after the dropout passes the gate" \
  bash -c "[ '$a_reinit' = 0 ] && [ '$b_reinit' = 0 ]"
# A rejected frame leaves the estimate as if the frame had not come: A differs from B only
# by the information of one clean frame, not by the 0.3 m of the outlier.
check "the rejected outlier left the flight alone: A's payload within 0.5 mm of B's at every step" \
  python3 - "$WORK/A.truth.csv" "$WORK/B.truth.csv" <<'PY'
import csv, math, sys
def payload(path):
    rows = csv.DictReader(l for l in open(path) if not l.startswith("#"))
    return [(r["t"], (float(r["payload_x"]), float(r["payload_y"]), float(r["payload_z"]))) for r in rows]
a, b = payload(sys.argv[1]), payload(sys.argv[2])
same_steps = len(a) == len(b) and all(x[0] == y[0] for x, y in zip(a, b))
worst = max(math.dist(x[1], y[1]) for x, y in zip(a, b))
print(f"{len(a)} and {len(b)} steps; largest payload difference {1000 * worst:.4f} mm")
sys.exit(0 if same_steps and worst < 0.0005 else 1)
PY

# Over the dropout the controllers fly on the last state they got; the disturbance that
# follows is the price of withholding it, and it must stay bounded and die out.
check "the payload stays within 5 cm of its hover point over 1-7 s, and within 1.5 cm from 1.5 s after the dropout on (outlier included)" \
  python3 - "$WORK/A.truth.csv" $DROPOUT_START $DROPOUT_S <<'PY'
import csv, math, sys
start, length = float(sys.argv[2]), float(sys.argv[3])
back = start + length
rows = [r for r in csv.DictReader(l for l in open(sys.argv[1]) if not l.startswith("#"))]
def offset(r):
    return math.dist((float(r["payload_x"]), float(r["payload_y"]), float(r["payload_z"])), (0.0, 0.0, 1.0))
def worst(t0, t1):
    return max(offset(r) for r in rows if t0 <= float(r["t"]) <= t1)
before, blind, recovery, settled = worst(1.0, start), worst(start, back), worst(back, back + 1.5), worst(back + 1.5, 7.0)
print(f"payload's largest offset from its hover point: {100 * before:.2f} cm over 1-{start:g} s, "
      f"{100 * blind:.2f} cm during the dropout, {100 * recovery:.2f} cm over the 1.5 s after it, "
      f"{100 * settled:.2f} cm over {back + 1.5:g}-7 s")
sys.exit(0 if max(before, blind, recovery, settled) < 0.05 and settled < 0.015 else 1)
PY
sleep 0.5
check "nothing left in /dev/shm" bash -c "[ -z \"\$(ls /dev/shm 2>/dev/null | grep -E '^((sem\\.)?fastrtps_|fast_datasharing)' || true)\" ]"
finish
