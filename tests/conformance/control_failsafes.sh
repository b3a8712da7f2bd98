#!/usr/bin/env bash
# NMPC, state, INDI gone (docs/reliability.md), the whole control stack in lockstep.
# The NMPC flies a rest-to-rest segment (1 m along x in 4 s from t = 2 s, a quintic)
# read from a trajectory file; 1.5 to 2.1 s into it (the vehicle near its top speed,
# 0.47 m/s, its pitch rate near the largest) one participant is killed with SIGKILL:
# - the NMPC: autotrans-indi finds rate_thrust_command older than 0.05 s, levels the
#   vehicle and holds the height of that moment on the state (level_hold.hpp). Asserted
#   from 1 s after the kill to the end (5 s later): tilt under 1 degree, quadrotor height
#   within 10 cm of its height at the kill. With the age limit lifted (10 s) INDI flies the
#   NMPC's last command on, its body rates included: the vehicle tilts past 2 degrees,
#   leaves the band or crashes (the figure the limit removes; 4.5 to 13 degrees measured,
#   depending on where in the segment the kill lands).
# - the state estimator: the NMPC finds `state` older than 0.05 s and stops commanding;
#   INDI, without commands and without state, levels on its gyro, holds v_z = 0 on its
#   accelerometer for 1 s (descent_delay) and then descends at 0.5 m/s. Asserted: the
#   quadrotor sinks at 0.3 to 0.7 m/s over 1.5-2.5 s after the kill with a tilt under 5
#   degrees from 1 s after it, and the payload meets the floor (the
#   simulator's crash on contact ends the run) sinking no faster than 0.7 m/s.
# - INDI: the simulator bridge finds motor_command older than 0.1 s and flies its own
#   failsafe, as a flight controller would (bridge/failsafe): level and descend at 0.5 m/s
#   on its rate PID. Asserted: it sinks at 0.3 to 0.7 m/s over 1-2 s after its failsafe
#   began, tilt under 5 degrees from 1 s on, the payload meets the floor no faster than 0.7 m/s.
# SIGKILL leaves the victims' shared-memory files behind: `autotrans doctor --fix`
# removes them (asserted: it found some, and none is left).
# The kill lands when the bridge's ground-truth log reaches t = 3.5 s (it is written in
# blocks, so some 0.1 s later in simulated time); the assertions are relative to the
# simulated time INDI logs when its failsafe begins.
source "$(dirname "$0")/lib.sh"
HERE=$(cd "$(dirname "$0")" && pwd)
SCENARIO="$HERE/scenarios/open_room.yaml"   # start payload (0, 0, 1), floor at z = 0

# x(tau) = 1.0 (10 s^3 - 15 s^4 + 6 s^5), s = tau / 4: ascending coefficients in tau.
cat > "$WORK/segment.json" <<'JSON'
{"format": "autotrans-trajectory/1", "status": "ok", "reason": "", "scenario": "open-room", "backend": "test",
 "pieces": [{"duration": 4.0, "coeffs": [[0.0, 0.0, 0.0, 0.15625, -0.05859375, 0.005859375],
                                         [0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
                                         [1.0, 0.0, 0.0, 0.0, 0.0, 0.0]]}],
 "yaw": {"mode": "constant", "value": 0.0}, "stats": {}}
JSON

# fly NAME VICTIM [indi options...]: the stack, the victim (nmpc or state_estimator)
# killed at t ~ 3.5 s; the bridge's status goes to $WORK/NAME.status.
fly() {
  local name=$1 victim=$2; shift 2
  local common=(--clock sim --lockstep --log-level info)
  "$BIN/autotrans-state-estimator" "${common[@]}" > "$WORK/$name.state_estimator.out" 2>&1 &
  local state_estimator=$!
  "$BIN/autotrans-nmpc" --set trajectory_file="$WORK/segment.json" --set trajectory_start_s=2 "${common[@]}" \
    > "$WORK/$name.nmpc.out" 2>&1 &
  local nmpc=$!
  "$BIN/autotrans-indi" --set mode=indi "$@" "${common[@]}" > "$WORK/$name.indi.out" 2>&1 &
  local indi=$!
  local pid required=uav0/indi
  case $victim in
    nmpc) pid=$nmpc ;;
    state_estimator) pid=$state_estimator ;;
    indi) pid=$indi required=uav0/state_estimator ;;
  esac
  ( while ! python3 - "$WORK/$name.truth.csv" <<'PY' 2>/dev/null; do sleep 0.05; done; kill -KILL $pid
import sys
lines = [l for l in open(sys.argv[1]) if l[:1].isdigit()]
sys.exit(0 if lines and float(lines[-1].split(",")[0]) >= 3.5 else 1)
PY
  ) &
  local killer=$!
  local status=0
  # Neither victim is a required member: the run goes on without it (reported incomplete).
  timeout 200 "$BIN/autotrans-sim-bridge" --scenario "$SCENARIO" --duration 9 --lockstep \
    --participants $required --log "$WORK/$name.truth.csv" --ground-truth-rate 100 --log-level warn \
    > "$WORK/$name.sim.out" 2>&1 || status=$?
  echo $status > "$WORK/$name.status"
  kill $killer 2>/dev/null || true
  wait $killer 2>/dev/null || true
  stop_within 20 $nmpc $indi $state_estimator
  cat "$WORK/$name.sim.out"
}

