#!/usr/bin/env bash
# Lockstep: the same configuration gives a bit-identical log twice; the controller
# really closes the loop; real-time mode runs the same participants unchanged.
source "$(dirname "$0")/lib.sh"
FIXTURE="$BIN/lockstep_fixture"

run_lockstep() {  # run_lockstep LOG
  "$FIXTURE" filter --clock sim --lockstep --log-level warn &
  local filter=$!
  "$FIXTURE" controller --clock sim --lockstep --log-level warn &
  local controller=$!
  local status=0
  "$FIXTURE" plant --steps 3000 --log "$1" --log-level warn > "$1.out" || status=$?
  kill -INT $filter $controller 2>/dev/null || true
  wait $filter $controller 2>/dev/null || true
  return $status
}

check "lockstep run 1 completes every step" run_lockstep "$WORK/run1.csv"
check "lockstep run 2 completes every step" run_lockstep "$WORK/run2.csv"
check "3000 steps logged" test "$(wc -l < "$WORK/run1.csv")" -eq 3000
check "the two runs are bit-identical" cmp -s "$WORK/run1.csv" "$WORK/run2.csv"
# The log must show the closed loop: thrust changes and the mass settles near the
# target (1, -0.5, 1) within 3 s.
final=$(tail -n 1 "$WORK/run1.csv")
check "controller reached the target within 5 cm" python3 - "$final" <<'PY'
import sys
fields = sys.argv[1].split(",")
x, y, z = (float.fromhex(v) for v in fields[1:4])
err = ((x - 1) ** 2 + (y + 0.5) ** 2 + (z - 1) ** 2) ** 0.5
print(f"final error {err:.4f} m")
sys.exit(0 if err < 0.05 else 1)
PY
check "commands change along the run" test "$(cut -d, -f10 "$WORK/run1.csv" | sort -u | wc -l)" -gt 100

# Real time: the same participants, no --lockstep; nobody waits.
"$BIN/lockstep_fixture" filter --clock sim --log-level warn &
f=$!
"$BIN/lockstep_fixture" controller --clock sim --log-level warn &
c=$!
check "real-time run completes" "$FIXTURE" plant --steps 3000 --realtime true --log "$WORK/rt.csv" --log-level warn
kill -INT $f $c 2>/dev/null || true
wait $f $c 2>/dev/null || true
check "real-time run was controlled (target within 10 cm)" python3 - "$(tail -n 1 "$WORK/rt.csv")" <<'PY'
import sys
fields = sys.argv[1].split(",")
x, y, z = (float.fromhex(v) for v in fields[1:4])
err = ((x - 1) ** 2 + (y + 0.5) ** 2 + (z - 1) ** 2) ** 0.5
print(f"final error {err:.4f} m")
sys.exit(0 if err < 0.10 else 1)
PY
check "no shared-memory files left" test -z "$(dds_shm_files)"
finish
