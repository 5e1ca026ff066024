#!/usr/bin/env python3
"""A live view of rrr_control in Foxglove: subscribes to the stack's LCM
channels (an LCM subscriber like any other, in its own process: it never
slows the loop) and serves them on a Foxglove WebSocket server
(foxglove-sdk). Open Foxglove, "Open connection", ws://HOST:PORT.

Topics, all JSON with JSON Schemas:
  /joint_state     every arm_state_t (batches expanded), or every Nth with --every
  /tracking_error  {t, tick, error[]: q_des - q_true (the true error, rad),
                   error_measured[]: q_des - q (what the controller sees, rad),
                   max_abs_error: max |q_des - q_true| (rad)}, per published state
  /timing          every loop_timing_t (microseconds)
  /status          every status_t
  /parameters      every parameter_estimate_t (the adaptive law's theta^
                   against the plant's truth, every 10 ms; only under
                   controller.type "adaptive")
  /arm             a foxglove.SceneUpdate at --scene-hz (30 by default), frame
                   "base", any arm, from the messages' own frame origins
                   (arm_state_t.frame_origins: base, each joint frame, tool, as
                   the loop's model computed them; the bridge computes no
                   kinematics): entity "arm", the true arm (q_true; its last
                   point is the tool, the message's tip_position), a thick
                   line strip through its frames (spheres); entity
                   "arm_measured", the arm at the measured q
                   (frame_origins_measured), a thin blue line, while q differs
                   from q_true (deleted while they are equal); with the
                   planner (plan_t on --plan-channel), after each solve,
                   entity "obstacles", the spheres of that solve (red,
                   translucent, centres at its t0, diameter 2 r), and entity
                   "plan_path", the tool path the last accepted plan
                   predicts (green line strip through plan_t.tool_path)
  /plan            every plan_t (the predicted horizon, solve time, status)

  foxglove_bridge.py [--lcm-url URL] [--host 127.0.0.1] [--port 8765]
                     [--every N] [--scene-hz 30] [--duration S]
                     [--backlog 30000] [--plan-channel RRR_PLAN]

Without --lcm-url it uses LCM_DEFAULT_URL (and refuses to start without one,
so it never joins the default multicast group on its own). With --duration it
stops by itself; SIGINT or SIGTERM stop it too. On exit it prints what it
received and served, and its loss counted against the sender's: the states
received of the final status's telemetry_published (received + lost ==
published).

Nothing is dropped silently inside the bridge: its LCM subscriptions queue up
to 100,000 messages (LCM's default of 30 drops the moment the bridge stalls
15 ms at 2,000 messages/s), and the server keeps up to --backlog messages per
client (foxglove-sdk drops a client's oldest data message beyond it; the
default of 30,000 is 10 s of a 1 kHz run's three plot topics).
"""
import argparse
import math
import os
import select
import signal
import sys
import time

from rrr_tools import common
from rrr_tools.lcm_json import field_comments, json_schema, to_plain

ERROR_SCHEMA = {"type": "object", "title": "rrr.tracking_error", "properties": {
    "t": {"type": "number", "description": "sample time, s"},
    "tick": {"type": "integer"},
    "error": {"type": "array", "items": {"type": ["number", "null"]},
              "description": "true tracking error q_des - q_true per joint, rad"},
    "error_measured": {"type": "array", "items": {"type": ["number", "null"]},
                       "description": "measured tracking error q_des - q per joint (what the controller sees), rad"},
    "max_abs_error": {"type": ["number", "null"], "description": "largest |q_des - q_true| over the joints, rad"}}}
# The part of foxglove.SceneUpdate this bridge writes (Foxglove's 3-D panel
# knows the schema by its name; JSON encoding).
_XYZ = {"type": "object", "properties": {k: {"type": "number"} for k in "xyz"}}
_TIME = {"type": "object", "properties": {"sec": {"type": "integer"}, "nsec": {"type": "integer"}}}
SCENE_SCHEMA = {"type": "object", "title": "foxglove.SceneUpdate", "properties": {
    "deletions": {"type": "array"},
    "entities": {"type": "array", "items": {"type": "object", "properties": {
        "timestamp": _TIME, "frame_id": {"type": "string"}, "id": {"type": "string"}, "lifetime": _TIME,
        "frame_locked": {"type": "boolean"},
        "metadata": {"type": "array", "items": {"type": "object", "properties": {
            "key": {"type": "string"}, "value": {"type": "string"}}}},
        "lines": {"type": "array"}, "spheres": {"type": "array"}}}}}}


