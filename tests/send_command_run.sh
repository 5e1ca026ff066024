#!/usr/bin/env bash
# tools/send_command.py against a running rrr_control, cross-process, inside a
# private network namespace made by tools/netns_run.sh (CTest:
# send_command_netns). Bounded: about 10 s.
#   run 1: a two-waypoint trajectory (accepted, followed to its goal), two bad
#          ones (refused, the loop's reason printed, exit 1), a trajectory cut
#          short by HOLD (q_des frozen mid-motion), STOP (rrr_control exits 0,
#          stop_command), then a command nobody answers (exit 3).
#   run 2: an emergency stop (accepted; rrr_control exits 3 with a zero-torque
#          safe-stop row last in its trace).
# The tool is run as written in the README (tools/send_command.py, its own
# shebang), not through the project's Python.
set -euo pipefail
ROOT="$1"
BUILD="$2"
OUT="$BUILD/tests/send_command_out"
source "$ROOT/tests/send_command_lib.sh"  # PY, SEND, fail, send

# Waits until the loop publishes status (at start-up, then once a second): its
# command subscription exists before its first status message.
wait_ready() {
  for _ in $(seq 1 20); do
    if "$SEND" status --timeout 1 > "$OUT/ready.out" 2>&1; then cat "$OUT/ready.out"; return 0; fi
    kill -0 "$1" 2>/dev/null || fail "rrr_control exited before it answered"
  done
  fail "rrr_control published no status in 20 s"
}

echo "== run 1: trajectory, refused ones, hold, stop"
"$BUILD/bin/rrr_control" --duration 30 --quiet --summary "$OUT/run1_summary.json" --trace "$OUT/run1_trace.csv" \
  > "$OUT/run1.out" 2>&1 & C=$!
wait_ready $C
send traj1 0 trajectory --seq 101 --q 0.1 0.2 0.3 --duration 0.4 --q -0.4 0.6 -1.0 --duration 0.6
sleep 1.5  # the trajectory takes 1.0 s
send bad_limits 1 trajectory --seq 102 --q 0 9.0 0 --duration 1
grep -q "REFUSED: waypoint 0: q\[1\] = 9.000000 rad outside the joint limits" "$OUT/bad_limits.out" ||
  fail "bad_limits: the loop's reason was not printed"
send bad_joints 1 trajectory --seq 103 --q 0 0 --duration 1
grep -q "REFUSED: num_joints 2, but the arm has 3 joints" "$OUT/bad_joints.out" || fail "bad_joints: no reason"
send traj2 0 trajectory --seq 104 --q 0.6 -0.4 1.0 --duration 8
sleep 1.0  # part of the way (each call of the tool also takes about 1 s here)
send hold 0 hold --seq 105
sleep 0.5
send stop 0 stop --seq 106
set +e; wait $C; rc=$?; set -e
[ "$rc" -eq 0 ] || fail "rrr_control exited $rc after STOP, expected 0"
send unanswered 3 estop --seq 107 --timeout 0.5
grep -q "NO ANSWER: no status for command 107" "$OUT/unanswered.out" || fail "unanswered: no message"

echo "== run 2: emergency stop"
"$BUILD/bin/rrr_control" --duration 30 --quiet --summary "$OUT/run2_summary.json" --trace "$OUT/run2_trace.csv" \
  > "$OUT/run2.out" 2>&1 & C=$!
wait_ready $C
send traj3 0 trajectory --seq 201 --q 0.3 0.3 0.3 --duration 2
sleep 0.5
send estop 0 estop --seq 202
set +e; wait $C; rc=$?; set -e
[ "$rc" -eq 3 ] || fail "rrr_control exited $rc after the emergency stop, expected 3"

"$PY" - "$OUT" <<'EOF'
import csv, json, re, sys
out = sys.argv[1]
def fail(msg):
    sys.exit(f"check failed: {msg}")
def tick_of(name):  # the last tick the loop had finished when it accepted the command (printed by the tool)
    m = re.search(r"accepted \(loop at tick (-?\d+)", open(f"{out}/{name}.out").read())
    if not m:
        fail(f"{name}: no 'accepted (loop at tick N' in the tool's output")
    return int(m.group(1))
def applied_tick_of(name):  # the tick that applied it (the tool's second line)
    m = re.search(r"applied at tick (\d+)", open(f"{out}/{name}.out").read())
    if not m:
        fail(f"{name}: no 'applied at tick N' in the tool's output")
    return int(m.group(1))
