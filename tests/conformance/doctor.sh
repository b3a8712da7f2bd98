#!/usr/bin/env bash
# autotrans doctor finds what is wrong and says what to do.
source "$(dirname "$0")/lib.sh"
status=0; "$AUTOTRANS" doctor > "$WORK/ok.txt" 2>&1 || status=$?
cat "$WORK/ok.txt"
check "healthy machine: doctor exits 0" test $status -eq 0
check "it measured discovery over UDP" grep -q "ok    discovery over UDP" "$WORK/ok.txt"

# A shared-memory segment no process uses, as a killed participant leaves.
touch /dev/shm/fastrtps_0123456789abcdef /dev/shm/fastrtps_0123456789abcdef_el
status=0; "$AUTOTRANS" doctor > "$WORK/stale.txt" 2>&1 || status=$?
check "stale shared memory: doctor exits 1" test $status -eq 1
check "it says how to fix it" grep -q "autotrans doctor --fix" "$WORK/stale.txt"
"$AUTOTRANS" doctor --fix > /dev/null 2>&1 || true
check "--fix removed exactly the stale files" test ! -e /dev/shm/fastrtps_0123456789abcdef

ip link set lo multicast off
status=0; "$AUTOTRANS" doctor > "$WORK/mc.txt" 2>&1 || status=$?
ip link set lo multicast on
check "loopback without multicast: doctor exits 1" test $status -eq 1
check "it names the fix" grep -q "ip link set lo multicast on" "$WORK/mc.txt"
# A writer that can never reach its reader: a plain `topic pub` of `state` (best effort,
# volatile) against a lockstep participant's reader (reliable, transient local).
check "healthy machine: doctor found no incompatible QoS" grep -q "ok    no incompatible QoS among" "$WORK/ok.txt"
"$BIN/lockstep_fixture" controller --clock sim --lockstep --log-level error > /dev/null 2>&1 &
controller=$!
"$AUTOTRANS" topic pub state '{quad_attitude: {w: 1.0}, cable_direction: {z: -1.0}}' --rate 5 --count 100 \
  --log-level error > /dev/null 2>&1 &
publisher=$!
# And a lockstep clock master (it waits for participants that never come): its readers of
# housekeeping topics must match everyone's writers (before, its transient-local reader of
# `health` met every participant outside lockstep with incompatible durability).
"$BIN/lockstep_fixture" plant --steps 10 --log "$WORK/plant.csv" --log-level error > /dev/null 2>&1 &
plant=$!
sleep 1
status=0; "$AUTOTRANS" doctor > "$WORK/qos.txt" 2>&1 || status=$?
kill -INT $controller $publisher $plant 2>/dev/null || true
check "... and calls no live participant's shared memory leftover" bash -c "! grep -q 'leftover shared-memory' '$WORK/qos.txt'"
wait $controller $publisher $plant 2>/dev/null || true
cat "$WORK/qos.txt"
check "incompatible QoS on the domain: doctor exits 1" test $status -eq 1
check "exactly that one pair is reported: nothing on health" test "$(grep -c 'incompatible QoS (' "$WORK/qos.txt")" -eq 1
check "it names the topic, both participants and their QoS" grep -Eq \
  "incompatible QoS \(reliability\) on 'uav0/state': the writer of uav0/topic-pub \(best effort, volatile\) cannot reach the reader of uav0/controller \(reliable, transient local\)" \
  "$WORK/qos.txt"
# The DDS round-trip benchmark measures both of its modes (no ddsperf here: speed is not
# asserted, only that every round trip came back and the figures are numbers).
status=0; "$AUTOTRANS" bench dds --samples 300 --warmup 30 --no-ddsperf > "$WORK/bench.txt" 2>&1 || status=$?
cat "$WORK/bench.txt"
check "bench dds: exit 0" test $status -eq 0
check "bench dds: 300 listener and 300 thread round trips, positive medians" python3 - "$WORK/bench.txt" <<'PY'
import re, sys
rows = {m.group(1): (float(m.group(2)), int(m.group(3))) for m in
        re.finditer(r"ours, ping (listener|thread) .*?\s+([0-9.]+)\s+[0-9.]+\s+[0-9.]+\s+[0-9.]+\s+(\d+)", open(sys.argv[1]).read())}
print(rows)
sys.exit(0 if set(rows) == {"listener", "thread"} and all(m > 0 and n == 300 for m, n in rows.values()) else 1)
PY
check "bench dds: no round trip was lost" bash -c "! grep -q 'got no echo' '$WORK/bench.txt'"
finish
