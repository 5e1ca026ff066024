#!/usr/bin/env python3
"""Sends one command to a running rrr_control over LCM (command_t on the
command channel, or the planner's planner_goal_t and obstacles_t), waits for
its answers on the status channel (the status_t messages whose command_seq
is this command's seq and whose answered_channel is the channel it was sent
on) and prints them: the acceptance or refusal on arrival, then, for an
accepted trajectory, hold, stop or planner goal, its application ("applied
at tick N", or "NOT APPLIED: reason").

  send_command.py trajectory --q Q1 Q2 Q3 --duration D [--q ... --duration ...]
  send_command.py hold | stop | estop
  send_command.py goal --q Q1 Q2 Q3            (planner.enabled: a joint goal, rad)
  send_command.py goal --tip X Y [--roll R] [--elbow up|down]   (the RRR: the tip, m)
  send_command.py goal --pose X Y Z ROLL PITCH YAW              (a chain arm: the tool, m and rad)
  send_command.py obstacles [--sphere X Y Z R [--velocity VX VY VZ]] ...   (none: no spheres)
  send_command.py status       (sends nothing: prints the next status message)
  common options: [--lcm-url URL] [--timeout 2] [--seq N]
                  [--command-channel RRR_COMMAND] [--status-channel RRR_STATUS]
                  [--planner-goal-channel RRR_PLANNER_GOAL] [--obstacles-channel RRR_OBSTACLES]

trajectory: one joint-space waypoint per --q (joint goals, rad, one value per
joint: 3 for the RRR, 6 for the PUMA 560), each reached in the --duration (s)
given in the same order, from the arm's current position. hold: hold the
current measured position. stop: end the run normally. estop: emergency stop
(zero torque; rrr_control exits 3). goal: the planner's new goal, which
gives it the arm (also after a trajectory or hold took it); the tip and
pose goals are solved by rrr_control's own IK, the pose's the solution
nearest the planner's goal before. obstacles: the planner's spheres (centre
m, radius m, velocity m/s in {0}; as many as its slots, 3 unless
configured), replacing the set; answered once. status: wait for the loop's next status
message (published once a second and at every mode change) and print it.

The URL is --lcm-url, else LCM_DEFAULT_URL (as rrr_control's); without either
the tool refuses, since rrr_control has LCM off then. On a shared host run it
inside the same namespace as rrr_control (tools/netns_run.sh).

Exit code: 0 accepted (status: a status message came), 1 refused or not
applied (the loop's reason is printed), 3 no answer within --timeout (to the
command, or to its application), 2 bad arguments."""
import argparse
import os
import sys
import time

from rrr_tools import common

try:
    import lcm
except ImportError:
    # Run as tools/send_command.py, the shebang may pick a Python without the
    # project's packages: re-run under the project's virtualenv once.
    VENV_PY = os.path.join(common.ROOT, ".venv", "bin", "python")
    if os.path.exists(VENV_PY) and not os.environ.get("RRR_SEND_COMMAND_REEXEC"):
        os.environ["RRR_SEND_COMMAND_REEXEC"] = "1"
        os.execv(VENV_PY, [VENV_PY, os.path.abspath(__file__), *sys.argv[1:]])
    sys.exit("error: the lcm Python package is missing (run ./tools/install_deps.sh, or use .venv/bin/python)")

EXIT_ACCEPTED, EXIT_REFUSED, EXIT_USAGE, EXIT_NO_ANSWER = 0, 1, 2, 3


def build_command(rrr_msgs, kind, seq, q=(), durations=()):
    """The command_t the loop decodes (controller/lcm_bridge/src/command_decoder.cpp):
    num_waypoints rows of num_joints goals (rad) and a duration (s) per row;
    no waypoints for the other kinds."""
    C = rrr_msgs.command_t
    c = C()
    c.utime = int(time.time() * 1e6)
    c.seq = seq
    c.kind = {"trajectory": C.TRAJECTORY, "hold": C.HOLD, "stop": C.STOP, "estop": C.EMERGENCY_STOP}[kind]
    c.num_waypoints = len(q)
    c.num_joints = len(q[0]) if q else 0
    c.q = [list(map(float, row)) for row in q]
    c.duration = [float(d) for d in durations]
    return c


