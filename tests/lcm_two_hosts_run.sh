#!/usr/bin/env bash
# Two hosts on one segment, for real: run by `tools/netns_run.sh --two-hosts`
# (CTest: lcm_two_hosts), which makes two namespaces A and B joined by a veth
# pair. The loop runs on A, the logger and a command sender on B. Bounded:
# about 20 s.
#   1. TTL 1 (the README's "several hosts" URL): the run reaches B's logger;
#      every tick published is logged there or counted lost (exact accounting
#      against the sender's telemetry_published).
#   2. TTL 0 (the URL used on one host): nothing reaches B, while a logger on
#      A itself records the run, accounted the same way (the security note's
#      claim).
#   3. A command sent from B is answered on B (status with its seq).
set -euo pipefail
ROOT="$1"
BUILD="$2"
OUT="$BUILD/tests/two_hosts_out"
source "$ROOT/tools/lcm_env.sh"  # PY, LCM_BIN, LOGGER
rm -rf "$OUT" && mkdir -p "$OUT"
export RRR_LCM_TYPES="$BUILD/lcm_gen"
: "${RRR_NS_A:?run through tools/netns_run.sh --two-hosts}" "${RRR_NS_B:?}"
URL1='udpm://239.255.76.67:7667?ttl=1&recv_buf_size=4194304'
URL0='udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304'
# on HOST URL COMMAND...: runs COMMAND on host A or B with that LCM URL.
# bg HOST URL COMMAND...: the same in the background; BG is then its pid
# (ip netns exec, env and chrt all exec, so it is the command's own).
ns_of() { [ "$1" = A ] && echo "$RRR_NS_A" || echo "$RRR_NS_B"; }
on() { ip netns exec "$(ns_of "$1")" env LCM_DEFAULT_URL="$2" "${@:3}"; }
bg() { ip netns exec "$(ns_of "$1")" env LCM_DEFAULT_URL="$2" "${@:3}" & BG=$!; }
# account LOG SUMMARY: exact accounting of the run's state and timing
# messages in LOG (one of each per tick; ticks are the sequence numbers):
# received + lost == published (the summary's telemetry_published, the sender
# itself having lost none), lost = the ticks absent. Prints
# "states_received states_lost timing_lost published"; exits 1 if it does not add up.
account() {
  "$PY" - "$1" "$2" <<'PY'
import json, os, sys
sys.path.insert(0, os.path.join(os.environ["ROOT_DIR"], "tools"))
from rrr_tools import common
rrr_msgs = common.import_types()
import lcm
dec = common.decoders(rrr_msgs)
s = json.load(open(sys.argv[2]))
published = s["telemetry_published"]
if s["telemetry_dropped"] or s["telemetry_publish_failures"] or published != s["ticks"]:
    sys.exit(f"check failed: the sender lost samples itself: {published} published of {s['ticks']} ticks")
got = {"state": [], "timing": []}
if os.path.exists(sys.argv[1]):
    for e in lcm.EventLog(sys.argv[1], "r"):
        k = dec.get(e.data[:8])
        if k and k[0] in got:
            got[k[0]].append(k[1](e.data).tick)
lost = {}
for kind, ticks in got.items():
    if ticks != sorted(ticks) or len(set(ticks)) != len(ticks) or (ticks and not 0 <= ticks[0] <= ticks[-1] < published):
        sys.exit(f"check failed: {kind} ticks out of order, repeated or outside 0..{published - 1}")
    lost[kind] = len(set(range(published)) - set(ticks))
    if len(ticks) + lost[kind] != published:
        sys.exit(f"check failed: {kind}: {len(ticks)} received + {lost[kind]} lost != {published} published")
print(len(got["state"]), lost["state"], lost["timing"], published)
PY
}
# The loss a logger may show (states and timing, each): BOUND_LOST of 2000.
# lcm-logger's LCM queue holds 30 messages (no option for it), 15 ms at 2,000
# messages/s: a stall of the logger drops the rest of the stall. Measured
# here (10 runs in a row, 20 logger sessions, machine shared with other
# builds, the logger at SCHED_FIFO 10 where permitted): 0 lost of 2000 every
# time. The same logger lost at most 63 of 5,000 in one stall in lcm_netns
# (tests/check_lcm_run.py), so the bound is that burst with a margin of 1.6:
# 100 (5 %).
BOUND_LOST=100
export ROOT_DIR="$ROOT"

