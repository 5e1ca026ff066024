#!/usr/bin/env bash
# Tracking through the wire against tracking in-process, one table
# (controller/hardware/README.md): the shipped default configuration's
# trajectory, in real time, run
#   1. in-process (the simulated arm, the torque applied in its own tick);
#   2. in-process with controller.torque_delay_ticks = 1 (each torque applied
#      one tick after its state: what an on-time answer over the wire gives,
#      since the robot applies a command from its next tick);
#   3. against rrr_robot on one host's loopback (netns);
#   4. against rrr_robot on the other host of the veth pair (netns).
# Prints per run: the tracking error (rms and max, rad, per joint), the
# controller's state-to-command latency p50 / p99 (us) and the robot's
# missed and late commands.
#   tools/bench/bench_robot_tracking.sh BUILD_DIR [SECONDS]
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
BUILD="$1"; SECS="${2:-8.5}"
OUT="$(mktemp -d)"
trap 'rm -rf "$OUT"' EXIT
CFG="$ROOT/controller/rrr_control/config/default.json"
sed 's/"torque_delay_ticks": 0/"torque_delay_ticks": 1/' "$CFG" > "$OUT/delay1.json"
grep -q '"torque_delay_ticks": 1' "$OUT/delay1.json" || { echo "bench: torque_delay_ticks not found in $CFG" >&2; exit 1; }
ROBOT_S=$(awk "BEGIN{print $SECS + 3}")
C="$BUILD/bin/rrr_control"
R="$BUILD/bin/rrr_robot"
echo "bench_robot_tracking: 1/4 in-process" >&2
"$C" --duration "$SECS" --quiet --summary "$OUT/inproc.json" > /dev/null
echo "bench_robot_tracking: 2/4 in-process, torque one tick late" >&2
"$C" --config "$OUT/delay1.json" --duration "$SECS" --quiet --summary "$OUT/delay1_run.json" > /dev/null
echo "bench_robot_tracking: 3/4 rrr_robot on loopback" >&2
"$ROOT/tools/netns_run.sh" sh -c "
  '$R' --lcm-url \"\$LCM_DEFAULT_URL\" --duration $ROBOT_S --quiet --summary '$OUT/robot_lo.json' > /dev/null & P=\$!
  sleep 0.5
  '$C' --arm lcm --duration $SECS --quiet --summary '$OUT/lo.json' > /dev/null 2> '$OUT/lo.err'
  wait \$P"
echo "bench_robot_tracking: 4/4 rrr_robot across the veth pair" >&2
URL='udpm://239.255.76.67:7667?ttl=1&recv_buf_size=4194304'
"$ROOT/tools/netns_run.sh" --two-hosts sh -c "
  ip netns exec \"\$RRR_NS_A\" '$R' --lcm-url '$URL' --duration $ROBOT_S --quiet --summary '$OUT/robot_veth.json' > /dev/null & P=\$!
  sleep 0.5
  ip netns exec \"\$RRR_NS_B\" '$C' --lcm-url '$URL' --arm lcm --duration $SECS --quiet --summary '$OUT/veth.json' > /dev/null 2> '$OUT/veth.err'
  wait \$P"
python3 - "$OUT" <<'PYEOF'
import json, os, sys
out = sys.argv[1]
load = lambda n: json.load(open(os.path.join(out, n)))
rows = [("in-process", load("inproc.json"), None), ("in-process, tau 1 tick late", load("delay1_run.json"), None),
        ("rrr_robot, loopback", load("lo.json"), load("robot_lo.json")),
        ("rrr_robot, veth (2 hosts)", load("veth.json"), load("robot_veth.json"))]
fmt = lambda v: " ".join(f"{x:.3e}" for x in v)
print(f"{'run':30s} {'rms error, rad':34s} {'max error, rad':34s} {'latency p50/p99 us':19s} robot missed/late")
for name, c, r in rows:
    e = c["tracking_error_rad"]
    lat = f"{c['link']['latency_us']['p50']:.0f} / {c['link']['latency_us']['p99']:.0f}" if "link" in c else "-"
    rob = f"{r['commands']['missed']} / {r['commands']['late']}" if r else "-"
    print(f"{name:30s} {fmt(e['rms']):34s} {fmt(e['max']):34s} {lat:19s} {rob}")
PYEOF