def build_goal(rrr_msgs, seq, q=None, tip=None, roll=0.0, elbow="up", pose=None):
    """The planner_goal_t rrr_control decodes (controller/lcm_bridge/src/planner_input_decoder.cpp):
    JOINT with num_joints goals (rad), TIP (the RRR: x, y m in its plane,
    q3 = roll rad, the elbow) or POSE (x, y, z m, roll, pitch, yaw rad)."""
    G = rrr_msgs.planner_goal_t
    g = G()
    g.utime = int(time.time() * 1e6)
    g.seq = seq
    g.position, g.rpy = [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]
    if q is not None:
        g.kind, g.num_joints, g.q = G.JOINT, len(q), [float(x) for x in q]
    elif tip is not None:
        g.kind, g.position, g.tool_roll, g.elbow_up = G.TIP, [float(tip[0]), float(tip[1]), 0.0], float(roll), \
            elbow == "up"
    else:
        g.kind, g.position, g.rpy = G.POSE, [float(x) for x in pose[:3]], [float(x) for x in pose[3:]]
    return g


def build_obstacles(rrr_msgs, seq, spheres, velocities):
    """The obstacles_t: each sphere (x, y, z, r: m) with its velocity (m/s; 0 if not given)."""
    o = rrr_msgs.obstacles_t()
    o.utime = int(time.time() * 1e6)
    o.seq = seq
    o.num_obstacles = len(spheres)
    o.center = [[float(x) for x in s[:3]] for s in spheres]
    o.radius = [float(s[3]) for s in spheres]
    o.velocity = [[float(x) for x in v] for v in velocities]
    return o


def describe(s):
    """One human-readable line for a status_t answering a command: its
    acceptance (at the loop's last finished tick), its application (at the
    tick that applied it), or a refusal with the loop's reason."""
    mode = common.mode_name(s)
    if s.command_applied:
        return f"command {s.command_seq}: applied at tick {s.tick} (mode {mode})"
    head = f"command {s.command_seq}: " + ("accepted" if s.command_accepted else f"REFUSED: {s.reason}")
    tail = f" (loop at tick {s.tick}, mode {mode}"
    if s.fault:
        tail += f", fault: {s.fault}"
    return head + tail + f"; totals: {s.commands_accepted} accepted, {s.commands_rejected} refused)"


def describe_status(s):
    """One line for any status_t (the loop's state, whatever it answers)."""
    mode = common.mode_name(s)
    return (f"status: tick {s.tick}, mode {mode}" + (f", fault: {s.fault}" if s.fault else "")
            + f"; commands: {s.commands_accepted} accepted, {s.commands_rejected} refused, "
            f"{s.malformed_messages} malformed, {s.commands_not_applied} not applied")


def send(lc, rrr_msgs, command, command_channel, status_channel, timeout_s, wait_applied=False):
    # command_channel: the channel it is published on (its answers name it).
    """Publishes command and returns the status_t answering it on arrival (or
    None after timeout_s), and with wait_applied the one answering its
    application (or None after timeout_s): (arrival, application). The two
    may come in either order. Subscribed before publishing, so no answer can
    be missed. command None: publishes nothing; (the next status_t, None)."""
    first, applied = [], []

    def on_status(_channel, data):
        try:
            s = rrr_msgs.status_t.decode(data)
        except Exception:  # not a status_t: not our answer
            return
        if command is None:
            if not first:
                first.append(s)
        elif s.command_seq == command.seq and s.answered_channel == command_channel:
            # The application answer: applied, or refused after an acceptance ("not applied: ...").
            if s.command_applied or (first and first[0].command_accepted and not s.command_accepted):
                applied.append(s)
            elif not first:
                first.append(s)

    def done():
        if not first:
            return False
        return not (wait_applied and first[0].command_accepted) or bool(applied)

    sub = lc.subscribe(status_channel, on_status)
    try:
        if command is not None:
            lc.publish(command_channel, command.encode())
        deadline = time.monotonic() + timeout_s
        while not done():
            left = deadline - time.monotonic()
            if left <= 0:
                break
            lc.handle_timeout(max(1, int(left * 1000)))
        return (first[0] if first else None), (applied[0] if applied else None)
    finally:
        lc.unsubscribe(sub)