# The simulated time at which the failsafe on TOPIC began (the log of INDI or the bridge), or "none".
failsafe_time() {  # failsafe_time LOG [TOPIC]
  grep -o "at t = [0-9.]* s: ${2:-rate_thrust_command} [0-9.]* s old" "$1" | head -1 | awk '{print $4}' | grep . || echo none
}

# figures TRUTH T0: tilt (deg, from T0 + 1 s), height band (m, |z - z(T0)| from T0 + 1 s),
# mean quadrotor v_z over T0 + 1.5 .. T0 + 2.5 s, the payload's vertical speed in the last row.
figures() {
  python3 - "$1" "$2" <<'PY'
import csv, math, sys
rows = [r for r in csv.DictReader(l for l in open(sys.argv[1]) if not l.startswith("#"))]
t0 = float(sys.argv[2])
f = lambda r, k: float(r[k])
start = min(rows, key=lambda r: abs(f(r, "t") - t0))
later = [r for r in rows if f(r, "t") >= t0 + 1.0]
def tilt(r):  # acos of the body z axis' world z: 1 - 2 (qx^2 + qy^2)
    return math.degrees(math.acos(max(-1.0, min(1.0, 1 - 2 * (f(r, "quad_qx") ** 2 + f(r, "quad_qy") ** 2)))))
sink = [f(r, "quad_vz") for r in rows if t0 + 1.5 <= f(r, "t") <= t0 + 2.5]
last = rows[-1]
print("%.2f %.3f %.3f %.3f %.2f" % (
    max((tilt(r) for r in later), default=float("nan")),
    max((abs(f(r, "quad_z") - f(start, "quad_z")) for r in later), default=float("nan")),
    sum(sink) / len(sink) if sink else float("nan"),
    abs(f(last, "payload_vz")), f(last, "t")))
PY
}

in_range() { python3 -c "import sys; v = float('$1'); sys.exit(0 if $2 <= v <= $3 else 1)"; }

# NMPC gone.
fly nmpc_gone nmpc
t0=$(failsafe_time "$WORK/nmpc_gone.indi.out")
check "INDI's failsafe began after the NMPC was killed (t = $t0 s)" in_range "$t0" 3.5 4.5
read -r tilt band sink speed end <<< "$(figures "$WORK/nmpc_gone.truth.csv" "${t0/none/3.5}")"
echo "NMPC gone at t = $t0 s: tilt <= $tilt deg and height within $band m from 1 s after it to t = $end s"
check "the heartbeat said so" grep -q "rate_thrust_command .* s old (limit 0.050 s): levelling, holding the height" \
  "$WORK/nmpc_gone.indi.out"
check "the run went on to 9 s without the NMPC: no crash (exit $(cat "$WORK/nmpc_gone.status"), lost member)" bash -c \
  "[ \$(cat '$WORK/nmpc_gone.status') -eq 1 ] && grep -q 'participants lost: uav0/nmpc' '$WORK/nmpc_gone.sim.out'"
check "levelled: tilt under 1 degree from 1 s after the kill ($tilt deg)" in_range "$tilt" 0 1
check "height held within 10 cm ($band m)" in_range "$band" 0 0.10

