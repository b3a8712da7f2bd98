#!/usr/bin/env bash
# autotrans plan and autotrans check from outside: a plan in a known scene is
# written as autotrans-trajectory/1 and passes the independent check; the check
# refuses a trajectory that is too fast; an impossible goal is a failed plan with
# a reason (exit 3); bad input names its field (exit 2); a picture is drawn.
source "$(dirname "$0")/lib.sh"
HERE=$(cd "$(dirname "$0")" && pwd)

status=0
"$AUTOTRANS" plan --scenario "$HERE/scenarios/open_room.yaml" --out "$WORK/plan.json" --png "$WORK/plan.png" \
  > "$WORK/plan.txt" 2>&1 || status=$?
cat "$WORK/plan.txt"
check "plan exits 0 (got $status)" test $status -eq 0
check "the trajectory file says ok" grep -q '"status": "ok"' "$WORK/plan.json"
check "the picture exists and is a PNG" bash -c "head -c 8 '$WORK/plan.png' | od -An -c | grep -q 'P   N   G'"
status=0
"$AUTOTRANS" check --scenario "$HERE/scenarios/open_room.yaml" --trajectory "$WORK/plan.json" > "$WORK/check.txt" || status=$?
cat "$WORK/check.txt"
check "the independent check accepts the plan (exit $status)" test $status -eq 0

# A rest-to-rest line from start to goal in 1 s: far above v_max.
python3 - "$HERE/scenarios/open_room.yaml" "$WORK/fast.json" <<'PY'
import json, re, sys
text = open(sys.argv[1]).read()
start = [float(v) for v in re.search(r"start:\s*\n\s*payload:\s*\[([^\]]*)\]", text).group(1).split(",")]
goal = [float(v) for v in re.search(r"goal:\s*\n\s*payload:\s*\[([^\]]*)\]", text).group(1).split(",")]
T = 1.0
shape = [0, 0, 0, 0, 35, -84, 70, -20]
coeffs = [[start[k] if j == 0 else (goal[k] - start[k]) * shape[j] / T**j for j in range(8)] for k in range(3)]
json.dump({"format": "autotrans-trajectory/1", "status": "ok", "pieces": [{"duration": T, "coeffs": coeffs}]},
          open(sys.argv[2], "w"))
PY
status=0
"$AUTOTRANS" check --scenario "$HERE/scenarios/open_room.yaml" --trajectory "$WORK/fast.json" > "$WORK/fast.txt" || status=$?
cat "$WORK/fast.txt"
check "a too-fast trajectory is refused (exit 1, got $status)" test $status -eq 1
check "the refusal names the speed limit" grep -q "FAIL payload speed above v_max" "$WORK/fast.txt"

# Goal inside a solid: failed plan with the reason, file still written.
sed -e '/^goal:/,/^[a-z]/ s/payload: \[.*\]/payload: [2.0, 0.0, -0.5]/' "$HERE/scenarios/open_room.yaml" > "$WORK/buried.yaml"
if grep -q "payload: \[2.0, 0.0, -0.5\]" "$WORK/buried.yaml"; then
  status=0
  "$AUTOTRANS" plan --scenario "$WORK/buried.yaml" --out "$WORK/buried.json" > "$WORK/buried.txt" 2>&1 || status=$?
  cat "$WORK/buried.txt"
  # The goal below the floor is outside the bounds: a scenario error (exit 2) names it.
  check "a goal outside the bounds is bad input naming goal.payload (exit $status)" \
    bash -c "[ $status -eq 2 ] && grep -q 'goal.payload' '$WORK/buried.txt'"
fi
python3 - "$HERE/scenarios/open_room.yaml" "$WORK/blocked.yaml" <<'PY'
import re, sys
text = open(sys.argv[1]).read()
goal = re.search(r"goal:\s*\n\s*payload:\s*\[([^\]]*)\]", text).group(1).split(",")
g = [float(v) for v in goal]
box = "  - box: {min: [%g, %g, %g], max: [%g, %g, %g]}\n" % (g[0] - 0.3, g[1] - 0.3, g[2] - 0.3, g[0] + 0.3, g[1] + 0.3, g[2] + 0.3)
if re.search(r"^obstacles:\s*\[\]\s*$", text, re.M):
    text = re.sub(r"^obstacles:\s*\[\]\s*$", "obstacles:\n" + box.rstrip("\n"), text, flags=re.M)
elif re.search(r"^obstacles:", text, re.M):
    text = re.sub(r"^obstacles:\s*\n", "obstacles:\n" + box, text, count=1, flags=re.M)
else:
    text += "obstacles:\n" + box
open(sys.argv[2], "w").write(text)
PY
status=0
"$AUTOTRANS" plan --scenario "$WORK/blocked.yaml" --out "$WORK/blocked.json" > "$WORK/blocked.txt" 2>&1 || status=$?
cat "$WORK/blocked.txt"
check "a goal inside an obstacle is a failed plan (exit 3, got $status)" test $status -eq 3
check "its reason says the goal is in an obstacle" grep -q "\"reason\": \"goal in an obstacle" "$WORK/blocked.json"
check "the failed plan's file says failed" grep -q '"status": "failed"' "$WORK/blocked.json"

# An impassable window: refused before any search, with the numbers (exit 3).
status=0
"$AUTOTRANS" plan --scenario "$HERE/scenarios/impassable/low_window.yaml" --out "$WORK/low.json" > "$WORK/low.txt" 2>&1 || status=$?
cat "$WORK/low.txt"
check "an impassable window is a failed plan (exit 3, got $status)" test $status -eq 3
check "its reason gives the window and what the system needs" \
  grep -q '"reason": "impassable: .*0.72 m high and 0.90 m wide.*24.6 deg.*needs 0.91 m high' "$WORK/low.json"
check "no search ran (the file has no expansions)" bash -c "! grep -q '\"expansions\"' '$WORK/low.json'"

bad() {  # bad "description" expected-text args...
  local what=$1 expected=$2; shift 2
  status=0
  "$AUTOTRANS" "$@" > "$WORK/bad.out" 2> "$WORK/bad.err" || status=$?
  if [ $status -eq 2 ] && grep -qF -- "$expected" "$WORK/bad.err"; then pass "$what"; else fail "$what (exit $status: $(cat "$WORK/bad.err"))"; fi
}
bad "plan: unknown --set key" "no_such_key" plan --scenario "$HERE/scenarios/open_room.yaml" --out "$WORK/x.json" --set no_such_key=1
bad "plan: unknown backend" "--backend" plan --scenario "$HERE/scenarios/open_room.yaml" --out "$WORK/x.json" --backend gurobi
bad "plan: missing scenario file" "nowhere.yaml" plan --scenario "$WORK/nowhere.yaml" --out "$WORK/x.json"
echo '{"format": "autotrans-trajectory/1", "status": "ok", "pieces": [{"duration": 1, "coeffs": [[0,0,0,0,0,0],[0,0,0,"x",0,0],[0,0,0,0,0,0]]}]}' > "$WORK/broken.json"
bad "check: a broken trajectory names the field" "pieces[0].coeffs[1][3]" check --scenario "$HERE/scenarios/open_room.yaml" --trajectory "$WORK/broken.json"
finish
