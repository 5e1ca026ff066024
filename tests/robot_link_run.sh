#!/usr/bin/env bash
# The robot on the other side of a wire, tested the way it fails: run by
# `tools/netns_run.sh --two-hosts` (CTest: robot_link_two_hosts), the robot
# (rrr_robot) on host A, the controller (rrr_control --arm lcm) on host B,
# across the veth pair. Bounded: about 20 s.
#   1. controller 1 answers the robot's states (the default trajectory);
#   2. a third party on B sends one of each bad command: each is counted by
#      the robot under its own name, exactly once, and the robot stays on time;
#   3. kill -9 of controller 1 in mid-motion: the robot brakes within its
#      command timeout (10 ms here) (measured from the kill to the first braking state),
#      comes to rest, and nothing leaves its limits;
#   4. controller 2, started against the braking robot, resumes only after
#      a RESET and completes;
#   5. kill -9 of the robot: controller 3 stops with the reason ("no
#      robot_state_t within 50 ms", arm.state_timeout_ms here) and exit code 3,
#      its process ending within a bound of the kill.
set -euo pipefail
ROOT="$1"
BUILD="$2"
OUT="$BUILD/tests/robot_link_out"
source "$ROOT/tools/lcm_env.sh"  # PY, LOGGER
rm -rf "$OUT" && mkdir -p "$OUT"
export RRR_LCM_TYPES="$BUILD/lcm_gen" ROOT_DIR="$ROOT"
: "${RRR_NS_A:?run through tools/netns_run.sh --two-hosts}" "${RRR_NS_B:?}"
URL='udpm://239.255.76.67:7667?ttl=1&recv_buf_size=4194304'
ns_of() { [ "$1" = A ] && echo "$RRR_NS_A" || echo "$RRR_NS_B"; }
on() { ip netns exec "$(ns_of "$1")" env LCM_DEFAULT_URL="$URL" "${@:2}"; }
bg() { ip netns exec "$(ns_of "$1")" env LCM_DEFAULT_URL="$URL" "${@:2}" & BG=$!; }
now_us() { date +%s%6N; }  # CLOCK_REALTIME, the clock of robot_state_t.utime (one kernel for both hosts)
CHECK="$ROOT/tests/robot_link_check.py"
# The shipped configuration with the robot's command timeout at 10 ms (3
# shipped) and the controller's state timeout at 50 ms (10 shipped). On this
# 2-core VM, with both processes, the logger and Python running, a link
# thread stalled past 3 ms once in 11 runs (the robot braked under a live
# controller), and past 10 ms once with a build beside it. The shipped
# timeouts are tested in test_robot_servo, test_robot_node and
# test_lcm_arm; here the failures are the kills, not the machine.
CFG="$OUT/link.json"
sed -e 's/"command_timeout_ms": 3,/"command_timeout_ms": 10,/' -e 's/"state_timeout_ms": 10,/"state_timeout_ms": 50,/' \
  "$ROOT/controller/rrr_control/config/default.json" > "$CFG"
grep -q '"command_timeout_ms": 10,' "$CFG" && grep -q '"state_timeout_ms": 50,' "$CFG" ||
  { echo "check failed: servo.command_timeout_ms or arm.state_timeout_ms not found in default.json"; exit 1; }
ROBOT="$BUILD/bin/rrr_robot --config $CFG"
CONTROL="$BUILD/bin/rrr_control --config $CFG"

echo "== 1. robot on A (10 s, its states logged on A), controller 1 on B"
bg A $LOGGER --quiet -c RRR_ROBOT_STATE "$OUT/robot1.lcmlog"; L=$BG
bg A $ROBOT --duration 10 --quiet --summary "$OUT/robot1.json"; R=$BG
sleep 0.5
bg B $CONTROL --arm lcm --duration 20 --quiet --summary "$OUT/c1.json"; C=$BG
sleep 1.0
echo "== 2. bad commands from a third party on B"
on B "$PY" "$CHECK" bad-commands "$OUT/bad.json"
sleep 0.5
echo "== 3. kill -9 of controller 1 in mid-motion"
KILL_C=$(now_us)
kill -9 "$C"
wait "$C" || true
sleep 1.5  # under the damped hold
echo "== 4. controller 2 against the braking robot"
rc=0
on B $CONTROL --arm lcm --duration 2 --quiet --summary "$OUT/c2.json" > "$OUT/c2.out" 2>&1 || rc=$?
[ "$rc" -eq 0 ] || { cat "$OUT/c2.out"; echo "check failed: controller 2 exited $rc, expected 0"; exit 1; }
wait "$R"
sleep 0.2; kill -TERM "$L"; wait "$L" || true
echo "== 5. kill -9 of the robot under controller 3"
bg A $ROBOT --duration 30 --quiet; R=$BG
sleep 0.5
bg B $CONTROL --arm lcm --duration 20 --quiet --summary "$OUT/c3.json"; C=$BG
sleep 1.5
KILL_R=$(now_us)
kill -9 "$R"
rc=0
wait "$C" || rc=$?
END_C=$(now_us)
wait "$R" || true
[ "$rc" -eq 3 ] || { echo "check failed: controller 3 exited $rc after the robot was killed, expected 3"; exit 1; }

on A "$PY" "$CHECK" states "$OUT/robot1.lcmlog" "$OUT/states1.json"
"$PY" - "$OUT" "$KILL_C" "$KILL_R" "$END_C" <<'PY'
import json, os, sys
out, kill_c, kill_r, end_c = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4])
load = lambda name: json.load(open(os.path.join(out, name)))
states, robot, bad = load("states1.json"), load("robot1.json"), load("bad.json")
c2, c3 = load("c2.json"), load("c3.json")
fail = []
OK, BRAKING = 0, 1

