"""The cross-process robot link test's two helpers (tests/robot_link_run.sh).

  robot_link_check.py bad-commands OUT.json
      A third party on the robot's command channel: reads the robot's current
      seq from its states, then sends one of each bad command (wrong joint
      count, NaN, over the torque limit, a stale seq, a seq never published,
      garbage bytes), 30 ms apart. Writes when it started and ended (us,
      CLOCK_REALTIME) and what it sent.

  robot_link_check.py states LOG.lcmlog OUT.json
      The robot's states as logged (robot_state_t on RRR_ROBOT_STATE): seq,
      utime, mode, reason, q, qd and the counters, in log order, as JSON.
"""
import json
import math
import os
import random
import sys
import time

sys.path.insert(0, os.path.join(os.environ["ROOT_DIR"], "tools"))
from rrr_tools import common

rrr_msgs = common.import_types()
import lcm

STATE, COMMAND = "RRR_ROBOT_STATE", "RRR_ROBOT_COMMAND"
COUNTERS = ["accepted", "late", "missed", "malformed", "wrong_joints", "not_finite", "over_limit", "unknown_seq",
            "duplicate", "out_of_order", "stale", "unknown_kind", "while_braking", "resets", "resets_refused",
            "timeouts", "late_trips", "faults"]


def bad_commands(out_path):
    lc = lcm.LCM()
    seen = []
    lc.subscribe(STATE, lambda ch, data: seen.append(rrr_msgs.robot_state_t.decode(data)))
    end = time.time() + 2.0
    while not seen and time.time() < end:
        lc.handle_timeout(50)
    if not seen:
        sys.exit("check failed: the third party saw no robot_state_t")
    start_us = int(time.time() * 1e6)

    def command(answers, tau, joints=None):
        c = rrr_msgs.robot_command_t()
        c.utime, c.answers_seq, c.kind = int(time.time() * 1e6), answers, rrr_msgs.robot_command_t.TORQUE
        c.num_joints = len(tau) if joints is None else joints
        c.tau = list(tau)
        return c.encode()

    sent = []
    for name in ["wrong_joints", "not_finite", "over_limit", "stale", "unknown_seq", "malformed"]:
        lc.handle_timeout(5)
        now = seen[-1].seq
        if name == "wrong_joints":
            data = command(now, [0.0, 0.0])
        elif name == "not_finite":
            data = command(now, [math.nan, 0.0, 0.0])
        elif name == "over_limit":
            data = command(now, [1000.0, 0.0, 0.0])  # the RRR's limit is 20 N m
        elif name == "stale":
            data = command(now - 500, [0.0, 0.0, 0.0])  # 500 ticks old: past any timeout
        elif name == "unknown_seq":
            data = command(now + 1000000, [0.0, 0.0, 0.0])  # not published yet
        else:
            data = bytes(random.Random(267).getrandbits(8) for _ in range(40))  # garbage
        lc.publish(COMMAND, data)
        sent.append({"kind": name, "robot_seq": now})
        time.sleep(0.03)
    end_us = int(time.time() * 1e6)
    with open(out_path, "w") as f:
        json.dump({"start_us": start_us, "end_us": end_us, "sent": sent}, f)


def states(log_path, out_path):
    rows = []
    for e in lcm.EventLog(log_path, "r"):
        if e.channel != STATE:
            continue
        m = rrr_msgs.robot_state_t.decode(e.data)
        row = {"seq": m.seq, "utime": m.utime, "mode": m.mode, "reason": m.reason, "q": list(m.q), "qd": list(m.qd),
               "tau": list(m.tau), "command_seq": m.command_seq, "command_age_us": m.command_age_us}
        row.update({k: getattr(m, k) for k in COUNTERS})
        rows.append(row)
    with open(out_path, "w") as f:
        json.dump(rows, f)


if __name__ == "__main__":
    if len(sys.argv) == 3 and sys.argv[1] == "bad-commands":
        bad_commands(sys.argv[2])
    elif len(sys.argv) == 4 and sys.argv[1] == "states":
        states(sys.argv[2], sys.argv[3])
    else:
        sys.exit(__doc__)
