#!/usr/bin/env bash
# Runs a command in its own network and mount namespace: only a loopback
# interface (up, multicast on, with a multicast route) and a private tmpfs on
# /dev/shm. DDS discovery of the test therefore sees only the test's own
# participants, and shared-memory files it leaves cannot touch the host.
# When the command ends (or fails, or is killed) every process it started in the
# namespace is killed and the namespace disappears with them.
#
# Usage: tests/isolated.sh COMMAND [ARGS...]
# Needs root (or CAP_SYS_ADMIN); without it the test is reported as skipped
# (exit 77, CTest's SKIP_RETURN_CODE) with the reason.
set -euo pipefail
if [ "$#" -lt 1 ]; then
  echo "usage: $0 COMMAND [ARGS...]" >&2
  exit 2
fi
if [ "${AUTOTRANS_IN_NAMESPACE:-}" != "1" ]; then
  if ! unshare -n -m true 2>/dev/null; then
    echo "SKIP: cannot create network/mount namespaces here (need root: unshare -n -m)" >&2
    exit 77
  fi
  export AUTOTRANS_IN_NAMESPACE=1
  # --fork + --kill-child: the namespace dies with this script; --pid makes every
  # descendant die with it too.
  exec unshare -n -m -p --fork --kill-child --mount-proc "$0" "$@"
fi
mount --make-rprivate / 2>/dev/null || true
mount -t tmpfs -o size=512m tmpfs /dev/shm
ip link set lo up
ip link set lo multicast on
ip route add 224.0.0.0/4 dev lo 2>/dev/null || true
cleanup() {
  # Everything else in this pid namespace is ours.
  pkill -TERM -P $$ 2>/dev/null || true
  sleep 0.2
  kill -KILL -1 2>/dev/null || true
}
trap cleanup EXIT
"$@"