fly nmpc_gone_lifted nmpc --set failsafe.command_max_age_s=10
# No failsafe logs a time here: the kill's is the step at which the bridge lost the NMPC
# (the lockstep stalls until it is dropped, so that step is the last the NMPC answered).
t0_l=$(grep -o 'uav0/nmpc was lost at step [0-9]*' "$WORK/nmpc_gone_lifted.sim.out" | head -1 | awk '{print $NF / 1000}')
read -r tilt_l band_l sink_l speed_l end_l <<< "$(figures "$WORK/nmpc_gone_lifted.truth.csv" "${t0_l:-3.5}")"
echo "without the age limit (killed at t = ${t0_l:-?} s): tilt <= $tilt_l deg, height within $band_l m (to t = $end_l s, exit $(cat "$WORK/nmpc_gone_lifted.status"))"
check "without the age limit INDI flies the last command on: tilts past 2 degrees, leaves the band or crashes" bash -c \
  "[ \$(cat '$WORK/nmpc_gone_lifted.status') -eq 3 ] || python3 -c \"import sys; sys.exit(0 if $band_l > 0.10 or $tilt_l > 2 else 1)\""

# State gone.
fly state_gone state_estimator
t1=$(failsafe_time "$WORK/state_gone.indi.out")
read -r tilt band sink speed end <<< "$(figures "$WORK/state_gone.truth.csv" "${t1/none/3.5}")"
echo "state gone: failsafe at t = $t1 s; sinking at $sink m/s, tilt <= $tilt deg after 1 s; payload sinking at $speed m/s at t = $end s"
check "the NMPC stopped commanding on the stale state" grep -q "state .* s old (limit 0.050 s): not commanding" \
  "$WORK/state_gone.nmpc.out"
check "INDI levels on the gyro and descends" grep -q "no state younger than .*: levelling on the gyro, braking for 3.0 s, descending at 0.50 m/s after 1.0 s" \
  "$WORK/state_gone.indi.out"
check "it sinks at 0.3 to 0.7 m/s ($sink m/s)" in_range "$sink" -0.7 -0.3
check "the payload meets the floor sinking no faster than 0.7 m/s ($speed m/s at t = $end s, exit $(cat "$WORK/state_gone.status"))" \
  bash -c "[ \$(cat '$WORK/state_gone.status') -eq 3 ] && grep -q 'crash at' '$WORK/state_gone.sim.out' && python3 -c \"import sys; sys.exit(0 if $speed <= 0.7 else 1)\""
# INDI gone.
fly indi_gone indi
t2=$(failsafe_time "$WORK/indi_gone.sim.out" motor_command)
read -r tilt band sink speed end <<< "$(figures "$WORK/indi_gone.truth.csv" "${t2/none/3.5}")"
echo "INDI gone: the bridge's failsafe at t = $t2 s; sinking at $sink m/s, tilt <= $tilt deg after 1 s; payload sinking at $speed m/s at t = $end s"
check "the bridge's failsafe began after INDI was killed (t = $t2 s)" in_range "$t2" 3.5 4.5
check "it said so" grep -q "motor_command .* s old (limit 0.100 s): the bridge's failsafe levels and descends at 0.50 m/s" \
  "$WORK/indi_gone.sim.out"
check "levelled: tilt under 5 degrees from 1 s after it ($tilt deg)" in_range "$tilt" 0 5
check "it sinks at 0.3 to 0.7 m/s ($sink m/s)" in_range "$sink" -0.7 -0.3
check "the payload meets the floor sinking no faster than 0.7 m/s ($speed m/s at t = $end s, exit $(cat "$WORK/indi_gone.status"))" \
  bash -c "[ \$(cat '$WORK/indi_gone.status') -eq 3 ] && grep -q 'crash at' '$WORK/indi_gone.sim.out' && python3 -c \"import sys; sys.exit(0 if $speed <= 0.7 else 1)\""

sleep 0.5
left=$(dds_shm_files | wc -l)
"$AUTOTRANS" doctor --fix > "$WORK/doctor.out" 2>&1 || true
cat "$WORK/doctor.out"
check "the killed participants left shared memory behind ($left files)" test "$left" -gt 0
check "autotrans doctor --fix removed it: nothing left in /dev/shm" test -z "$(dds_shm_files)"
finish
