#!/usr/bin/env bash
# autotrans sim headless: hover holds, same seed gives the same bytes, a crash is
# reported with time, body and place, and bad input names its field or line.
source "$(dirname "$0")/lib.sh"
HERE=$(cd "$(dirname "$0")" && pwd)
OFF=(--set mismatch.mount_offset_x=0 --set mismatch.mount_offset_y=0 --set mismatch.mount_offset_z=0)

"$AUTOTRANS" sim --scenario "$HERE/scenarios/open_room.yaml" --duration 2 --rotors hover "${OFF[@]}" \
  --log "$WORK/hover.csv" > "$WORK/hover.txt"
cat "$WORK/hover.txt"
check "hover log has 2001 rows" test "$(grep -vc '^#' "$WORK/hover.csv")" -eq 2002
check "hover holds the payload within 1 cm for 2 s" python3 - "$WORK/hover.csv" <<'PY'
import csv, sys
rows = [r for r in csv.DictReader(l for l in open(sys.argv[1]) if not l.startswith("#"))]
x0, y0, z0 = (float(rows[0][k]) for k in ("payload_x", "payload_y", "payload_z"))
worst = max(((float(r["payload_x"]) - x0) ** 2 + (float(r["payload_y"]) - y0) ** 2 + (float(r["payload_z"]) - z0) ** 2) ** 0.5 for r in rows)
print(f"largest payload deviation {worst:.2e} m")
sys.exit(0 if worst < 0.01 else 1)
PY

GUSTS=(--set wind.mean_x=4.5 --set wind.gust_sigma=1.0)
"$AUTOTRANS" sim --scenario "$HERE/scenarios/open_room.yaml" --duration 1 "${GUSTS[@]}" --set seed=5 --log "$WORK/a.csv" > /dev/null
"$AUTOTRANS" sim --scenario "$HERE/scenarios/open_room.yaml" --duration 1 "${GUSTS[@]}" --set seed=5 --log "$WORK/b.csv" > /dev/null
"$AUTOTRANS" sim --scenario "$HERE/scenarios/open_room.yaml" --duration 1 "${GUSTS[@]}" --set seed=6 --log "$WORK/c.csv" > /dev/null
check "same seed: bit-identical logs" cmp -s "$WORK/a.csv" "$WORK/b.csv"
check "another seed: other gusts" bash -c "! cmp -s <(grep -v '^#' '$WORK/a.csv') <(grep -v '^#' '$WORK/c.csv')"
check "the log records the disturbances" grep -q "^# wind.mean_x: 4.5  # --set" "$WORK/a.csv"

status=0
"$AUTOTRANS" sim --scenario "$HERE/scenarios/low_ceiling.yaml" --duration 3 --rotors 24000 > "$WORK/crash.txt" || status=$?
cat "$WORK/crash.txt"
check "climbing into the ceiling is a crash (exit 3, got $status)" test $status -eq 3
check "reported with body and obstacle" grep -qE "crash at t = [0-9.]+ s: quadrotor touched obstacle 0 \(box\) at" "$WORK/crash.txt"

bad() {  # bad "description" expected-text args...
  local what=$1 expected=$2; shift 2
  local status=0
  "$AUTOTRANS" sim "$@" > /dev/null 2> "$WORK/bad.err" || status=$?
  if [ $status -eq 2 ] && grep -qF -- "$expected" "$WORK/bad.err"; then pass "$what"; else fail "$what (exit $status: $(cat "$WORK/bad.err"))"; fi
}
bad "unknown --set key" "'wind.mean_q': unknown parameter" --scenario "$HERE/scenarios/open_room.yaml" --duration 1 --set wind.mean_q=3
bad "negative mass" "'quad_mass': must be positive" --scenario "$HERE/scenarios/open_room.yaml" --duration 1 --set vehicle.quad_mass=-1
bad "inverted rotor limits" "'rotor.min_rpm'" --scenario "$HERE/scenarios/open_room.yaml" --duration 1 --set vehicle.rotor.min_rpm=50000
bad "zero cable" "'cable_length': must be positive" --scenario "$HERE/scenarios/open_room.yaml" --duration 1 --set vehicle.cable_length=0
bad "unreadable scenario" "missing.yaml" --scenario "$WORK/missing.yaml" --duration 1
printf 'time_s,rotor0_rpm,rotor1_rpm,rotor2_rpm,rotor3_rpm\n0,20000,20000,20000,20000\n0.5,20000,abc,20000,20000\n' > "$WORK/rotors.csv"
bad "rotor CSV with a bad row" "rotors.csv:3: 'rotor1_rpm': not a finite number" --scenario "$HERE/scenarios/open_room.yaml" --duration 1 --rotors "$WORK/rotors.csv"
finish