echo "== 1. TTL 1: the loop on host A, lcm-logger on host B"
bg B "$URL1" $LOGGER --quiet "$OUT/ttl1_b.lcmlog"; L=$BG
sleep 0.5
on A "$URL1" "$BUILD/bin/rrr_control" --duration 2 --quiet --summary "$OUT/ttl1.json" > /dev/null
sleep 0.5; kill -TERM $L; wait $L || true
read -r got lost tlost published < <(account "$OUT/ttl1_b.lcmlog" "$OUT/ttl1.json") || exit 1
ip netns exec "$RRR_NS_B" awk '/^Udp:/' /proc/net/snmp  # the kernel's view on B: RcvbufErrors
echo "  host B logged $got state messages of $published published: $lost states and $tlost timing messages lost"
[ "$published" -eq 2000 ] || { echo "check failed: the run published $published states, expected 2000"; exit 1; }
[ "$got" -ge 2 ] && [ "$lost" -le "$BOUND_LOST" ] && [ "$tlost" -le "$BOUND_LOST" ] ||
  { echo "check failed: TTL 1 did not carry the run to host B ($lost states, $tlost timing lost; bound $BOUND_LOST)"; exit 1; }

echo "== 2. TTL 0: the loop on host A, lcm-logger on both hosts"
bg B "$URL0" $LOGGER --quiet "$OUT/ttl0_b.lcmlog"; LB=$BG
bg A "$URL0" $LOGGER --quiet "$OUT/ttl0_a.lcmlog"; LA=$BG
sleep 0.5
on A "$URL0" "$BUILD/bin/rrr_control" --duration 2 --quiet --summary "$OUT/ttl0.json" > /dev/null
sleep 0.5; kill -TERM $LA $LB; wait $LA || true; wait $LB || true
read -r got_a lost_a tlost_a published < <(account "$OUT/ttl0_a.lcmlog" "$OUT/ttl0.json") || exit 1
read -r got_b _ < <(account "$OUT/ttl0_b.lcmlog" "$OUT/ttl0.json") || exit 1
echo "  host A logged $got_a ($lost_a states, $tlost_a timing lost), host B $got_b state messages of $published published"
[ "$got_a" -ge 2 ] && [ "$lost_a" -le "$BOUND_LOST" ] && [ "$tlost_a" -le "$BOUND_LOST" ] ||
  { echo "check failed: with TTL 0 the logger on host A itself missed the run ($lost_a lost; bound $BOUND_LOST)"; exit 1; }
[ "$got_b" -eq 0 ] || { echo "check failed: with TTL 0, $got_b messages left host A"; exit 1; }

echo "== 3. a command from host B, answered on host B"
bg A "$URL1" "$BUILD/bin/rrr_control" --duration 6 --quiet --summary "$OUT/cmd.json" > /dev/null; C=$BG
on B "$URL1" "$PY" - <<'PY'
import os, sys, time
sys.path.insert(0, os.path.join(os.environ["ROOT_DIR"], "tools"))
from rrr_tools import common
rrr_msgs = common.import_types()
import lcm
lc = lcm.LCM()
answers = []
lc.subscribe("RRR_STATUS", lambda ch, data: answers.append(rrr_msgs.status_t.decode(data)))
time.sleep(1.0)
c = rrr_msgs.command_t()
c.utime, c.seq, c.kind, c.num_waypoints, c.num_joints = int(time.time() * 1e6), 4242, rrr_msgs.command_t.HOLD, 0, 3
lc.publish("RRR_COMMAND", c.encode())
end = time.time() + 3.0
while time.time() < end and not any(a.command_seq == 4242 for a in answers):
    lc.handle_timeout(100)
mine = [a for a in answers if a.command_seq == 4242]
print(f"  host B: {len(answers)} status messages, answer to seq 4242: "
      f"{'accepted' if mine and mine[0].command_accepted else mine[0].reason if mine else 'none'}")
sys.exit(0 if mine and mine[0].command_accepted else "check failed: the command from host B was not answered as accepted")
PY
wait $C
echo "lcm_two_hosts: all checks passed"
