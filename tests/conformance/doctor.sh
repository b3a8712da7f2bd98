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