def common_options(suppress):
    """The options every kind takes, before or after the kind's name (after
    it, a default would override one given before it: hence SUPPRESS)."""
    p = argparse.ArgumentParser(add_help=False)

    def d(value):
        return argparse.SUPPRESS if suppress else value

    p.add_argument("--lcm-url", default=d(None), help="LCM URL (default: LCM_DEFAULT_URL)")
    p.add_argument("--timeout", type=float, default=d(2.0), help="seconds to wait for the answer (default 2)")
    p.add_argument("--seq", type=int, default=d(None),
                   help="the command's sequence number (default: from the clock, unique per call)")
    p.add_argument("--command-channel", default=d("RRR_COMMAND"), help="the config's lcm.command_channel")
    p.add_argument("--status-channel", default=d("RRR_STATUS"), help="the config's lcm.status_channel")
    p.add_argument("--planner-goal-channel", default=d("RRR_PLANNER_GOAL"),
                   help="the config's lcm.planner_goal_channel")
    p.add_argument("--obstacles-channel", default=d("RRR_OBSTACLES"), help="the config's lcm.obstacles_channel")
    p.add_argument("--types-path", default=d(None), help="the generated LCM types (default: build/lcm_gen)")
    return p


def parse(argv):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter,
                                 parents=[common_options(False)])
    opts = common_options(True)
    sub = ap.add_subparsers(dest="kind", required=True,
                            metavar="{trajectory,hold,stop,estop,goal,obstacles,status}")
    t = sub.add_parser("trajectory", parents=[opts], help="joint-space waypoints from the current position")
    t.add_argument("--q", type=float, nargs="+", action="append", required=True, metavar="RAD",
                   help="a waypoint's joint goals (rad), one per joint; repeat for more waypoints")
    t.add_argument("--duration", type=float, action="append", required=True, metavar="S",
                   help="time to reach the matching waypoint from the previous one (s); one per --q")
    sub.add_parser("hold", parents=[opts], help="hold the current measured position")
    sub.add_parser("stop", parents=[opts], help="end the run normally")
    sub.add_parser("estop", parents=[opts], help="emergency stop: zero torque, rrr_control exits 3")
    g = sub.add_parser("goal", parents=[opts], help="the planner's new goal (planner_goal_t)")
    which = g.add_mutually_exclusive_group(required=True)
    which.add_argument("--q", type=float, nargs="+", metavar="RAD", help="joint goal, rad, one per joint")
    which.add_argument("--tip", type=float, nargs=2, metavar=("X", "Y"), help="the RRR's tip in its plane, m")
    which.add_argument("--pose", type=float, nargs=6, metavar=("X", "Y", "Z", "ROLL", "PITCH", "YAW"),
                       help="a chain arm's tool pose in {0}: m, and rad (R = Rz(yaw) Ry(pitch) Rx(roll))")
    g.add_argument("--roll", type=float, default=0.0, help="--tip: the tool roll q3, rad (default 0)")
    g.add_argument("--elbow", choices=["up", "down"], default="up", help="--tip: the elbow (default up)")
    o = sub.add_parser("obstacles", parents=[opts], help="the planner's spheres (obstacles_t), replacing the set")
    o.add_argument("--sphere", type=float, nargs=4, action="append", default=[], metavar=("X", "Y", "Z", "R"),
                   help="a sphere: centre m in {0}, radius m; repeat for more (none: no spheres)")
    o.add_argument("--velocity", type=float, nargs=3, action="append", default=None, metavar=("VX", "VY", "VZ"),
                   help="the velocity of each --sphere in order, m/s (all or none; default at rest)")
    sub.add_parser("status", parents=[opts], help="send nothing; print the loop's next status message")
    a = ap.parse_args(argv)
    if a.kind == "obstacles":
        if a.velocity is not None and len(a.velocity) != len(a.sphere):
            ap.error(f"obstacles: {len(a.sphere)} --sphere but {len(a.velocity)} --velocity (one per sphere, or none)")
        if a.velocity is None:
            a.velocity = [[0.0, 0.0, 0.0]] * len(a.sphere)
    if a.kind == "trajectory":
        if len(a.duration) != len(a.q):
            ap.error(f"trajectory: {len(a.q)} --q waypoints but {len(a.duration)} --duration values (one per --q)")
        if len({len(row) for row in a.q}) != 1:
            ap.error(f"trajectory: waypoints of different joint counts {[len(row) for row in a.q]}")
    if not a.timeout > 0:
        ap.error(f"--timeout must be > 0 s (got {a.timeout})")
    return a


