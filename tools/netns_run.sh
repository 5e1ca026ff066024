#!/usr/bin/env bash
# Runs a command inside a private network namespace whose only interface is
# loopback with multicast routed to it, so LCM's UDP multicast never leaves
# this host (and never reaches the host's own network). The namespace is
# created here and deleted on exit, whatever happens.
#
#   tools/netns_run.sh COMMAND [ARGS...]
#
# Inside, LCM_DEFAULT_URL is udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304
# unless already set.
# Exit code: the command's; 77 when namespaces cannot be made here (not root,
# no `ip`), with a message saying why (CTest reads 77 as "skipped").
set -u

if [ "$#" -eq 0 ]; then
  echo "usage: tools/netns_run.sh COMMAND [ARGS...]" >&2
  exit 2
fi
if ! command -v ip >/dev/null 2>&1; then
  echo "netns_run: 'ip' (iproute2) not found; run ./tools/install_deps.sh" >&2
  exit 77
fi
if [ "$(id -u)" -ne 0 ]; then
  echo "netns_run: creating a network namespace needs root; LCM cross-process runs are skipped" >&2
  exit 77
fi

NS="rrr_$$_$RANDOM"
if ! ip netns add "$NS" 2>/tmp/netns_err_$$; then
  echo "netns_run: cannot create network namespace: $(cat /tmp/netns_err_$$)" >&2
  rm -f /tmp/netns_err_$$
  exit 77
fi
rm -f /tmp/netns_err_$$
cleanup() { ip netns del "$NS" 2>/dev/null || true; }
trap cleanup EXIT
trap 'exit 130' INT TERM

# A 4 MiB receive buffer (capped by net.core.rmem_max): several seconds of
# telemetry at 1 kHz, so a receiver starved of CPU for a moment loses nothing.
export LCM_DEFAULT_URL="${LCM_DEFAULT_URL:-udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304}"
ip netns exec "$NS" sh -c 'ip link set lo up && ip link set lo multicast on && ip route add 224.0.0.0/4 dev lo' || {
  echo "netns_run: cannot set up loopback multicast in the namespace" >&2
  exit 77
}
ip netns exec "$NS" "$@"
