#!/usr/bin/env python3
"""Client side of the Foxglove bridge test (tests/foxglove_bridge_run.sh).

  check_foxglove_bridge.py collect URL SECONDS OUT.json   speak the Foxglove WebSocket
      protocol (subprotocol foxglove.sdk.v1, as foxglove-sdk 0.30 serves it): read
      serverInfo and advertise, subscribe to every channel, keep every message for
      SECONDS, write them out
  check_foxglove_bridge.py check OUT.json TRACE.csv SUMMARY.json BRIDGE.out
      every advertised topic delivered (/parameters and /plan: nothing, without the adaptive law or the planner);
      every state published delivered or
      counted lost, hop by hop; contents against the loop's own trace
      (measured q) and its own state (q_true, tip position)
Exits non-zero with a message on the first failed check."""
import csv
import json
import math
import os
import re
import struct
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tools"))
from rrr_tools import common


def fail(msg):
    sys.exit(f"check failed: {msg}")


def collect(url, seconds, out_path):
    """Every message of every channel, until the run's final status came and
    1 s passed without a message, or SECONDS at most."""
    from websockets.sync.client import connect
    channels, subs, got = {}, {}, {}
    deadline = time.time() + float(seconds)
    final_seen, last_msg = False, time.time()
    with connect(url, subprotocols=["foxglove.sdk.v1"], open_timeout=10) as ws:
        while time.time() < deadline and not (final_seen and time.time() - last_msg > 1.0):
            try:
                frame = ws.recv(timeout=0.2)
            except TimeoutError:
                continue
            if isinstance(frame, str):
                msg = json.loads(frame)
                if msg.get("op") == "advertise":
                    new = []
                    for ch in msg["channels"]:
                        channels[ch["id"]] = ch
                        sid = len(subs) + 1
                        subs[sid] = ch["topic"]
                        new.append({"id": sid, "channelId": ch["id"]})
                    ws.send(json.dumps({"op": "subscribe", "subscriptions": new}))
            elif frame[0] == 0x01:  # MessageData: op, subscription id (u32 LE), log time (u64 LE), payload
                sid, log_time = struct.unpack_from("<IQ", frame, 1)
                data = json.loads(frame[13:])
                got.setdefault(subs[sid], []).append({"log_time": log_time, "data": data})
                last_msg = time.time()
                final_seen |= subs[sid] == "/status" and data["mode"] >= 3  # STOPPED or later: the run's end
    with open(out_path, "w") as f:
        json.dump({"advertised": sorted(subs.values()), "messages": got}, f)
    print(f"client: {len(subs)} channels advertised; " +
          ", ".join(f"{t} {len(m)}" for t, m in sorted(got.items())))


def account(what, ticks, published):
    """Exact accounting of one per-tick topic: ticks in order, none repeated,
    inside the run; received + lost == published, the lost ones being the
    ticks absent (ticks are the sequence numbers). Returns the lost ticks."""
    if ticks != sorted(ticks) or len(set(ticks)) != len(ticks):
        fail(f"{what}: ticks out of order or repeated")
    if ticks and (ticks[0] < 0 or ticks[-1] >= published):
        fail(f"{what}: ticks {ticks[0]}..{ticks[-1]} outside the run's 0..{published - 1}")
    lost = sorted(set(range(published)) - set(ticks))
    if len(ticks) + len(lost) != published:
        fail(f"{what}: {len(ticks)} received + {len(lost)} lost != {published} published")
    return lost


def rrr_angles(points):
    """The RRR's absolute angles q1, q2 read back from a drawn arm (base,
    elbow, tool): the direction of each link, and its length (m)."""
    (x0, y0), (x1, y1), (x2, y2) = ((p["x"], p["y"]) for p in points)
    return (math.atan2(y1 - y0, x1 - x0), math.atan2(y2 - y1, x2 - x1)), \
        (math.hypot(x1 - x0, y1 - y0), math.hypot(x2 - x1, y2 - y1))


def wrap(a):
    return math.remainder(a, 2 * math.pi)


