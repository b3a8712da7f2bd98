#!/usr/bin/env bash
# A participant that joins a running lockstep simulation starts at the current step: it
# does not replay the steps it missed (the master keeps the last 256 clocks, and a
# transient-local clock reader used to receive and answer all of them), and the run does
# not wait for it before its first acknowledgement. The plant pauses after step 3000 for
# 4 s of wall time; the latecomer starts during the pause. Asserts: its first task runs
# after step 3000 (a replay would start it at step 2745); the run completes every step.
source "$(dirname "$0")/lib.sh"
FIXTURE="$BIN/lockstep_fixture"
"$FIXTURE" filter --clock sim --lockstep --log-level warn &
filter=$!
"$FIXTURE" controller --clock sim --lockstep --log-level warn &
controller=$!
"$FIXTURE" plant --steps 6000 --pause-at 3000 --pause-s 4 --log "$WORK/run.csv" --log-level info > "$WORK/plant.out" 2>&1 &
plant=$!
wait_for_text "$WORK/plant.out" "pausing after step 3000" 60 || true
"$FIXTURE" latecomer --clock sim --lockstep --log-level warn > "$WORK/latecomer.out" 2>&1 &
latecomer=$!
status=0
timeout 300 tail --pid=$plant -f /dev/null || true
wait $plant || status=$?
kill -INT $latecomer $filter $controller 2>/dev/null || true
wait $latecomer $filter $controller 2>/dev/null || true
grep -E "latecomer|plant:" "$WORK/plant.out" || true
cat "$WORK/latecomer.out"
check "the run completes every step (exit $status)" bash -c "[ $status -eq 0 ] && grep -q 'plant: 6000 steps, 0 incomplete' '$WORK/plant.out'"
check "the latecomer joined during the pause" grep -q "uav0/latecomer joined at step 3000" "$WORK/plant.out"
check "its first task runs after step 3000, not at a replayed step" python3 - "$WORK/latecomer.out" <<'PY'
import re, sys
first = re.search(r"first task at t = (\d+) ms", open(sys.argv[1]).read())
print("first task at", first.group(1) + " ms" if first else "none")
sys.exit(0 if first and int(first.group(1)) > 3000 else 1)
PY
finish
