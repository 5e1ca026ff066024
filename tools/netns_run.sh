#!/usr/bin/env bash
# Runs a command inside a private network namespace whose only interface is
# loopback with multicast routed to it, so LCM's UDP multicast never leaves
# this host (and never reaches the host's own network). The namespace is
# created here and deleted on exit, whatever happens.
#
#   tools/netns_run.sh COMMAND [ARGS...]
#   tools/netns_run.sh --two-hosts COMMAND [ARGS...]
#
# Inside, LCM_DEFAULT_URL is udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304
# unless already set.
#
# --two-hosts: two namespaces joined by a veth pair (10.77.0.1/24 and
# 10.77.0.2/24, multicast routed over it), as two hosts on one segment, and
# nothing else: no packet can reach the host's network. COMMAND runs in the
# host's namespace with RRR_NS_A and RRR_NS_B naming them, to start each
# side with `ip netns exec "$RRR_NS_A" ...`.
# Exit code: the command's; 77 only when namespaces cannot be made here at all
# (not root, no `ip`, `ip netns add` refused), with a message saying why
# (CTest reads 77 as "skipped"); 1 when a namespace was made but setting it up
# failed (veth pair, addresses, multicast routes): that is a real failure.
set -u

TWO_HOSTS=0
if [ "${1:-}" = "--two-hosts" ]; then TWO_HOSTS=1; shift; fi
if [ "$#" -eq 0 ]; then
  echo "usage: tools/netns_run.sh [--two-hosts] COMMAND [ARGS...]" >&2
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

if [ "$TWO_HOSTS" -eq 1 ]; then
  A="rrr_a_$$_$RANDOM" B="rrr_b_$$_$RANDOM"
  if ! ip netns add "$A" 2>/tmp/netns_err_$$ || ! ip netns add "$B" 2>>/tmp/netns_err_$$; then
    echo "netns_run: cannot create network namespaces: $(cat /tmp/netns_err_$$)" >&2
    rm -f /tmp/netns_err_$$
    ip netns del "$A" 2>/dev/null; ip netns del "$B" 2>/dev/null
    exit 77
  fi
  rm -f /tmp/netns_err_$$
  # Whatever still runs in a namespace is stopped before it is deleted.
  cleanup2() {
    for ns in "$A" "$B"; do
      pids="$(ip netns pids "$ns" 2>/dev/null)"; [ -n "$pids" ] && kill $pids 2>/dev/null
      ip netns del "$ns" 2>/dev/null || true
    done
  }
  trap cleanup2 EXIT
  trap 'exit 130' INT TERM
  # The veth pair is created inside A, its peer moved to B: it never exists in the host's namespace.
  # RRR_NETNS_BREAK_SETUP=1 (tests only): the set-up fails here, after the namespaces were made.
  if ! { [ -z "${RRR_NETNS_BREAK_SETUP:-}" ] && ip netns exec "$A" ip link add vA type veth peer name vB &&
         ip netns exec "$A" ip link set vB netns "$B" &&
         ip netns exec "$A" sh -c 'ip link set lo up && ip addr add 10.77.0.1/24 dev vA && ip link set vA up multicast on && ip route add 224.0.0.0/4 dev vA' &&
         ip netns exec "$B" sh -c 'ip link set lo up && ip addr add 10.77.0.2/24 dev vB && ip link set vB up multicast on && ip route add 224.0.0.0/4 dev vB'; }; then
    # Namespaces work here, so this is a failure, not a reason to skip.
    echo "netns_run: namespaces were created but joining them by a veth pair failed (see the error above)" >&2
    exit 1
  fi
  export RRR_NS_A="$A" RRR_NS_B="$B"
  "$@"
  exit $?
fi

NS="rrr_$$_$RANDOM"
if ! ip netns add "$NS" 2>/tmp/netns_err_$$; then
  echo "netns_run: cannot create network namespace: $(cat /tmp/netns_err_$$)" >&2
  rm -f /tmp/netns_err_$$
  exit 77
fi
rm -f /tmp/netns_err_$$
cleanup() {
  pids="$(ip netns pids "$NS" 2>/dev/null)"; [ -n "$pids" ] && kill $pids 2>/dev/null
  ip netns del "$NS" 2>/dev/null || true
}
trap cleanup EXIT
trap 'exit 130' INT TERM

# A 4 MiB receive buffer (capped by net.core.rmem_max): several seconds of
# telemetry at 1 kHz, so a receiver starved of CPU for a moment loses nothing.
export LCM_DEFAULT_URL="${LCM_DEFAULT_URL:-udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304}"
[ -z "${RRR_NETNS_BREAK_SETUP:-}" ] &&
  ip netns exec "$NS" sh -c 'ip link set lo up && ip link set lo multicast on && ip route add 224.0.0.0/4 dev lo' || {
  echo "netns_run: the namespace was created but setting up loopback multicast in it failed (see above)" >&2
  exit 1
}
ip netns exec "$NS" "$@"
