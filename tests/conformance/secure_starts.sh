#!/usr/bin/env bash
# A measurement, not a test (not in CTest): N secured real-time missions of one goal,
# each a fresh start of the whole stack, with the restarts for broken links on and then
# off (security_relink), side by side. Prints per run the outcome and the restarts, and
# the totals: how often a secured start flies, and how many links Fast DDS left
# unauthenticated (docs/security.md, "Links that never authenticate").
#   tests/isolated.sh tests/conformance/secure_starts.sh build/bin [N]
source "$(dirname "$0")/lib.sh"
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
N=${2:-12}
"$ROOT/scripts/security-setup" "$WORK/security" --days 2 > /dev/null
export AUTOTRANS_SECURITY_DIR="$WORK/security"
realtime_mission "$WORK/mission.yaml" secure-start "time_limit_s: 25" "security: true"
sed -i '/- payload: \[0.0, 0.0, 1.0\]/d; /hold_s/d' "$WORK/mission.yaml"
for relink in true false; do
  flown=0 restarts=0 broken=0
  for i in $(seq 1 "$N"); do
    out="$WORK/$relink-$i"
    status=0
    AUTOTRANS_SECURITY_RELINK=$relink timeout 200 "$AUTOTRANS" mission "$WORK/mission.yaml" --out "$out" \
      > "$out.out" 2>&1 || status=$?
    if [ $status -eq 0 ]; then flown=$((flown + 1)); fi
    r=$(grep -c 'ended to renew a DDS-Security link' "$out/launch.log" 2>/dev/null || true)
    b=$(grep -c 'has not authenticated' "$out/launch.log" "$out.out" 2>/dev/null | awk -F: '{s += $2} END {print s + 0}' || true)
    restarts=$((restarts + r)) broken=$((broken + b))
    echo "relink $relink run $i: exit $status, restarts ${r:-0}, reports of unauthenticated links $b: $(grep -E '^(success|failure)' "$out.out" | cut -c1-120)"
  done
  echo "relink $relink: $flown of $N missions flown, $restarts restarts, $broken reports of unauthenticated links"
done
