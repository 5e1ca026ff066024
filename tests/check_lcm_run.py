#!/usr/bin/env python3
"""Checks for the cross-process LCM test (tests/lcm_netns_run.sh).

  check_lcm_run.py telemetry LOG CSV_DIR CSV_STDERR PLOT_DIR SUMMARY
  check_lcm_run.py send
  check_lcm_run.py commands LOG SUMMARY
  check_lcm_run.py live LIVE_DIR LIVE_STDOUT SUMMARY
  check_lcm_run.py tools CSV_DIR CSV_STDERR PLOT_STDERR
  check_lcm_run.py puma LOG CSV_DIR PLOT_DIR SUMMARY
Exits non-zero with a message on the first failed check."""
import csv
import math
import os
import struct
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tools"))
from rrr_tools import common

rrr_msgs = common.import_types()
import itertools

import lcm


def fail(msg):
    sys.exit(f"check failed: {msg}")


def read(log):
    dec = common.decoders(rrr_msgs)
    out = {}
    for e in lcm.EventLog(log, "r"):
        kind = dec.get(e.data[:8])
        if kind:
            try:
                out.setdefault(e.channel, []).append(kind[1](e.data))
            except Exception:  # the malformed commands this test sends on purpose
                out.setdefault(e.channel + ":undecodable", []).append(e.data)
    return out


def png_size(path):
    with open(path, "rb") as f:
        head = f.read(24)
    if head[:8] != b"\x89PNG\r\n\x1a\n":
        fail(f"{path} is not a PNG")
    return struct.unpack(">II", head[16:24])


LOSS_BOUND = 0.05  # fraction of a channel's messages a receiver may lose (see check_received)


def check_received(what, got, published, ticks):
    """Exact accounting of one channel of a run with a message per tick:
    received + lost == published, the lost ones being the ticks absent from
    0 .. ticks - 1 (ticks are the sequence numbers). Returns the lost ticks."""
    if got != sorted(got) or len(set(got)) != len(got):
        fail(f"{what}: ticks in the log are out of order or repeated")
    if got and (got[0] < 0 or got[-1] >= ticks):
        fail(f"{what}: ticks {got[0]}..{got[-1]} outside the run's 0..{ticks - 1}")
    missing = sorted(set(range(ticks)) - set(got))
    if len(got) + len(missing) != published:
        fail(f"{what}: {len(got)} received + {len(missing)} lost != {published} published")
    if len(got) < 2:
        fail(f"{what}: {len(got)} messages received, nothing to check")
    # Losses come in bursts of a stalled logger: the worst measured here was 63
    # of 5000 (1.3 %); 5 % is that with a 4x margin. More is not a stall.
    if len(missing) > LOSS_BOUND * ticks:
        fail(f"{what}: {len(missing)} of {ticks} lost, more than {LOSS_BOUND:.0%} (a stall loses a burst, not this)")
    return missing


