# Shared helpers of the conformance scripts (sourced; run inside tests/isolated.sh).
set -euo pipefail
BIN=${1:?usage: $0 BIN_DIR}
AUTOTRANS="$BIN/autotrans"
WORK=$(mktemp -d /tmp/autotrans-conformance.XXXXXX)
PASSED=0
FAILED=0
cleanup_work() {
  # Children first: no participant may outlive its test.
  pkill -TERM -P $$ 2>/dev/null || true
  sleep 0.3
  pkill -KILL -P $$ 2>/dev/null || true
  # AUTOTRANS_KEEP_WORK=DIR keeps a copy of the test's files there (for a failure's logs).
  if [ -n "${AUTOTRANS_KEEP_WORK:-}" ]; then mkdir -p "$AUTOTRANS_KEEP_WORK" && cp -r "$WORK"/. "$AUTOTRANS_KEEP_WORK"/; fi
  rm -rf "$WORK"
}
trap cleanup_work EXIT
pass() { PASSED=$((PASSED + 1)); echo "PASS: $*"; }
fail() { FAILED=$((FAILED + 1)); echo "FAIL: $*"; }
check() {  # check "description" command...
  local what=$1; shift
  if "$@"; then pass "$what"; else fail "$what"; fi
}
# Waits until FILE contains PATTERN (grep -E), up to SECONDS.
wait_for_text() {
  local file=$1 pattern=$2 seconds=${3:-10}
  local end=$((SECONDS + seconds))
  while [ $SECONDS -lt $end ]; do
    grep -qE -- "$pattern" "$file" 2>/dev/null && return 0
    sleep 0.1
  done
  return 1
}
# Starts the control stack in lockstep: autotrans-state-estimator, autotrans-estimator,
# autotrans-nmpc tracking the trajectory FILE from clock time START_S, autotrans-indi in
# INDI mode; each writes $WORK/<name>.out; their pids are STATE_ESTIMATOR_PID,
# ESTIMATOR_PID, NMPC_PID and INDI_PID. The bridge's --participants must name
# uav0/state_estimator,uav0/estimator,uav0/nmpc,uav0/indi.
start_control_stack() {
  local trajectory=$1 start=$2
  local common=(--clock sim --lockstep --log-level warn)
  "$BIN/autotrans-state-estimator" "${common[@]}" > "$WORK/state_estimator.out" 2>&1 &
  STATE_ESTIMATOR_PID=$!
  "$BIN/autotrans-estimator" "${common[@]}" > "$WORK/estimator.out" 2>&1 &
  ESTIMATOR_PID=$!
  "$BIN/autotrans-nmpc" --set trajectory_file="$trajectory" --set trajectory_start_s="$start" "${common[@]}" \
    > "$WORK/nmpc.out" 2>&1 &
  NMPC_PID=$!
  "$BIN/autotrans-indi" --set mode=indi "${common[@]}" > "$WORK/indi.out" 2>&1 &
  INDI_PID=$!
}
# SIGINT to each PID, then SIGKILL to those still running after SECONDS. Fast DDS 2.9
# can deadlock in a participant that is removing a departed remote participant (its PDP
# mutex against its own timer thread, seen once in the mapper under ASan on 2026-12-20);
# a test about something else must not hang on it. Prints what it had to kill.
stop_within() {  # stop_within SECONDS PID...
  local seconds=$1; shift
  kill -INT "$@" 2>/dev/null || true
  local end=$((SECONDS + seconds)) pid
  for pid in "$@"; do
    while kill -0 "$pid" 2>/dev/null && [ $SECONDS -lt $end ]; do sleep 0.1; done
    if kill -0 "$pid" 2>/dev/null; then
      echo "note: pid $pid did not stop within $seconds s of SIGINT; killed"
      kill -KILL "$pid" 2>/dev/null || true
    fi
    wait "$pid" 2>/dev/null || true
  done
}
# json FILE EXPR: EXPR evaluated in Python with r = the JSON object of FILE (a report).
json() { python3 -c "import json,sys; r=json.load(open(sys.argv[1])); print(eval(sys.argv[2], {'r': r}))" "$@"; }
# A real-time mission in the open room, known map, two goals (message_loss, respawn):
# realtime_mission FILE NAME [EXTRA_TOP_LEVEL_LINE...]
realtime_mission() {
  local file=$1 name=$2; shift 2
  {
    echo "format: autotrans-mission/1"
    echo "name: $name"
    echo "scenario: $(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/scenarios/open_room.yaml"
    echo "map: known"
    echo "clock: realtime"
    for line in "$@"; do echo "$line"; done
    printf '%s\n' "seed: 1" "goals:" "  - payload: [2.5, 1.0, 1.3]" "    hold_s: 1.0" "  - payload: [0.0, 0.0, 1.0]"
  } > "$file"
}
# fly_mission LABEL FILE OUT [NAME=VALUE...]: flies the mission FILE (with those variables
# set) into the folder OUT; prints "LABEL EXIT goals payload-RMSE/max quadrotor-RMSE
# INDI-failsafe-cycles states-withheld" and sets MISSION_STATUS; a missing report is a
# failure (and returns 1).
fly_mission() {
  local label=$1 file=$2 out=$3; shift 3
  MISSION_STATUS=0
  env "$@" "$AUTOTRANS" mission "$file" --out "$out" > "$out.out" 2>&1 || MISSION_STATUS=$?
  if [ ! -s "$out/report.json" ]; then
    tail -n 5 "$out.out"
    fail "$label: no report (exit $MISSION_STATUS)"
    return 1
  fi
  local cycles withheld
  cycles=$(grep -oE '[0-9]+ failsafe cycles' "$out/launch.log" | awk '{print $1}' | tail -n 1)
  withheld=$(grep -oE '[0-9]+ withheld' "$out/launch.log" | awk '{print $1}' | tail -n 1)
  echo "$label $MISSION_STATUS $(json "$out/report.json" "'%d/%d  %.2f / %.2f  %.2f' % (r['goals']['reached'], r['goals']['total'], r['tracking_cm']['payload']['rmse'], r['tracking_cm']['payload']['max'], r['tracking_cm']['quadrotor']['rmse'])") ${cycles:-?} ${withheld:-?}"
}
dds_shm_files() { ls /dev/shm 2>/dev/null | grep -E '^((sem\.)?fastrtps_|fast_datasharing)' || true; }
finish() {
  echo "$PASSED passed, $FAILED failed"
  [ "$FAILED" -eq 0 ]
}
