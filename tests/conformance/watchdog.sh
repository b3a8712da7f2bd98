#!/usr/bin/env bash
# The watchdog: a participant whose main loop blocks (a task that does not return for
# 4 s, watchdog_s 1 s) keeps publishing heartbeats from its own thread; they say
# PARTICIPANT_DEGRADED with "main loop stalled for N s" while it blocks and
# PARTICIPANT_RUNNING again after. Asserts both, and a clean exit.
source "$(dirname "$0")/lib.sh"
cat > "$WORK/runtime.yaml" <<'YAML'
watchdog_s: 1.0
heartbeat_period_s: 0.2
YAML
"$AUTOTRANS" topic echo health > "$WORK/health.yaml" 2> /dev/null &
echo_health=$!
sleep 0.5
"$BIN/lockstep_fixture" stall --at 10 --seconds 4 --runtime-config "$WORK/runtime.yaml" > "$WORK/stall.out" 2>&1 &
stall=$!
check "the participant stalls and moves again" wait_for_text "$WORK/stall.out" "moving again" 30
sleep 1
kill -INT $stall
status=0; wait $stall || status=$?
check "it exits 0 on SIGINT (got $status)" test $status -eq 0
kill -INT $echo_health 2>/dev/null || true
wait $echo_health 2>/dev/null || true
check "heartbeats: running, then degraded with 'main loop stalled', then running again" \
  python3 - "$WORK/health.yaml" <<'PY'
import sys, yaml
states = []
for d in yaml.safe_load_all(open(sys.argv[1])):
    if not d or d.get("participant") != "stall": continue
    state, detail = str(d["state"]), str(d.get("detail", ""))
    if not states or states[-1][0] != state: states.append((state, detail))
print(" -> ".join(f"{s} ({d})" if d else s for s, d in states))
kinds = [s for s, _ in states]
degraded = [d for s, d in states if s == "PARTICIPANT_DEGRADED"]
ok = ("PARTICIPANT_RUNNING" in kinds and degraded and "main loop stalled for" in degraded[0]
      and kinds.index("PARTICIPANT_RUNNING") < kinds.index("PARTICIPANT_DEGRADED")
      and "PARTICIPANT_RUNNING" in kinds[kinds.index("PARTICIPANT_DEGRADED"):])
sys.exit(0 if ok else 1)
PY
check "the stall is logged once" bash -c "[ \$(grep -c 'main loop stalled' '$WORK/stall.out') -eq 1 ]"
finish
