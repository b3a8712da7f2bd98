#!/usr/bin/env bash
# Incompatible QoS is said, not silent: a lockstep participant's readers are reliable and
# transient local, so a plain `topic pub` of `state` (best effort, volatile) can never
# reach it. Both sides report it in their log, naming the topic and the policy.
source "$(dirname "$0")/lib.sh"
"$BIN/lockstep_fixture" controller --clock sim --lockstep --log-level info > "$WORK/controller.out" 2>&1 &
controller=$!
sleep 1
"$AUTOTRANS" topic pub state '{quad_attitude: {w: 1.0}, cable_direction: {z: -1.0}}' --rate 10 --count 20 \
  > "$WORK/pub.out" 2>&1 || true
check "the publishing tool says its writer meets an incompatible reader on uav0/state" \
  grep -Eq "'uav0/state': this writer found a reader on the topic with incompatible QoS \((durability|reliability)\)" "$WORK/pub.out"
check "the lockstep participant says its reader meets an incompatible writer on uav0/state" \
  wait_for_text "$WORK/controller.out" "'uav0/state': this reader found a writer on the topic with incompatible QoS" 10
kill -INT $controller 2>/dev/null || true
wait $controller 2>/dev/null || true
cat "$WORK/pub.out" | head -5
finish