def check(out_path, trace_path, summary_path, bridge_out):
    got = common.read_json(out_path)
    summary = common.read_json(summary_path)
    want = ["/arm", "/joint_state", "/status", "/timing", "/tracking_error"]
    # /parameters carries the adaptive law's theta^ and /plan the planner's solves: advertised always, silent in
    # this run (computed torque, no planner).
    silent = ["/parameters", "/plan"]
    if got["advertised"] != sorted([*want, *silent]):
        fail(f"advertised {got['advertised']}, expected {sorted([*want, *silent])}")
    msgs = got["messages"]
    for topic in want:
        if not msgs.get(topic):
            fail(f"{topic} delivered nothing")
    for topic in silent:
        if msgs.get(topic):
            fail(f"{topic} delivered {len(msgs[topic])} messages in a run without the adaptive law or the planner")
    with open(trace_path) as f:
        trace = {int(r["tick"]): r for r in csv.DictReader(f)}
    joints = sum(1 for k in next(iter(trace.values())) if re.fullmatch(r"q\d+_rad", k))  # q1_rad ... (not q1_true_rad)
    # The sender's count: the summary's, and the final status's as it reached the client.
    published, ticks = summary["telemetry_published"], summary["ticks"]
    final = [m["data"] for m in msgs["/status"] if m["data"]["mode"] >= 3]
    if not final or final[0]["telemetry_published"] != published:
        fail(f"the final status did not reach the client with telemetry_published = {published}")
    if summary["telemetry_dropped"] or summary["telemetry_publish_failures"] or published != ticks:
        fail(f"the sender lost samples itself: {published} published of {ticks} ticks, "
             f"{summary['telemetry_dropped']} dropped, {summary['telemetry_publish_failures']} failures")
    if sorted(trace) != list(range(ticks)):
        fail(f"the trace does not hold ticks 0..{ticks - 1}")
    # Exact accounting, hop by hop. The bridge counts what reached it against
    # the final status (its LCM loss); what it served and the client lacks was
    # lost between them (the server's backlog). The two add up to the ticks
    # absent at the client.
    states = {m["data"]["tick"]: m["data"] for m in msgs["/joint_state"]}
    lost = account("/joint_state", [m["data"]["tick"] for m in msgs["/joint_state"]], published)
    text = common.read_text(bridge_out)
    m = re.search(r"received (\d+) of (\d+) states published, (-?\d+) lost before the bridge", text)
    served = re.search(r"served \{'joint_state': (\d+), 'tracking_error': (\d+), 'timing': (\d+)", text)
    if not m or not served:
        fail(f"the bridge did not account for its states against the sender's count: {text!r}")
    b_received, b_published, b_lost = (int(x) for x in m.groups())
    served_states, served_errors, served_timing = (int(x) for x in served.groups())
    if b_published != published or b_received + b_lost != published or b_lost < 0 or served_states != b_received:
        fail(f"bridge: received {b_received} + lost {b_lost} != published {published} (it said {b_published}), "
             f"or served {served_states} != received")
    ws_lost = served_states - len(states)
    if ws_lost < 0 or b_lost + ws_lost != len(lost):
        fail(f"{len(lost)} ticks absent at the client, but {b_lost} lost before the bridge + {ws_lost} between "
             "the bridge and the client")
    # Measured here (10 runs in a row, machine shared with other builds):
    # 0 lost at either hop with the bridge's deep queues; before them, 189 of
    # 3000 went at the bridge's LCM queue of 30 in one stall. Bound: none.
    if lost:
        fail(f"{len(lost)} of {published} states lost ({b_lost} before the bridge, {ws_lost} after; "
             f"first {lost[:5]}); measured: none")
    timing_lost = account("/timing", [m["data"]["tick"] for m in msgs["/timing"]], published)
    if timing_lost or served_timing != len(msgs["/timing"]):
        fail(f"/timing: {len(timing_lost)} of {published} lost; served {served_timing}, "
             f"received {len(msgs['/timing'])}")
    # /joint_state against the trace: the measured q and the applied tau exactly.
    # The encoder reads q_true to one count: |q - q_true| < 2 pi / 1024 rad.
    count_rad = 2 * math.pi / 1024
    differ = 0
    for tick, s in states.items():
        row = trace[tick]
        for i in range(joints):
            if s["q"][i] != float(row[f"q{i + 1}_rad"]) or s["tau"][i] != float(row[f"tau{i + 1}_nm"]):
                fail(f"/joint_state tick {tick} joint {i + 1} differs from the trace")
            if not abs(s["q"][i] - s["q_true"][i]) < count_rad:
                fail(f"/joint_state tick {tick} joint {i + 1}: q {s['q'][i]} is not q_true {s['q_true'][i]} "
                     "to one encoder count")
        differ += s["q"] != s["q_true"]
    if differ < 0.9 * len(states):
        fail(f"q differs from q_true on only {differ} of {len(states)} states: the encoder is not on")
    # /tracking_error: error is the true one, q_des - q_true (the trace's q_des,
    # the state's q_true); error_measured is the trace's q_des - q.
    if len(msgs["/tracking_error"]) != served_errors or served_errors != served_states:
        fail(f"/tracking_error: {len(msgs['/tracking_error'])} received, {served_errors} served, "
             f"{served_states} states")
    for msg in msgs["/tracking_error"]:
        e = msg["data"]
        row, s = trace[e["tick"]], states[e["tick"]]
        for i in range(joints):  # the loop computes both in double, as here
            q_des = float(row[f"q{i + 1}_des_rad"])
            if e["error"][i] != q_des - s["q_true"][i]:
                fail(f"/tracking_error tick {e['tick']} joint {i + 1}: error is not q_des - q_true")
            if e["error_measured"][i] != q_des - float(row[f"q{i + 1}_rad"]):
                fail(f"/tracking_error tick {e['tick']} joint {i + 1}: error_measured is not the trace's q_des - q")
        if e["max_abs_error"] != max(abs(x) for x in e["error"]):
            fail(f"/tracking_error tick {e['tick']}: max_abs_error is not the largest true error")
    # The scene. Entity "arm" is the true arm: its tool where the loop's C++
    # kinematics put it (tip_position, from the true state), its links at
    # q_true; entity "arm_measured" has its links at the trace's q, and is
    # there exactly when q differs from q_true (else deleted). The angles are
    # read back from the drawn points (atan2 of each link), lengths 0.4, 0.35 m.
    checked, measured_drawn = 0, 0
    for msg in msgs["/arm"]:
        ents = {e["id"]: e for e in msg["data"]["entities"]}
        arm = ents.get("arm")
        if arm is None:
            fail("/arm: a scene without the true arm")
        tick = int(next(kv["value"] for kv in arm["metadata"] if kv["key"] == "tick"))
        if tick not in states:
            continue
        s, row = states[tick], trace[tick]
        # The drawing is the message's own frame origins (the bridge computes no kinematics).
        drawn = [[p["x"], p["y"], p["z"]] for p in arm["lines"][0]["points"]]
        if drawn != s["frame_origins"]:
            fail(f"/arm tick {tick}: drawn at {drawn}, the message's frame_origins are {s['frame_origins']}")
        if "arm_measured" in ents and \
                [[p["x"], p["y"], p["z"]] for p in ents["arm_measured"]["lines"][0]["points"]] != \
                s["frame_origins_measured"]:
            fail(f"/arm tick {tick}: the measured arm is not the message's frame_origins_measured")
        tip = arm["lines"][0]["points"][-1]
        if max(abs(tip[k] - s["tip_position"][j]) for j, k in enumerate("xyz")) > 1e-12:
            fail(f"/arm tick {tick}: tool at {tip}, the loop says {s['tip_position']}")
        q_meas = [float(row[f"q{i + 1}_rad"]) for i in range(joints)]
        for name, q in (("arm", s["q_true"]), ("arm_measured", q_meas)):
            if name not in ents:
                continue
            (a1, a2), (l2, l3) = rrr_angles(ents[name]["lines"][0]["points"])
            if max(abs(wrap(a1 - q[0])), abs(wrap(a2 - q[1])), abs(l2 - 0.4), abs(l3 - 0.35)) > 1e-12:
                fail(f"/arm tick {tick}: entity {name} drawn at ({a1}, {a2}) rad, links ({l2}, {l3}) m; "
                     f"expected q {q[:2]}")
        deleted = any(d.get("id") == "arm_measured" for d in msg["data"]["deletions"])
        if ("arm_measured" in ents) == deleted or ("arm_measured" in ents) != (q_meas != s["q_true"]):
            fail(f"/arm tick {tick}: measured arm drawn {'arm_measured' in ents}, deleted {deleted}, "
                 f"but q {'differs from' if q_meas != s['q_true'] else 'equals'} q_true")
        measured_drawn += "arm_measured" in ents
        checked += 1
    seconds = (max(states) - min(states)) / 1000.0
    if checked < 10 or measured_drawn < 10 or len(msgs["/arm"]) > 80 * max(seconds, 1.0):
        fail(f"/arm: {len(msgs['/arm'])} scenes over {seconds:.1f} s ({checked} checked, {measured_drawn} with "
             "the measured arm): not a display rate")
    print(f"bridge: {len(states)} of {published} states delivered, {len(lost)} lost ({b_lost} before the bridge, "
          f"{ws_lost} after); all equal to the trace, q within one count of q_true ({differ} differ); "
          f"{len(msgs['/tracking_error'])} errors = q_des - q_true and error_measured = q_des - q; "
          f"{len(msgs['/timing'])} timing, {len(msgs['/status'])} status, {len(msgs['/arm'])} scenes "
          f"({checked} checked: true arm at q_true with the loop's tool, {measured_drawn} with the measured arm at q)")


if __name__ == "__main__":
    {"collect": lambda: collect(*sys.argv[2:5]), "check": lambda: check(*sys.argv[2:6])}[sys.argv[1]]()