def trace(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return {int(r["tick"]): r for r in rows}, rows
def qdes(r):
    return [float(r[f"q{i}_des_rad"]) for i in (1, 2, 3)]
def q(r):
    return [float(r[f"q{i}_rad"]) for i in (1, 2, 3)]

s1 = json.load(open(f"{out}/run1_summary.json"))
if s1["stop_reason"] != "stop_command":
    fail(f"run 1 stop reason {s1['stop_reason']}, expected stop_command")
c = s1["commands"]
# Accepted: traj1, traj2, hold, stop; refused: the two bad ones; none malformed.
if (c["accepted"], c["applied"], c["rejected"], c["malformed"]) != (4, 4, 2, 0):
    fail(f"run 1 commands {c}, expected 4 accepted and applied, 2 refused, 0 malformed")
by_tick, rows = trace(f"{out}/run1_trace.csv")
t1, t2, th, ts = (tick_of(n) for n in ("traj1", "traj2", "hold", "stop"))
a1, a2, ah, a_s = (applied_tick_of(n) for n in ("traj1", "traj2", "hold", "stop"))
if not t1 < t2 < th < ts <= s1["ticks"]:
    fail(f"answers out of order: ticks {t1}, {t2}, {th}, {ts}")
# Each is applied after the tick its acceptance names (status_t.tick: the last
# one finished before the command was queued), within 100 ticks (0.1 s; 1 to
# 3 measured, the margin for a loaded machine).
for name, t, a in (("traj1", t1, a1), ("traj2", t2, a2), ("hold", th, ah), ("stop", ts, a_s)):
    if not t < a <= t + 100:
        fail(f"{name}: accepted at tick {t}, applied at tick {a}: expected within (t, t + 100]")
# traj1 lasts 1.0 s = 1000 ticks from its application; by traj2 (sent 1.5 s
# later) the desired position is its last waypoint and the arm is there.
goal1 = [-0.4, 0.6, -1.0]
r = by_tick[t2]
if max(abs(a - b) for a, b in zip(qdes(r), goal1)) > 1e-12 or max(abs(a - b) for a, b in zip(q(r), goal1)) > 1e-2:
    fail(f"tick {t2}: q_des {qdes(r)}, q {q(r)}; expected the first trajectory's goal {goal1}")
# It went through the first waypoint: within 0.05 rad of (0.1, 0.2, 0.3) somewhere in between.
near = min(max(abs(a - b) for a, b in zip(qdes(by_tick[k]), [0.1, 0.2, 0.3])) for k in range(a1, a2))
if near > 0.05:
    fail(f"the desired path never came within 0.05 rad of the first waypoint (closest {near:.3f} rad)")
# HOLD: q_des freezes at the tick that applied it (it holds the measured q
# of that tick) and stays there to the end, mid-way from goal1 to traj2's
# goal. (Before status_t.command_applied told the two answers apart, the
# tool printed whichever came first, and the freeze once fell on the tick it
# printed: 2 in 45 runs under a parallel build or two busy loops.)
goal2 = [0.6, -0.4, 1.0]
held = qdes(by_tick[ts])
k = ts
while k - 1 in by_tick and qdes(by_tick[k - 1]) == held:
    k -= 1
if k != ah:
    fail(f"q_des froze at tick {k}, HOLD applied at tick {ah} (accepted at {th}): expected at the applied tick")
for i in range(3):
    lo, hi = sorted((goal1[i], goal2[i]))
    if not lo + 0.01 < held[i] < hi - 0.01:
        fail(f"held q{i + 1}_des {held[i]:.4f} is not strictly between {goal1[i]} and {goal2[i]}: HOLD did not cut traj2")
print(f"run 1: accepted at ticks {t1} (traj), {t2} (traj), {th} (hold), {ts} (stop), applied at {a1}, {a2}, {ah}, "
      f"{a_s}; goal reached, "
      f"q_des frozen from tick {k} at {[round(x, 4) for x in held]} rad; {c}")

s2 = json.load(open(f"{out}/run2_summary.json"))
if s2["stop_reason"] != "emergency_stop" or s2["final_torque_nm"] != [0.0, 0.0, 0.0]:
    fail(f"run 2: stop {s2['stop_reason']}, final torque {s2['final_torque_nm']}")
_, rows2 = trace(f"{out}/run2_trace.csv")
last = rows2[-1]
te = tick_of("estop")
if last["safe_stop"] != "1" or [float(last[f"tau{i}_nm"]) for i in (1, 2, 3)] != [0.0, 0.0, 0.0]:
    fail(f"run 2: last trace row {last} is not the zero-torque safe-stop row")
# The loop stops at the tick after it sees the flag; the answer's tick lags (see HOLD): within 100 ticks.
if not te <= int(last["tick"]) <= te + 100 or int(last["tick"]) != s2["ticks"]:
    fail(f"run 2: safe stop at tick {last['tick']}, estop answered at {te}, summary ticks {s2['ticks']}")
print(f"run 2: emergency stop answered at tick {te}, zero-torque safe stop at tick {last['tick']}")
EOF
echo "send_command_netns: all checks passed"
