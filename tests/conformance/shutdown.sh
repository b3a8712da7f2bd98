#!/usr/bin/env bash
# SIGINT and SIGTERM end a participant cleanly: exit 0 and nothing left in /dev/shm.
source "$(dirname "$0")/lib.sh"
for signal in INT TERM; do
  "$AUTOTRANS" topic pub uav0/state '{quad_attitude: {w: 1}, cable_direction: {z: -1}}' --rate 100 2>/dev/null &
  pub=$!
  "$AUTOTRANS" topic echo uav0/state > "$WORK/echo.yaml" &
  sub=$!
  sleep 2
  check "SIG$signal: shared memory in use while running" test -n "$(dds_shm_files)"
  kill -$signal $pub $sub
  status_pub=0; wait $pub || status_pub=$?
  status_sub=0; wait $sub || status_sub=$?
  check "SIG$signal: both exit 0 ($status_pub, $status_sub)" test $status_pub -eq 0 -a $status_sub -eq 0
  check "SIG$signal: samples flowed" grep -q "seq:" "$WORK/echo.yaml"
  check "SIG$signal: nothing left in /dev/shm" test -z "$(dds_shm_files)"
done
finish
