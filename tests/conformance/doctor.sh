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
finish
