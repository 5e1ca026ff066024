#!/usr/bin/env bash
# What the planner thread costs the 1 kHz loop: rrr_control in real time on
# the same RRR trajectory (default.json's four moves, 8.5 s) without the
# planner and with it in shadow mode (planner.follow false: the planner
# solves every 50 ms from the measured state, the arm moves exactly as
# without it), alternately, PAIRS times. Prints the loop's wake latency and
# compute p99 and max, overruns, and the ratio with/without of each run pair
# and over all. Not a test: the figures depend on the machine's load.
#
#   tools/bench/bench_planner_loop.sh [PAIRS (default 3)] [BUILD (default build)]
set -euo pipefail
pairs="${1:-3}"
build="${2:-build}"
exe="$build/bin/rrr_control"
[[ -x "$exe" ]] || { echo "bench_planner_loop: $exe not built" >&2; exit 2; }
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

common='"robot": "rrr", "loop": {"rate_hz": 1000, "duration_s": 8.5},
  "trajectory": [
    {"q": [0.8, 0.2, 1.5], "duration": 2.0}, {"q": [1.2, 1.9, 0.5], "duration": 2.0},
    {"q": [-0.5, -1.2, 0.5], "duration": 2.5}, {"q": [0.0, 0.0, 0.0], "duration": 2.0}]'
echo "{ $common }" > "$work/without.json"
echo "{ $common, \"planner\": {\"enabled\": true, \"follow\": false, \"rate_hz\": 20, \"goal_q\": [1.2, 1.9, 0.5],
  \"obstacles\": [{\"center\": [0.45, 0.45, 0.0], \"radius\": 0.08}]} }" > "$work/shadow.json"

for i in $(seq 1 "$pairs"); do
  for mode in without shadow; do
    echo "bench_planner_loop: pair $i of $pairs, $mode ..." >&2
    "$exe" --config "$work/$mode.json" --quiet --summary "$work/$mode.$i.json" > /dev/null
  done
done

python3 - "$work" "$pairs" <<'PY'
import json, sys
work, pairs = sys.argv[1], int(sys.argv[2])
rows, ratios = [], {"wake p99": [], "compute p99": []}
print("| pair | planner | wake p99 us | wake max us | compute p99 us | compute max us | overruns | solves | solve median ms |")
print("|---|---|---|---|---|---|---|---|---|")
for i in range(1, pairs + 1):
    s = {m: json.load(open(f"{work}/{m}.{i}.json")) for m in ("without", "shadow")}
    for m in ("without", "shadow"):
        j = s[m]
        p = j.get("planner")
        print(f"| {i} | {'shadow' if p else 'none'} | {j['wake_latency_us']['p99']:.1f} | {j['wake_latency_us']['max']:.1f} | "
              f"{j['compute_us']['p99']:.1f} | {j['compute_us']['max']:.1f} | {j['overruns']} | "
              f"{p['solves'] if p else '-'} | {p['solve_ms']['median'] if p else float('nan'):.2f} |")
    ratios["wake p99"].append(s["shadow"]["wake_latency_us"]["p99"] / s["without"]["wake_latency_us"]["p99"])
    ratios["compute p99"].append(s["shadow"]["compute_us"]["p99"] / s["without"]["compute_us"]["p99"])
for k, v in ratios.items():
    print(f"{k} with / without the planner: " + ", ".join(f"{r:.2f}" for r in v) + f" (median {sorted(v)[len(v) // 2]:.2f})")
PY