def telemetry(log, csv_dir, csv_err, plot_dir, summary_path):
    summary = common.read_json(summary_path)
    ticks = summary["ticks"]
    msgs = read(log)
    states = msgs.get("RRR_STATE", [])
    print(f"log: {len(states)} state messages for {ticks} ticks")
    if ticks != 5000:
        fail(f"run had {ticks} ticks, expected 5000")
    # The sender's side must be complete: every tick handed to LCM, none
    # dropped from the loop's ring, no failed publish.
    for key, want in (("telemetry_published", ticks), ("telemetry_dropped", 0), ("telemetry_publish_failures", 0)):
        if summary[key] != want:
            fail(f"summary {key} = {summary[key]}, expected {want}")
    # The receiver's side is UDP multicast into lcm-logger, whose LCM
    # subscription queue holds 30 messages (LCM's default; the logger has no
    # option for it): a stall of the logger of 15 ms at 2,000 messages/s (state
    # and timing) drops the rest inside LCM, where the kernel's RcvbufErrors
    # does not see it (0 here with 47 lost). Every loss is counted, exactly
    # (the ticks are the sequence numbers), and bounded by LOSS_BOUND.
    missing = check_received("state", [m.tick for m in states], summary["telemetry_published"], ticks)
    if missing:
        print(f"transport lost {len(missing)} of {ticks} state messages (first {missing[:5]})")
        report = common.read_text(csv_err)
        want = f"RRR_STATE: {len(missing)} ticks missing"
        if want not in report or f"first missing tick {missing[0]})" not in report:
            fail(f"the CSV converter did not report the gap ({want!r}); it said: {report!r}")
        print(f"the CSV converter reported it: {report.strip()}")
    elif common.read_text(csv_err).strip():
        fail(f"the CSV converter reported a problem on a complete log: {common.read_text(csv_err)!r}")
    got = [m.tick for m in states]
    utimes = [m.utime for m in states]
    if any(b <= a for a, b in itertools.pairwise(utimes)):
        fail("utime not strictly increasing")
    mean_dt = (utimes[-1] - utimes[0]) / (got[-1] - got[0])
    if abs(mean_dt - 1000.0) > 20.0:
        fail(f"mean tick spacing {mean_dt:.1f} us, expected 1000 us at 1 kHz")
    for m in states:
        if abs(m.t - m.tick * 1e-3) > 1e-12:
            fail(f"tick {m.tick}: t = {m.t}")
    timing = msgs.get("RRR_TIMING", [])
    timing_missing = check_received("timing", [m.tick for m in timing], summary["telemetry_published"], ticks)
    if timing_missing:
        print(f"transport lost {len(timing_missing)} of {ticks} timing messages (first {timing_missing[:5]})")
    print(f"ticks 0..{ticks - 1}: {len(states)} state and {len(timing)} timing messages; mean spacing {mean_dt:.2f} us")
    # CSV reproduces the values
    with open(os.path.join(csv_dir, "RRR_STATE.csv")) as f:
        rows = list(csv.DictReader(f))
    if len(rows) != len(states):
        fail(f"CSV has {len(rows)} rows for {len(states)} state messages")
    for k in (0, len(states) // 2, len(states) - 1):
        r, m = rows[k], states[k]
        for i in range(3):
            if float(r[f"q{i + 1}_rad"]) != m.q[i] or float(r[f"tau{i + 1}_nm"]) != m.tau[i]:
                fail(f"CSV row {k} differs from the log")
        if float(r["tip_x_m"]) != m.tip_position[0] or float(r["tip_qz"]) != m.tip_orientation[3] or \
                int(r["tick"]) != m.tick or int(r["num_joints"]) != 3:
            fail(f"CSV row {k} differs from the log")
    print("CSV reproduces the log's values")
    expected = {"joints.png": (900, 700), "tracking_error.png": (900, 400), "torques.png": (900, 700),
                "tip_path.png": (650, 650), "timing.png": (1100, 400)}
    for name, size in expected.items():
        path = os.path.join(plot_dir, name)
        if not os.path.exists(path) or os.path.getsize(path) < 5000:
            fail(f"{path} missing or nearly empty")
        if png_size(path) != size:
            fail(f"{path} is {png_size(path)}, expected {size}")
    print("plots written with the expected sizes")
    # The animation: 25 frames per second of simulated time, one every 40
    # ticks of 1 ms from the first message received to the last, so ticks
    # 0..4999 give 125 frames. Frames go by time: samples lost in transport
    # between the ends hold the arm still, and cost no frame.
    from PIL import Image
    gif = os.path.join(plot_dir, "arm.gif")
    with Image.open(gif) as im:
        frames = im.n_frames
        size = im.size
    want = 1 + (states[-1].tick - states[0].tick) // 40
    if frames != want:
        fail(f"{gif} has {frames} frames, expected {want} (25 frames/s from tick {states[0].tick} to "
             f"{states[-1].tick}; {len(missing)} samples lost between)")
    if size != (500, 500):
        fail(f"{gif} is {size}, expected (500, 500)")
    print(f"animation: {frames} frames of {size}")


def puma(log, csv_dir, plot_dir, summary_path):
    summary = common.read_json(summary_path)
    if summary["robot"] != "puma560" or summary["joints"] != 6 or summary["stop_reason"] != "completed":
        fail(f"PUMA run: robot {summary.get('robot')}, joints {summary.get('joints')}, stop {summary['stop_reason']}")
    states = read(log).get("RRR_STATE", [])
    if summary["telemetry_dropped"] or summary["telemetry_publish_failures"]:
        fail(f"PUMA run: the sender lost samples: {summary['telemetry_dropped']} dropped, "
             f"{summary['telemetry_publish_failures']} publish failures")
    lost = check_received("PUMA state", [m.tick for m in states], summary["telemetry_published"], summary["ticks"])
    if lost:
        print(f"PUMA run: transport lost {len(lost)} of {summary['ticks']} state messages (first {lost[:5]})")
    for m in (states[0], states[-1]):
        if m.num_joints != 6 or any(len(getattr(m, f)) != 6 for f in ("q", "qd", "tau", "q_des", "error")):
            fail(f"PUMA tick {m.tick}: num_joints {m.num_joints}, arrays {len(m.q)}")
        if abs(sum(x * x for x in m.tip_orientation) - 1.0) > 1e-12:
            fail(f"PUMA tick {m.tick}: tip orientation is not a unit quaternion")
    # At q = 0 (the start) frame {6} of the seed's table is at (0.4115, 0.1501, 0.4331) m.
    if max(abs(a - b) for a, b in zip(states[0].tip_position, (0.4115, 0.1501, 0.4331), strict=False)) > 1e-4:
        fail(f"PUMA tick 0: tip at {list(states[0].tip_position)}, expected (0.4115, 0.1501, 0.4331) m")
    with open(os.path.join(csv_dir, "RRR_STATE.csv")) as f:
        header = next(csv.reader(f))
    if "q6_rad" not in header or "tau6_nm" not in header or "q7_rad" in header or "tip_z_m" not in header or \
            "frame7_z_m" not in header or "frame8_x_m" in header:
        fail(f"PUMA CSV header: {header}")
    # The frame columns are the messages' frame origins (8: base, frames {1}..{6}, tool), the last one the tool.
    with open(os.path.join(csv_dir, "RRR_STATE.csv")) as f:
        rows = list(csv.DictReader(f))
    for k in (0, len(states) // 2, len(states) - 1):
        r, m = rows[k], states[k]
        if m.num_frames != 8 or int(r["num_frames"]) != 8 or int(r["num_frames_measured"]) != 0:
            fail(f"PUMA tick {m.tick}: {m.num_frames} frames in the message, {r['num_frames']} in the CSV")
        got = [[float(r[f"frame{j}_{c}_m"]) for c in "xyz"] for j in range(8)]
        if got != [list(p) for p in m.frame_origins] or max(abs(a - b) for a, b in zip(got[-1], m.tip_position,
                                                                                         strict=True)) > 1e-15:
            fail(f"PUMA CSV row {k}: frames {got}, the message says {m.frame_origins} (tool {m.tip_position})")
    expected = {"joints.png": (1200, 700), "torques.png": (1200, 700), "tip_path.png": (650, 650)}
    for name, size in expected.items():
        path = os.path.join(plot_dir, name)
        if not os.path.exists(path) or os.path.getsize(path) < 5000 or png_size(path) != size:
            fail(f"{path}: missing, nearly empty or not {size}")
    from PIL import Image
    with Image.open(os.path.join(plot_dir, "arm.gif")) as im:
        # 3 s at 12.5 frames/s: one every 80 ticks, ticks 0..2960 give 38, by
        # time from the first message received to the last (losses between cost none).
        want = 1 + (states[-1].tick - states[0].tick) // 80
        if im.n_frames != want:
            fail(f"PUMA animation: {im.n_frames} frames, expected {want} (ticks {states[0].tick}..{states[-1].tick})")
    print(f"PUMA: {len(states)} six-joint state messages, CSV and plots (3-D tip path, {want}-frame animation)")


def command(seq, kind, q=(), d=()):
    c = rrr_msgs.command_t()
    c.utime = int(time.time() * 1e6)
    c.seq = seq
    c.kind = kind
    c.num_waypoints = len(q)
    c.num_joints = 3
    c.q = [list(x) for x in q]
    c.duration = list(d)
    return c


def send():
    lc = lcm.LCM()  # LCM_DEFAULT_URL, inside the namespace
    C = rrr_msgs.command_t
    time.sleep(1.0)
    lc.publish("RRR_COMMAND", command(1, C.TRAJECTORY, [(-0.4, 0.6, -1.0)], [0.8]).encode())
    lc.publish("RRR_COMMAND", command(2, C.TRAJECTORY, [(math.nan, 0, 0)], [1.0]).encode())
    lc.publish("RRR_COMMAND", command(3, C.TRAJECTORY, [(0, 9.0, 0)], [1.0]).encode())
    lc.publish("RRR_COMMAND", command(4, C.TRAJECTORY, [(0, 0, 0)], [0.0]).encode())
    lc.publish("RRR_COMMAND", command(5, 17).encode())
    lc.publish("RRR_COMMAND", b"\x00\x01\x02 not a command")
    lc.publish("RRR_COMMAND", command(7, C.HOLD).encode()[:-3])  # truncated
    time.sleep(2.0)
    lc.publish("RRR_COMMAND", command(6, C.EMERGENCY_STOP).encode())


def commands(log, summary_path):
    summary = common.read_json(summary_path)
    msgs = read(log)
    statuses = msgs.get("RRR_STATUS", [])
    answers = {}
    for s in statuses:
        if s.command_seq >= 0:
            answers.setdefault(s.command_seq, s)
    want = {2: "is not finite", 3: "outside the joint limits", 4: "duration must be finite", 5: "unknown command kind"}
    for seq, why in want.items():
        s = answers.get(seq)
        if s is None or s.command_accepted or why not in s.reason:
            fail(f"command {seq}: expected rejection '{why}', got {s and (s.command_accepted, s.reason)}")
    for seq in (1, 6):
        if seq not in answers or not answers[seq].command_accepted:
            fail(f"command {seq} not accepted")
    if summary["stop_reason"] != "emergency_stop":
        fail(f"stop reason {summary['stop_reason']}")
    if summary["commands"]["malformed"] != 2:
        fail(f"malformed count {summary['commands']['malformed']}, expected 2")
    final_status = statuses[-1]
    if final_status.mode != rrr_msgs.status_t.EMERGENCY_STOPPED:
        fail(f"last status mode {final_status.mode}")
    states = msgs["RRR_STATE"]
    if abs(states[-1].q_des[0] + 0.4) > 1e-9 or abs(states[-1].q[1] - 0.6) > 1e-2:
        fail("the trajectory command did not move the arm to its goal")
    last = states[-1]
    if not last.safe_stop or list(last.tau) != [0.0, 0.0, 0.0] or last.tick != summary["ticks"]:
        fail(f"the last state is not the zero-torque safe-stop sample at tick {summary['ticks']}: "
             f"safe_stop {last.safe_stop}, tau {list(last.tau)}, tick {last.tick}")
    if any(s.safe_stop for s in states[:-1]):
        fail("a sample before the last one is marked safe_stop")
    if summary["final_torque_nm"] != [0.0, 0.0, 0.0]:
        fail("torque not zero after the emergency stop")
    if summary["ticks"] >= 8000:
        fail("the emergency stop did not stop the run")
    print(f"commands: accepted {summary['commands']['accepted']}, rejected {summary['commands']['rejected']}, "
          f"malformed {summary['commands']['malformed']}; emergency stop at tick {summary['ticks']}")


def live(live_dir, stdout_path, summary_path):
    import re
    text = common.read_text(stdout_path)
    summary = common.read_json(summary_path)
    m = re.search(r"live: (\d+) samples in the last window; received (\d+) of (\d+) samples published, "
                  r"(-?\d+) lost in transport \((\d+) in gaps", text)
    if not m:
        fail(f"the live plot did not account for its samples against the sender's count: {text!r}")
    drawn, received, published, lost, gaps = (int(x) for x in m.groups())
    # Exact accounting, no rate: the sender's count reached the plot (its
    # final status) and equals the summary's; what the plot lacks of it is
    # the loss it reports, never negative, at least what its tick gaps show.
    if published != summary["telemetry_published"] or summary["telemetry_publish_failures"]:
        fail(f"the plot saw {published} published, the summary says {summary['telemetry_published']} "
             f"({summary['telemetry_publish_failures']} failures)")
    if received + lost != published or lost < 0 or gaps > lost:
        fail(f"received {received} + lost {lost} != published {published} (gaps {gaps})")
    # The window: the samples with t >= t_last - 2 s, 5,000 a second, so
    # 10,000 or 10,001 (t_last - 2 s falls on a tick: rounding decides); the
    # ones lost in transport are missing from it, no others.
    if summary["ticks"] < 12500:
        fail(f"run 3 had {summary['ticks']} ticks, expected 12500")
    if not 10000 - lost <= drawn <= 10001:
        fail(f"the live plot drew {drawn} samples of the last 2 s window; expected 10,000 (or 10,001) "
             f"less the {lost} lost")
    w, h = png_size(os.path.join(live_dir, "live.png"))
    if (w, h) != (720, 560):
        fail(f"live.png is {w}x{h}, expected 720x560")
    print(f"live plot: {drawn} samples in its window, {received} of {published} received, {lost} lost; "
          f"live.png {w}x{h}")


def tools(csv_dir, csv_err, plot_err):
    # send() published 8 messages on RRR_COMMAND: 6 commands that decode
    # (seq 1-6), one with a foreign fingerprint, one truncated HOLD.
    with open(os.path.join(csv_dir, "RRR_COMMAND.csv")) as f:
        rows = list(csv.DictReader(f))
    seqs = sorted(int(r["seq"]) for r in rows)
    if seqs != [1, 2, 3, 4, 5, 6]:
        fail(f"RRR_COMMAND.csv holds commands {seqs}, expected 1..6")
    traj = next(r for r in rows if r["seq"] == "1")
    if traj["waypoints_rad"] != "-0.4 0.6 -1.0" or traj["durations_s"] != "0.8":
        fail(f"command 1 in the CSV: {traj}")
    err = common.read_text(csv_err)
    for needle in ("skipped 1 undecodable messages on RRR_COMMAND",
                   "skipped 1 messages of unknown type on RRR_COMMAND"):
        if needle not in err:
            fail(f"lcmlog_to_csv did not say '{needle}': {err!r}")
    perr = common.read_text(plot_err)
    if "skipped 1 undecodable messages" not in perr:
        fail(f"plot_run did not say how many it skipped: {perr!r}")
    print("tools: 6 commands in RRR_COMMAND.csv; the malformed and foreign messages counted by both tools")


if __name__ == "__main__":
    what = sys.argv[1]
    {"telemetry": lambda: telemetry(*sys.argv[2:7]), "puma": lambda: puma(*sys.argv[2:6]), "send": send,
     "commands": lambda: commands(*sys.argv[2:4]),
     "live": lambda: live(*sys.argv[2:5]), "tools": lambda: tools(*sys.argv[2:5])}[what]()
