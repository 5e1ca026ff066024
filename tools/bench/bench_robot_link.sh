#!/usr/bin/env bash
# The robot's wire, measured (controller/hardware/README.md): rrr_robot at
# 1 kHz and bench_robot_echo, the smallest controller (it answers each state
# at once), over LCM inside network namespaces made and deleted by
# tools/netns_run.sh: one host's loopback, or --two-hosts across the veth
# pair (robot on A, controller on B). Prints one JSON object: the robot's
# round trip (state hand-off to the answer's arrival, us), its missed, late
# and rejected commands, brakings, overruns and wake-up latency, and what the
# echo saw.
#   tools/bench/bench_robot_link.sh BUILD_DIR [SECONDS] [--two-hosts]
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
BUILD="$1"; SECS="${2:-10}"; MODE="${3:-}"
OUT="$(mktemp -d)"
trap 'rm -rf "$OUT"' EXIT
ECHO_S=$(awk "BEGIN{print $SECS + 2}")
if [ "$MODE" = "--two-hosts" ]; then
  URL='udpm://239.255.76.67:7667?ttl=1&recv_buf_size=4194304'
  "$ROOT/tools/netns_run.sh" --two-hosts sh -c "
    ip netns exec \"\$RRR_NS_B\" env LCM_DEFAULT_URL='$URL' '$BUILD/bin/bench_robot_echo' $ECHO_S > '$OUT/echo.json' & E=\$!
    sleep 0.5
    ip netns exec \"\$RRR_NS_A\" '$BUILD/bin/rrr_robot' --lcm-url '$URL' --duration $SECS --quiet --summary '$OUT/robot.json' > /dev/null
    wait \$E"
else
  "$ROOT/tools/netns_run.sh" sh -c "
    '$BUILD/bin/bench_robot_echo' $ECHO_S > '$OUT/echo.json' & E=\$!
    sleep 0.5
    '$BUILD/bin/rrr_robot' --lcm-url \"\$LCM_DEFAULT_URL\" --duration $SECS --quiet --summary '$OUT/robot.json' > /dev/null
    wait \$E"
fi
python3 - "$OUT" "$SECS" "${MODE:-loopback}" <<'PYEOF'
import json, sys
out, secs, mode = sys.argv[1], float(sys.argv[2]), sys.argv[3]
r = json.load(open(out + "/robot.json"))
e = json.load(open(out + "/echo.json"))
c = r["commands"]
print(json.dumps({"link": mode.lstrip("-"), "seconds": secs, "ticks": r["ticks"],
                  "round_trip_us": r["round_trip_us"], "accepted": c["accepted"], "late": c["late"],
                  "missed": c["missed"], "rejected": c["rejected"], "resets": c["resets"],
                  "brakings": r["brakings"], "overruns": r["overruns"], "wake_latency_us": r["wake_latency_us"],
                  "final_mode": r["final_mode"], "echo": e}))
PYEOF
