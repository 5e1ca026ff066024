#!/usr/bin/env python3
"""Sends one command to a running rrr_control over LCM (command_t on the
command channel), waits for its answers on the status channel (the status_t
messages whose command_seq is this command's seq) and prints them: the
acceptance or refusal on arrival, then, for an accepted trajectory, hold or
stop, its application ("applied at tick N", or "NOT APPLIED: reason").

  send_command.py trajectory --q Q1 Q2 Q3 --duration D [--q ... --duration ...]
  send_command.py hold | stop | estop
  send_command.py status       (sends nothing: prints the next status message)
  common options: [--lcm-url URL] [--timeout 2] [--seq N]
                  [--command-channel RRR_COMMAND] [--status-channel RRR_STATUS]

trajectory: one joint-space waypoint per --q (joint goals, rad, one value per
joint: 3 for the RRR, 6 for the PUMA 560), each reached in the --duration (s)
given in the same order, from the arm's current position. hold: hold the
current measured position. stop: end the run normally. estop: emergency stop
(zero torque; rrr_control exits 3). status: wait for the loop's next status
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
        elif s.command_seq == command.seq:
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
    p.add_argument("--types-path", default=d(None), help="the generated LCM types (default: build/lcm_gen)")
    return p


def parse(argv):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter,
                                 parents=[common_options(False)])
    opts = common_options(True)
    sub = ap.add_subparsers(dest="kind", required=True, metavar="{trajectory,hold,stop,estop,status}")
    t = sub.add_parser("trajectory", parents=[opts], help="joint-space waypoints from the current position")
    t.add_argument("--q", type=float, nargs="+", action="append", required=True, metavar="RAD",
                   help="a waypoint's joint goals (rad), one per joint; repeat for more waypoints")
    t.add_argument("--duration", type=float, action="append", required=True, metavar="S",
                   help="time to reach the matching waypoint from the previous one (s); one per --q")
    sub.add_parser("hold", parents=[opts], help="hold the current measured position")
    sub.add_parser("stop", parents=[opts], help="end the run normally")
    sub.add_parser("estop", parents=[opts], help="emergency stop: zero torque, rrr_control exits 3")
    sub.add_parser("status", parents=[opts], help="send nothing; print the loop's next status message")
    a = ap.parse_args(argv)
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
    # Unique per call unless given: the answer is matched by seq alone.
    seq = a.seq if a.seq is not None else time.time_ns() // 1000
    q, d = (a.q, a.duration) if a.kind == "trajectory" else ((), ())
    command = build_command(rrr_msgs, a.kind, seq, q, d)
    print(f"sending {a.kind} (seq {seq}) on {a.command_channel}"
          + (f": {len(q)} waypoint(s), q {q} rad, durations {d} s" if q else ""))
    # An emergency stop is answered once (the loop's mode then says it took effect).
    s, applied = send(lc, rrr_msgs, command, a.command_channel, a.status_channel, a.timeout,
                      wait_applied=a.kind != "estop")
    if s is None:
        print(f"NO ANSWER: no status for command {seq} on {a.status_channel} within {a.timeout:g} s "
              "(is rrr_control running, with LCM on, on this URL?)", file=sys.stderr)
        return EXIT_NO_ANSWER
    print(describe(s))
    if not s.command_accepted:
        return EXIT_REFUSED
    if a.kind == "estop":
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
