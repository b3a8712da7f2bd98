#!/usr/bin/env bash
# Multi-megabyte maps and full depth frames cross process boundaries intact, over
# the default transports and over UDP only (fragmentation), and a late joiner still
# gets the latched map.
source "$(dirname "$0")/lib.sh"
for transport in default udp; do
  "$BIN/large_samples" send 6000000 60000 --transport $transport 2>/dev/null &
  sender=$!
  sleep 1  # the receiver joins late: the map must come from the latched history
  status=0
  "$BIN/large_samples" receive 6000000 60000 --transport $transport > "$WORK/$transport.txt" 2>&1 || status=$?
  cat "$WORK/$transport.txt"
  check "$transport: 6 MB map and 60000-point cloud arrived intact" test $status -eq 0
  kill -INT $sender; wait $sender || true
done
finish