# 2. Each bad command counted once, under its own name: the counters of the
# last state before the third party started and the first after it ended
# (+ 20 ms), while controller 1 was answering every state on time.
before = [s for s in states if s["utime"] < bad["start_us"]][-1]
after = [s for s in states if s["utime"] > bad["end_us"] + 20000][0]
for name in ["wrong_joints", "not_finite", "over_limit", "stale", "unknown_seq", "malformed"]:
    d = after[name] - before[name]
    print(f"  bad command {name}: counted {d}")
    if d != 1:
        fail.append(f"{name}: the robot counted {d}, sent 1")
others = {k: after[k] - before[k] for k in ["duplicate", "out_of_order", "unknown_kind", "timeouts", "late_trips", "faults"]}
if any(others.values()):
    fail.append(f"other counters moved during the bad commands: {others}")
if before["mode"] != OK or after["mode"] != OK:
    fail.append("the robot was not OK around the bad commands")
# Stayed on time while they came: each state's wake-up against the robot's
# grid (utime - seq T, its minimum over the log being the grid's origin plus
# the best wake-up) is late by less than one period. The robot's overruns
# over the whole run are printed, not bounded: the tests of timing are the
# benchmarks' (one overrun in 10 s was seen here while python started).
grid = min(s["utime"] - 1000 * s["seq"] for s in states)
window = [s for s in states if before["seq"] <= s["seq"] <= after["seq"]]
lateness = max(s["utime"] - 1000 * s["seq"] - grid for s in window)
print(f"  during the bad commands: {len(window)} states, latest wake-up {lateness} us behind the grid; "
      f"robot overruns over the run {robot['overruns']}, wake latency p99 {robot['wake_latency_us']['p99']} us")
if lateness >= 1000:
    fail.append(f"the robot woke {lateness} us late while the bad commands came (bound: one period)")

# 3. The kill of controller 1: first braking state after it.
first_brake = next((s for s in states if s["utime"] >= kill_c and s["mode"] != OK), None)
if first_brake is None:
    fail.append("the robot never braked after controller 1 was killed")
else:
    delay_ms = (first_brake["utime"] - kill_c) / 1e3
    print(f"  kill -9 of controller 1 to the first braking state: {delay_ms:.2f} ms (seq {first_brake['seq']}, "
          f"'{first_brake['reason']}')")
    # The controller was alive and answering until the kill: the last state
    # before it is OK with a command answering one of the 10 states before it.
    last_ok = [s for s in states if s["utime"] < kill_c][-1]
    if last_ok["mode"] != OK or not 1 <= last_ok["seq"] - last_ok["command_seq"] <= 10:
        fail.append(f"before the kill the robot was not under control: {last_ok['mode']}, command for "
                    f"{last_ok['command_seq']} at seq {last_ok['seq']}")
    # Bounds: the 10 ms command timeout less the tick the last command covers
    # (>= 9 ms), and at most that timeout plus one tick plus 2 ms for kill()
    # itself and the log's clock (the robot's utime is its wake-up): 13 ms.
    # (With the shipped 3 ms: 3.2 to 4.4 ms measured in 8 runs.)
    if not (9.0 <= delay_ms <= 13.0):
        fail.append(f"braking {delay_ms:.2f} ms after the kill, bounds [9, 13] ms")
    if "no valid command" not in first_brake["reason"]:
        fail.append(f"braking for '{first_brake['reason']}', expected the command timeout")
    # At rest before controller 2 took over: the last braking state's rates.
    held = [s for s in states if s["seq"] >= first_brake["seq"] and s["mode"] != OK]
    run = []
    for s in held:
        if run and s["seq"] != run[-1]["seq"] + 1 and s["seq"] - run[-1]["seq"] > 50:
            break
        run.append(s)
    rest = max(abs(v) for v in run[-1]["qd"])
    print(f"  after {len(run)} braking ticks: max |qd| = {rest:.2e} rad/s")
    if rest > 1e-3:
        fail.append(f"the arm not at rest under the damped hold: |qd| {rest:.2e} rad/s")
if max(s["faults"] for s in states) != 0:
    fail.append("the robot entered FAULT (a limit was left)")

# 4. Controller 2 resumed after a RESET.
if c2["link"]["resets_sent"] < 1 or c2["stop_reason"] != "completed":
    fail.append(f"controller 2: resets {c2['link']['resets_sent']}, stop {c2['stop_reason']}")
print(f"  controller 2: {c2['link']['resets_sent']} RESETs, {c2['link']['answered']} states answered, "
      f"latency p99 {c2['link']['latency_us']['p99']} us")

# 5. The kill of the robot: controller 3's reason, and how soon it ended.
exit_ms = (end_c - kill_r) / 1e3
print(f"  kill -9 of the robot to controller 3's exit: {exit_ms:.1f} ms; '{c3['fault']}'")
# The loop stops arm.state_timeout_ms (50 ms here) after the last state, and
# the process ends (threads joined, summary written): 68-123 ms measured in
# 10 runs (67-76 ms with the shipped 10 ms timeout); bound 300 ms.
if exit_ms > 300:
    fail.append(f"controller 3 exited {exit_ms:.1f} ms after the robot's kill, bound 300 ms")
if c3["stop_reason"] != "arm_lost" or "no robot_state_t within 50 ms" not in c3["fault"]:
    fail.append(f"controller 3: stop {c3['stop_reason']}, '{c3['fault']}'")
if fail:
    sys.exit("check failed: " + "; ".join(fail))
PY
echo "robot_link_two_hosts: all checks passed"