def main(argv=None):
    a = parse(argv)
    url = a.lcm_url or os.environ.get("LCM_DEFAULT_URL")
    if not url:
        print("error: no LCM URL: pass --lcm-url or set LCM_DEFAULT_URL, as for rrr_control "
              "(use tools/netns_run.sh on a shared host)", file=sys.stderr)
        return EXIT_USAGE
    rrr_msgs = common.import_types(a.types_path)
    lc = lcm.LCM(url)
    if a.kind == "status":
        s, _ = send(lc, rrr_msgs, None, a.command_channel, a.status_channel, a.timeout)
        if s is None:
            print(f"NO ANSWER: no status message on {a.status_channel} within {a.timeout:g} s "
                  "(is rrr_control running, with LCM on, on this URL?)", file=sys.stderr)
            return EXIT_NO_ANSWER
        print(describe_status(s))
        return EXIT_ACCEPTED
    # Unique per call unless given: the answer is matched by seq and channel.
    seq = a.seq if a.seq is not None else time.time_ns() // 1000
    if a.kind == "goal":
        command, channel = build_goal(rrr_msgs, seq, a.q, a.tip, a.roll, a.elbow, a.pose), a.planner_goal_channel
        what = f"q {a.q} rad" if a.q else f"tip {a.tip} m, roll {a.roll} rad, elbow {a.elbow}" if a.tip else \
            f"pose {a.pose} (m, rad)"
        print(f"sending planner goal (seq {seq}) on {channel}: {what}")
    elif a.kind == "obstacles":
        command, channel = build_obstacles(rrr_msgs, seq, a.sphere, a.velocity), a.obstacles_channel
        print(f"sending {len(a.sphere)} obstacle(s) (seq {seq}) on {channel}: spheres {a.sphere} (m), "
              f"velocities {a.velocity} (m/s)")
    else:
        q, d = (a.q, a.duration) if a.kind == "trajectory" else ((), ())
        command, channel = build_command(rrr_msgs, a.kind, seq, q, d), a.command_channel
        print(f"sending {a.kind} (seq {seq}) on {channel}"
              + (f": {len(q)} waypoint(s), q {q} rad, durations {d} s" if q else ""))
    # An emergency stop and obstacles are answered once (the loop's mode then
    # says an emergency stop took effect; the planner takes spheres at its next solve).
    s, applied = send(lc, rrr_msgs, command, channel, a.status_channel, a.timeout,
                      wait_applied=a.kind not in ("estop", "obstacles"))
    if s is None:
        print(f"NO ANSWER: no status for command {seq} on {a.status_channel} within {a.timeout:g} s "
              "(is rrr_control running, with LCM on, on this URL?)", file=sys.stderr)
        return EXIT_NO_ANSWER
    print(describe(s))
    if not s.command_accepted:
        return EXIT_REFUSED
    if a.kind in ("estop", "obstacles"):
        return EXIT_ACCEPTED
    if applied is None:
        print(f"NO ANSWER: command {seq} was accepted, but no answer to its application came within "
              f"{a.timeout:g} s", file=sys.stderr)
        return EXIT_NO_ANSWER
    if not applied.command_accepted:
        print(f"command {seq}: NOT APPLIED: {applied.reason} (loop at tick {applied.tick})")
        return EXIT_REFUSED
    print(describe(applied))
    return EXIT_ACCEPTED


if __name__ == "__main__":
    sys.exit(main())
