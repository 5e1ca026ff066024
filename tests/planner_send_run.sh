#!/usr/bin/env bash
# The planner's LCM inputs and telemetry across processes, inside a private
# network namespace made by tools/netns_run.sh (CTest: planner_send_netns),
# with the tools a user runs: rrr_control on the shipped RRR planner demo in
# real time, tools/send_command.py sending spheres and goals, and a separate
# LCM subscriber counting plan_t. Bounded: about 15 s (at most 60 s).
#   - 4 spheres (the problem has 3 slots) and a joint goal outside the limits:
#     refused, the reason printed, exit 1;
#   - a trajectory takes the arm from the planner; a new sphere is accepted;
#   - a tip goal (0.1, 0.6) m, elbow up, roll 0.2 rad gives the arm back: the
#     run ends with the tip there, by this script's own drawing of the arm
#     (shoulder-elbow 0.4 m, elbow-tip 0.35 m, q2 absolute), from the trace, elbow up;
#   - every solve reached the subscriber as plan_t (received == published).
set -euo pipefail
ROOT="$1"
BUILD="$2"
OUT="$BUILD/tests/planner_send_out"
source "$ROOT/tests/send_command_lib.sh"  # PY, SEND, fail, send

# The plan_t subscriber, started first, ends at rrr_control's final status
# (mode STOPPED or later), or by itself after 60 s.
PYTHONPATH="$BUILD/lcm_gen" "$PY" - "$OUT/plans.json" <<'EOF_PY' &
import json, select, sys, time
import lcm
from rrr_msgs import plan_t, status_t
got = {"plans": 0, "accepted": 0, "last_goal": None, "obstacles": [], "final_status": False}
def on_status(_c, data):
    if status_t.decode(data).mode >= status_t.STOPPED:
        got["final_status"] = True
def on_plan(_c, data):
    p = plan_t.decode(data)
    got["plans"] += 1
    got["accepted"] += int(p.accepted)
    got["last_goal"] = list(p.goal)
    got["obstacles"] = [list(c) + [r] for c, r in zip(p.obstacle_center, p.obstacle_radius)]
lc = lcm.LCM()
lc.subscribe("RRR_PLAN", on_plan).set_queue_capacity(100000)
lc.subscribe("RRR_STATUS", on_status)
end = time.monotonic() + 60
while time.monotonic() < end and not got["final_status"]:
    if select.select([lc.fileno()], [], [], 0.05)[0]:
        lc.handle()
json.dump(got, open(sys.argv[1], "w"))
EOF_PY
SUB=$!

"$BUILD/bin/rrr_control" --config "$ROOT/controller/rrr_control/config/rrr_planner.json" --duration 10 --quiet \
  --summary "$OUT/summary.json" --trace "$OUT/trace.csv" > "$OUT/run.out" 2>&1 & C=$!
for _ in $(seq 1 20); do
  if "$SEND" status --timeout 1 > "$OUT/ready.out" 2>&1; then break; fi
  kill -0 $C 2>/dev/null || fail "rrr_control exited before it answered"
done
send four_spheres 1 obstacles --seq 1 --sphere 0.5 0 0 0.1 --sphere 0.6 0 0 0.1 --sphere 0.7 0 0 0.1 --sphere 0.8 0 0 0.1
grep -q "REFUSED: num_obstacles 4 outside 0..3" "$OUT/four_spheres.out" || fail "four_spheres: no reason"
send outside 1 goal --seq 2 --q 0 9 0
grep -q "REFUSED: q\[1\] = 9.000000 rad outside the joint limits" "$OUT/outside.out" || fail "outside: no reason"
send traj 0 trajectory --seq 3 --q 0.0 1.0 0.0 --duration 1.0
sleep 1.5
send sphere 0 obstacles --seq 4 --sphere -0.5 0.2 0 0.06
send tip 0 goal --seq 5 --tip 0.1 0.6 --roll 0.2 --elbow up
grep -q "applied at tick" "$OUT/tip.out" || fail "tip: not applied"
set +e; wait $C; rc=$?; set -e
[ "$rc" -eq 0 ] || { cat "$OUT/run.out"; fail "rrr_control exited $rc"; }
wait $SUB || fail "the plan_t subscriber failed"

"$PY" - "$OUT" <<'EOF_PY'
import csv, json, math, sys
out = sys.argv[1]
def fail(msg):
    sys.exit(f"check failed: {msg}")
s = json.load(open(f"{out}/summary.json"))
p = s["planner"]
got = json.load(open(f"{out}/plans.json"))
if p["goals_applied"] != 1 or p["obstacle_sets_taken"] != 1 or not p["following_at_end"]:
    fail(f"planner {p}")
if not got["final_status"]:
    fail("the subscriber saw no final status within 60 s")
if got["plans"] != p["plans_published"] or p["plans_published"] != p["solves"]:
    fail(f"plan_t received {got['plans']}, published {p['plans_published']}, solves {p['solves']}")
if got["obstacles"] != [[-0.5, 0.2, 0.0, 0.06]]:
    fail(f"the last plan's spheres {got['obstacles']}")
with open(f"{out}/trace.csv") as f:
    last = list(csv.DictReader(f))[-1]
q1, q2, q3 = (float(last[f"q{i}_rad"]) for i in (1, 2, 3))
x, y = 0.4 * math.cos(q1) + 0.35 * math.cos(q2), 0.4 * math.sin(q1) + 0.35 * math.sin(q2)
if math.hypot(x - 0.1, y - 0.6) > 1e-3 or abs(q3 - 0.2) > 1e-3:
    fail(f"the tip ended at ({x:.4f}, {y:.4f}) m, q3 {q3:.4f} rad: expected (0.1, 0.6), 0.2")
# Elbow up: the forearm turns clockwise from the upper arm (controller/include/controller/task_space_goal.hpp).
if not math.sin(q2 - q1) < 0:
    fail(f"elbow down at the end (q1 {q1:.4f}, q2 {q2:.4f} rad): the goal asked for elbow up")
print(f"planner over LCM: tip at ({x:.5f}, {y:.5f}) m, q3 {q3:.5f} rad; {got['plans']} plan_t received of "
      f"{p['plans_published']} published; {p['cold_starts']} cold restarts, {p['guide']['plans']} guide searches")
EOF_PY
echo "planner_send_netns: all checks passed"
