#!/usr/bin/env bash
# What a lockstep step may see: only samples a clock named (docs/lockstep.md).
#  1. A peer's first sample. The filter publishes external_forces at step 0, the step at
#     which the controller (every 10 ms) runs too; the controller waits 0.3 s before its
#     first read, so the sample is surely there. It must not see it: it was published
#     answering step 0 and is named by clock 1, so the controller first sees the filter's
#     step-8 sample at step 10. (Before, a topic no clock had named yet had no cut at
#     all: the controller saw the step-0 sample at step 0, or not, by timing. That is
#     how Table II's runs differed in the fifth digit.)
#  2. A writer outside lockstep, before the run: its goal is reported by the controller
#     in its step-0 acknowledgement, admitted by clock 1 and seen at step 10, in every
#     run: two runs are bit-identical and the master calls the run reproducible.
#  3. The same writer during the run (while the plant pauses after step 1000): admitted
#     at the step after the controller reported it, and the master's summary says the
#     run is not reproducible, naming the topic and the step.
source "$(dirname "$0")/lib.sh"
FIXTURE="$BIN/lockstep_fixture"

run() {  # run NAME STEPS [outsider: before|during] [plant options...]
  local name=$1 steps=$2 outsider=${3:-}
  shift 3 || shift $#
  "$FIXTURE" filter --clock sim --lockstep --log-level warn > "$WORK/$name.filter.out" 2>&1 &
  local filter=$!
  "$FIXTURE" controller --clock sim --lockstep --log-level warn --first-read-delay-s 0.3 \
    > "$WORK/$name.controller.out" 2>&1 &
  local controller=$!
  if [ "$outsider" = before ]; then
    "$FIXTURE" outsider --x 2 --y 0 --z 1 --log-level warn > "$WORK/$name.outsider.out" 2>&1
  fi
  "$FIXTURE" plant --steps "$steps" --log "$WORK/$name.csv" --log-level warn "$@" > "$WORK/$name.out" 2>&1 &
  local plant=$!
  if [ "$outsider" = during ]; then
    wait_for_text "$WORK/$name.out" "pausing after step" 30 || true
    "$FIXTURE" outsider --x 2 --y 0 --z 1 --log-level warn > "$WORK/$name.outsider.out" 2>&1
  fi
  local status=0
  wait $plant || status=$?
  kill -INT $filter $controller 2>/dev/null || true
  wait $filter $controller 2>/dev/null || true
  cat "$WORK/$name.out" "$WORK/$name.controller.out"
  return $status
}

check "run without an outsider completes" run plain 1000 ""
check "the controller first sees the filter's forces at step 10, from step 8" \
  grep -q "external_forces first seen at t = 10 ms (stamped 8 ms)" "$WORK/plain.controller.out"
check "the master calls it reproducible" grep -q "; reproducible$" "$WORK/plain.out"

check "run 1 with a goal written before the run completes" run before1 3000 before
check "run 2 likewise" run before2 3000 before
check "the goal is seen at step 10 (admitted by clock 1)" grep -q "goal first seen at t = 10 ms" "$WORK/before1.controller.out"
check "the two runs are bit-identical" cmp -s "$WORK/before1.csv" "$WORK/before2.csv"
check "the master calls them reproducible" grep -q "; reproducible$" "$WORK/before1.out"
final=$(tail -n 1 "$WORK/before1.csv")
check "the controller steered to the outsider's goal (2, 0, 1) within 5 cm" python3 - "$final" <<'PY'
import sys
x, y, z = (float.fromhex(v) for v in sys.argv[1].split(",")[1:4])
err = ((x - 2) ** 2 + y ** 2 + (z - 1) ** 2) ** 0.5
print(f"final error {err:.4f} m")
sys.exit(0 if err < 0.05 else 1)
PY

check "run with a goal written during a pause completes" run during 8000 during --pause-at 1000 --pause-s 2
# When it enters depends on how soon the outsider starts (usually during the pause, at
# step 1011; later on a loaded machine): asserted is only that it is after the pause and
# that the master's summary names that very step.
check "the goal is seen after the pause, at the step after it entered" python3 - "$WORK/during.controller.out" "$WORK/during.out" <<'PY'
import re, sys
seen = re.search(r"goal first seen at t = (\d+) ms", open(sys.argv[1]).read())
entered = re.search(r"not reproducible: a sample on 'uav0/goal' from [0-9a-f:]+, a writer outside lockstep, "
                    r"entered at step (\d+)", open(sys.argv[2]).read())
print("seen at", seen and seen.group(1), "ms; entered at step", entered and entered.group(1))
ok = seen and entered and 1000 < int(entered.group(1)) <= int(seen.group(1)) < int(entered.group(1)) + 20
sys.exit(0 if ok else 1)
PY
finish