def scene_update(state):
    """The true arm (entity "arm": the message's frame_origins, at q_true; its
    last point is the tool, tip_position) and, while the message has frames
    at the measured q (it has them while q differs from q_true), the arm the
    controller sees (entity "arm_measured": frame_origins_measured); else a
    deletion of it. The points are the loop's model's: no kinematics here."""
    stamp = {"sec": int(state.utime // 1_000_000), "nsec": int(state.utime % 1_000_000) * 1000}
    ident = {"position": {"x": 0.0, "y": 0.0, "z": 0.0}, "orientation": {"x": 0.0, "y": 0.0, "z": 0.0, "w": 1.0}}

    def entity(ident_name, points, what, thickness, line_rgba, sphere_rgba, sphere_size):
        pts = [{"x": p[0], "y": p[1], "z": p[2]} for p in points]
        rgba = dict(zip("rgba", line_rgba, strict=True))
        return {
            "timestamp": stamp, "frame_id": "base", "id": ident_name, "lifetime": {"sec": 0, "nsec": 0},
            "frame_locked": False,
            "metadata": [{"key": "tick", "value": str(state.tick)}, {"key": "joint_angles", "value": what}],
            "lines": [{"type": 0, "pose": ident, "thickness": thickness, "scale_invariant": False, "points": pts,
                       "color": rgba, "colors": [], "indices": []}],
            "spheres": [{"pose": {"position": p, "orientation": ident["orientation"]},
                         "size": {"x": sphere_size, "y": sphere_size, "z": sphere_size},
                         "color": dict(zip("rgba", sphere_rgba, strict=True))} for p in pts]}

    entities = [entity("arm", common.arm_points(state), "q_true (the plant's true angles)", 0.03,
                       (1.0, 0.5, 0.05, 1.0), (0.2, 0.4, 0.8, 1.0), 0.05)]
    deletions = []
    if state.num_frames_measured:
        entities.append(entity("arm_measured", common.arm_points(state, measured=True),
                               "q (measured: what the controller sees)", 0.01,
                               (0.1, 0.6, 1.0, 0.8), (0.1, 0.6, 1.0, 0.8), 0.025))
    else:
        deletions.append({"timestamp": stamp, "type": 0, "id": "arm_measured"})  # 0: MATCHING_ID
    return {"deletions": deletions, "entities": entities}


def plan_scene(plan):
    """The planner's part of /arm after a plan_t: entity "obstacles", the
    solve's spheres (centres at plan.t0, diameter 2 r, m, in {0}), and, when
    the plan was accepted, entity "plan_path", its predicted tool path. A
    refused plan leaves "plan_path" as it was (the loop keeps following the
    last accepted plan). The points are the planner's: no kinematics here."""
    stamp = {"sec": int(plan.utime // 1_000_000), "nsec": int(plan.utime % 1_000_000) * 1000}
    orientation = {"x": 0.0, "y": 0.0, "z": 0.0, "w": 1.0}
    ident = {"position": {"x": 0.0, "y": 0.0, "z": 0.0}, "orientation": orientation}

    def base(ident_name, what):
        return {"timestamp": stamp, "frame_id": "base", "id": ident_name, "lifetime": {"sec": 0, "nsec": 0},
                "frame_locked": False, "lines": [], "spheres": [],
                "metadata": [{"key": "solve_index", "value": str(plan.solve_index)},
                             {"key": "t0_s", "value": repr(plan.t0)}, {"key": "what", "value": what}]}

    obstacles = base("obstacles", "the planner's spheres at t0 (plan_t.obstacle_center, obstacle_radius)")
    obstacles["spheres"] = [{"pose": {"position": {"x": c[0], "y": c[1], "z": c[2]}, "orientation": orientation},
                             "size": {"x": 2 * r, "y": 2 * r, "z": 2 * r},
                             "color": {"r": 0.9, "g": 0.15, "b": 0.1, "a": 0.4}}
                            for c, r in zip(plan.obstacle_center, plan.obstacle_radius, strict=True)]
    entities = [obstacles]
    if plan.accepted and plan.num_nodes:
        path = base("plan_path", "the tool path the plan predicts (plan_t.tool_path)")
        path["lines"] = [{"type": 0, "pose": ident, "thickness": 0.01, "scale_invariant": False,
                          "points": [{"x": p[0], "y": p[1], "z": p[2]} for p in plan.tool_path],
                          "color": {"r": 0.1, "g": 0.75, "b": 0.2, "a": 1.0}, "colors": [], "indices": []}]
        entities.append(path)
    return {"deletions": [], "entities": entities}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--lcm-url", default=None)
    ap.add_argument("--host", default="127.0.0.1")
    ap.add_argument("--port", type=int, default=8765)
    ap.add_argument("--every", type=int, default=1, help="serve every Nth state on /joint_state, /tracking_error")
    ap.add_argument("--scene-hz", type=float, default=30.0, help="rate of /arm, Hz (> 0)")
    ap.add_argument("--duration", type=float, default=None, help="stop after this many seconds")
    ap.add_argument("--state-channel", default="RRR_STATE")
    ap.add_argument("--batch-channel", default="RRR_STATE_BATCH")
    ap.add_argument("--timing-channel", default="RRR_TIMING")
    ap.add_argument("--status-channel", default="RRR_STATUS")
    ap.add_argument("--parameter-channel", default="RRR_PARAMETERS")
    ap.add_argument("--plan-channel", default="RRR_PLAN", help="the config's lcm.plan_channel (plan_t)")
    ap.add_argument("--types-path", default=None)
    ap.add_argument("--backlog", type=int, default=30000,
                    help="messages the server keeps per client before it drops the oldest (foxglove-sdk)")
    a = ap.parse_args()
    if a.every < 1 or not a.scene_hz > 0 or not 0 < a.port < 65536 or a.backlog < 1:
        ap.error("--every must be >= 1, --scene-hz > 0, --port 1..65535, --backlog >= 1")
    url = a.lcm_url or os.environ.get("LCM_DEFAULT_URL")
    if not url:
        sys.exit("error: no LCM URL: pass --lcm-url or set LCM_DEFAULT_URL (use tools/netns_run.sh on a shared host)")
    rrr_msgs = common.import_types(a.types_path)
    import foxglove
    import lcm

    comments = field_comments()
    server = foxglove.start_server(host=a.host, port=a.port, name="rrr_control", message_backlog_size=a.backlog)
    chans = {
        "joint_state": foxglove.Channel("/joint_state", message_encoding="json",
                                        schema=json_schema(rrr_msgs.arm_state_t, comments)),
        "tracking_error": foxglove.Channel("/tracking_error", message_encoding="json", schema=ERROR_SCHEMA),
        "timing": foxglove.Channel("/timing", message_encoding="json",
                                   schema=json_schema(rrr_msgs.loop_timing_t, comments)),
        "status": foxglove.Channel("/status", message_encoding="json",
                                   schema=json_schema(rrr_msgs.status_t, comments)),
        "arm": foxglove.Channel("/arm", message_encoding="json", schema=SCENE_SCHEMA),
        "parameters": foxglove.Channel("/parameters", message_encoding="json",
                                       schema=json_schema(rrr_msgs.parameter_estimate_t, comments)),
        "plan": foxglove.Channel("/plan", message_encoding="json", schema=json_schema(rrr_msgs.plan_t, comments)),
    }
    served = dict.fromkeys(chans, 0)
    received = {"states": 0, "timing": 0, "status": 0, "parameters": 0, "plan": 0, "undecodable": 0}
    last_scene = [0.0]
    final = [None]  # the sender's final status (mode STOPPED or later): its telemetry_published

    def on_state(s):
        received["states"] += 1
        now_ns = time.time_ns()
        if (received["states"] - 1) % a.every == 0:
            chans["joint_state"].log(to_plain(s), log_time=now_ns)
            # s.error is q_des - q_true (the loop's); the measured one, q_des - q, in double as the loop would.
            err = [None if not math.isfinite(e) else e for e in s.error]
            err_measured = [d - q for d, q in zip(s.q_des, s.q, strict=True)]
            err_measured = [None if not math.isfinite(e) else e for e in err_measured]
            finite = [abs(e) for e in err if e is not None]
            chans["tracking_error"].log({"t": s.t, "tick": s.tick, "error": err, "error_measured": err_measured,
                                         "max_abs_error": max(finite) if finite else None}, log_time=now_ns)
            served["joint_state"] += 1
            served["tracking_error"] += 1
        if time.monotonic() - last_scene[0] >= 1.0 / a.scene_hz:  # display rate, not every tick
            last_scene[0] = time.monotonic()
            chans["arm"].log(scene_update(s), log_time=now_ns)
            served["arm"] += 1

    def decoded(cls, data):
        try:
            return cls.decode(data)
        except Exception:  # a malformed message on our channel: count it, serve the rest
            received["undecodable"] += 1
            return None

    def on_lcm(channel, data):
        if channel == a.state_channel:
            m = decoded(rrr_msgs.arm_state_t, data)
            if m:
                on_state(m)
        elif channel == a.batch_channel:
            m = decoded(rrr_msgs.arm_state_batch_t, data)
            for s in m.samples if m else []:
                on_state(s)
        else:  # timing, status and the adaptive law's theta^: every message, as it is
            key, cls = passthrough[channel]
            m = decoded(cls, data)
            if m:
                received[key] += 1
                chans[key].log(to_plain(m))
                served[key] += 1
                if key == "status" and m.mode >= rrr_msgs.status_t.STOPPED and final[0] is None:
                    final[0] = m
                if key == "plan":  # the obstacles and the predicted path in the 3-D scene
                    chans["arm"].log(plan_scene(m))
                    served["arm"] += 1

    passthrough = {a.timing_channel: ("timing", rrr_msgs.loop_timing_t),
                   a.status_channel: ("status", rrr_msgs.status_t),
                   a.parameter_channel: ("parameters", rrr_msgs.parameter_estimate_t),
                   a.plan_channel: ("plan", rrr_msgs.plan_t)}

    lc = lcm.LCM(url)
    for ch in (a.state_channel, a.batch_channel, a.timing_channel, a.status_channel, a.parameter_channel,
               a.plan_channel):
        lc.subscribe(ch, on_lcm).set_queue_capacity(100000)
    print(f"foxglove_bridge: serving ws://{a.host}:{server.port} from {url}", flush=True)
    start = time.monotonic()
    stop = [False]

    def on_signal(_sig, _frame):  # SIGINT or SIGTERM: stop and report (also when started in the background,
        stop[0] = True             # where a shell ignores SIGINT)

    signal.signal(signal.SIGINT, on_signal)
    signal.signal(signal.SIGTERM, on_signal)
    try:
        while not stop[0] and (a.duration is None or time.monotonic() - start < a.duration):
            # select (which Python retries after a signal, having run its handler),
            # not handle_timeout (which raises OSError when a signal interrupts it)
            if select.select([lc.fileno()], [], [], 0.05)[0]:
                lc.handle()
    finally:
        server.stop()
    print(f"foxglove_bridge: received {received}; served {served}", flush=True)
    f = final[0]
    if f is None:
        print(f"foxglove_bridge: {received['states']} states received; the sender's final status did not come, "
              "so its loss is not known", flush=True)
    else:
        print(f"foxglove_bridge: received {received['states']} of {f.telemetry_published} states published, "
              f"{f.telemetry_published - received['states']} lost before the bridge", flush=True)


if __name__ == "__main__":
    main()
