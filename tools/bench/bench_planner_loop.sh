#!/usr/bin/env bash
# What the planner thread costs the 1 kHz loop: rrr_control in real time,
# PAIRS rounds of four runs, alternately:
#   without  the RRR trajectory of default.json's four moves (8.5 s), no planner;
#   shadow   the same with the planner in shadow mode (planner.follow false:
#            it solves every 50 ms from the measured state, and the arm moves
#            exactly as without it);
#   one_move one trajectory to the planner demo's goal (2.5 s, then held), no planner;
#   follow   the planner demo (rrr_planner.json's goal and sphere), the plans
#            followed: each accepted plan is copied into the loop's follower on
#            the tick it arrives, once every 50 ticks.
# Every run times the plant alone (loop.profile_plant), so that the loop's own
# work (compute less the plant's step, tick by tick: what stays on the loop's
# thread with a real arm) is reported apart from the simulated arm's.
# Prints the loop's wake latency and compute p99 and max and overruns per run,
# and the ratios shadow / without (the same motion) and follow / one_move
# (about the same motion: one move to the same goal, then rest; not the same
# path). Not a test: the figures depend on the machine's load.
#
#   tools/bench/bench_planner_loop.sh [PAIRS (default 3)] [BUILD (default build)]
set -euo pipefail
pairs="${1:-3}"
build="${2:-build}"
exe="$build/bin/rrr_control"
[[ -x "$exe" ]] || { echo "bench_planner_loop: $exe not built" >&2; exit 2; }
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

common='"robot": "rrr", "loop": {"rate_hz": 1000, "duration_s": 8.5, "profile_plant": true},
  "trajectory": [
    {"q": [0.8, 0.2, 1.5], "duration": 2.0}, {"q": [1.2, 1.9, 0.5], "duration": 2.0},
    {"q": [-0.5, -1.2, 0.5], "duration": 2.5}, {"q": [0.0, 0.0, 0.0], "duration": 2.0}]'
echo "{ $common }" > "$work/without.json"
echo "{ $common, \"planner\": {\"enabled\": true, \"follow\": false, \"rate_hz\": 20, \"goal_q\": [1.2, 1.9, 0.5],
  \"obstacles\": [{\"center\": [0.45, 0.45, 0.0], \"radius\": 0.08}]} }" > "$work/shadow.json"
demo='"robot": "rrr", "loop": {"rate_hz": 1000, "duration_s": 8.5, "profile_plant": true}, "plant": {"initial_q": [-0.3, 0.2, 0.0]}'
echo "{ $demo, \"trajectory\": [{\"q\": [1.2, 1.9, 0.5], \"duration\": 2.5}] }" > "$work/one_move.json"
echo "{ $demo, \"planner\": {\"enabled\": true, \"rate_hz\": 20, \"goal_q\": [1.2, 1.9, 0.5],
  \"obstacles\": [{\"center\": [0.45, 0.45, 0.0], \"radius\": 0.08}]} }" > "$work/follow.json"

for i in $(seq 1 "$pairs"); do
  for mode in without shadow one_move follow; do
    echo "bench_planner_loop: pair $i of $pairs, $mode ..." >&2
    "$exe" --config "$work/$mode.json" --quiet --summary "$work/$mode.$i.json" > /dev/null
  done
done

python3 - "$work" "$pairs" <<'PY'
import json, statistics, sys
work, pairs = sys.argv[1], int(sys.argv[2])
modes = ("without", "shadow", "one_move", "follow")
pairs_of = {"shadow / without": ("shadow", "without"), "follow / one_move": ("follow", "one_move")}
keys = {"wake p99": "wake_latency_us", "compute p99": "compute_us", "plant p99": "plant_us",
        "loop's own p99": "loop_own_us"}
ratios = {(k, m): [] for k in pairs_of for m in keys}
print("| round | run | wake p99 us | wake max us | compute p99 us | compute max us | plant p99 us | loop's own p99 us "
      "| overruns | solves | plans followed | solve median ms |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|")
for i in range(1, pairs + 1):
    s = {m: json.load(open(f"{work}/{m}.{i}.json")) for m in modes}
    for m in modes:
        j = s[m]
        p = j.get("planner")
        print(f"| {i} | {m} | {j['wake_latency_us']['p99']:.1f} | {j['wake_latency_us']['max']:.1f} | "
              f"{j['compute_us']['p99']:.1f} | {j['compute_us']['max']:.1f} | {j['plant_us']['p99']:.1f} | "
              f"{j['loop_own_us']['p99']:.1f} | {j['overruns']} | "
              f"{p['solves'] if p else '-'} | {p['plans_followed'] if p else '-'} | "
              f"{p['solve_ms']['median'] if p else float('nan'):.2f} |")
    for (k, m), v in ratios.items():
        a, b = pairs_of[k]
        v.append(s[a][keys[m]]["p99"] / s[b][keys[m]]["p99"])
for (k, m), v in ratios.items():
    print(f"{m} {k}: " + ", ".join(f"{r:.2f}" for r in v) + f" (median {statistics.median(v):.2f})")
PY
