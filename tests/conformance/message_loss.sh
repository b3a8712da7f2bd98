#!/usr/bin/env bash
# Message loss (docs/reliability.md, "Message loss"): every participant sends over UDP
# through Fast DDS's test transport, which drops the stated share of its outgoing data
# messages (runtime option injected_loss_percent, here AUTOTRANS_INJECTED_LOSS_PERCENT).
#  1. The injection does what it says: the simulator bridge's `imu` (best effort,
#     500 Hz) reaches a reader with 17 to 23 % of its sequence numbers missing at 20 %,
#     under 1 % at 0 %.
#  2. A real-time mission (the whole stack, known map, two goals in the open room) flies
#     at 0, 5 and 20 % loss: exit 0, both goals reached, no contact, payload tracking RMSE
#     under 3 cm and its maximum under 10 cm. Setpoints and the clock are best effort, so
#     a lost one costs one period; when they were reliable, 5 % loss tripped INDI's
#     failsafe 35 times (commands 52 ms old, held back behind a lost one) and 20 % crashed
#     the vehicle 1.6 s in (2026-12-21).
# In lockstep every topic is reliable and loss costs only wall time (not flown here).
# Real time needs a build that keeps real time: under AddressSanitizer the test skips.
source "$(dirname "$0")/lib.sh"
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
if [ -n "${ASAN_OPTIONS:-}" ]; then
  echo "SKIP: real-time flights and best-effort rates are not measured under AddressSanitizer"
  exit 77
fi
export AUTOTRANS_TRANSPORT=udp

# ---- 1. the share of imu samples a reader misses ----
missing_share() {  # missing_share LOSS: prints the share of missing sequence numbers
  AUTOTRANS_INJECTED_LOSS_PERCENT=$1 "$BIN/autotrans-sim-bridge" --scenario "$ROOT/tests/conformance/scenarios/open_room.yaml" \
    --duration 5 --log-level error > "$WORK/bridge$1.out" 2>&1 &
  local bridge=$!
  timeout 8 env AUTOTRANS_INJECTED_LOSS_PERCENT=0 "$AUTOTRANS" topic echo uav0/imu -n 1000 > "$WORK/imu$1.yaml" 2> /dev/null || true
  wait $bridge || true
  python3 - "$WORK/imu$1.yaml" <<'PY'
import re, sys
seqs = [int(s) for s in re.findall(r"seq: (\d+)", open(sys.argv[1]).read())]
print(f"{1 - len(seqs) / (max(seqs) - min(seqs) + 1):.4f}" if len(seqs) > 100 else "none")
PY
}
share0=$(missing_share 0)
share20=$(missing_share 20)
check "no injected loss: under 1 % of imu samples missing (${share0})" \
  python3 -c "import sys; sys.exit(0 if '$share0' != 'none' and float('$share0') < 0.01 else 1)"
check "20 % injected: 17 to 23 % of imu samples missing (${share20})" \
  python3 -c "import sys; sys.exit(0 if '$share20' != 'none' and 0.17 <= float('$share20') <= 0.23 else 1)"

# ---- 2. a real-time mission at 0, 5 and 20 % ----
realtime_mission "$WORK/mission.yaml" message-loss "time_limit_s: 30"
echo "loss  exit  goals  payload RMSE / max (cm)  quadrotor RMSE (cm)  INDI failsafe cycles  states withheld"
for loss in 0 5 20; do
  fly_mission "$loss %" "$WORK/mission.yaml" "$WORK/loss$loss" AUTOTRANS_INJECTED_LOSS_PERCENT=$loss || continue
  status=$MISSION_STATUS
  R="$WORK/loss$loss/report.json"
  check "$loss % loss: the mission exits 0 with both goals reached (exit $status)" \
    test "$status" -eq 0 -a "$(json "$R" "r['goals']['reached']")" = 2
  check "$loss % loss: no contact (every clearance > 0)" test "$(json "$R" "min(r['min_clearance_m'].values()) > 0")" = True
  check "$loss % loss: payload RMSE under 3 cm, its maximum under 10 cm" \
    test "$(json "$R" "r['tracking_cm']['payload']['rmse'] < 3 and r['tracking_cm']['payload']['max'] < 10")" = True
done
finish
