#!/usr/bin/env bash
# SIGINT, SIGTERM and SIGHUP end a participant cleanly: exit 0 and nothing left in
# /dev/shm. HUP-HUP: a hang-up may come twice (terminal and shell; a dying launcher's
# parent-death signal, once per thread of it): the second must not make it exit at once.
source "$(dirname "$0")/lib.sh"
for way in INT TERM HUP HUP-HUP; do
  "$AUTOTRANS" topic pub uav0/state '{quad_attitude: {w: 1}, cable_direction: {z: -1}}' --rate 100 2>/dev/null &
  pub=$!
  "$AUTOTRANS" topic echo uav0/state > "$WORK/echo.yaml" &
  sub=$!
  sleep 2
  check "$way: shared memory in use while running" test -n "$(dds_shm_files)"
  case $way in
    HUP-HUP) kill -HUP $pub $sub; sleep 0.01; kill -HUP $pub $sub 2>/dev/null || true ;;
    *) kill -$way $pub $sub ;;
  esac
  status_pub=0; wait $pub || status_pub=$?
  status_sub=0; wait $sub || status_sub=$?
  check "$way: both exit 0 ($status_pub, $status_sub)" test $status_pub -eq 0 -a $status_sub -eq 0
  check "$way: samples flowed" grep -q "seq:" "$WORK/echo.yaml"
  check "$way: nothing left in /dev/shm" test -z "$(dds_shm_files)"
  rm -f /dev/shm/fastrtps_* /dev/shm/sem.fastrtps_* /dev/shm/fast_datasharing* 2>/dev/null || true
done
finish
