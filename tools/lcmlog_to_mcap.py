#!/usr/bin/env python3
"""Converts an .lcmlog of rrr_control into MCAP for Foxglove and PlotJuggler.

Every LCM channel of the log becomes an MCAP channel with message encoding
`json` and schema encoding `jsonschema`. The schemas are derived from the
generated LCM types (their fields, types and array dimensions) and the units
from the comments of lcm_types/*.lcm, so a new field appears without editing
this tool. Log time is the LCM receive time; publish time is the message's
own `utime` (both in ns). State batches (arm_state_batch_t) become one
arm_state_t message per tick on the per-tick topic (--state-topic), so the
plots look the same at 1 kHz and 10 kHz. Non-finite numbers (a NaN
acceleration after a fault) are written as null, which the schemas allow.
Undecodable messages and messages of unknown types are counted, skipped and
reported per channel; everything else is converted.

  lcmlog_to_mcap.py LOG --out FILE.mcap [--every N] [--channels A,B,...]
                    [--summary rrr_control_summary.json] [--state-topic RRR_STATE]
                    [--types-path build/lcm_gen]

--every N keeps every Nth message of the per-tick topics (state, timing);
status and command messages are always kept. --channels keeps only the
listed LCM channels. --summary adds the topic RRR_LIMITS: the run's torque
limits (N m) as +-tau_max, at the first and the last state message, so a
viewer draws them as lines next to the torques (tools/viewer_layouts.py).
"""
import argparse
import json
import sys

from rrr_tools import common
from rrr_tools.lcm_json import field_comments, json_schema, to_plain

PER_TICK_KINDS = ("state", "state_batch", "timing")


LIMITS_SCHEMA = {
    "type": "object", "title": "rrr.torque_limits", "additionalProperties": False,
    "required": ["tau_max", "tau_min"],
    "properties": {
        "tau_max": {"type": "array", "items": {"type": "number"}, "description": "upper torque limit per joint, N m"},
        "tau_min": {"type": "array", "items": {"type": "number"}, "description": "lower torque limit per joint, N m"},
    },
}


def convert(log_path, out_path, rrr_msgs, every=1, channels=None, state_topic="RRR_STATE", limits=None):
    """Writes `out_path`; returns (messages per topic, skipped {channel: (kind, n)}).
    `limits`: the torque limits (N m per joint) for the RRR_LIMITS topic, or None."""
    import lcm
    from mcap.writer import Writer

    dec = common.decoders(rrr_msgs)
    classes = {kind: cls for cls, kind in ((rrr_msgs.arm_state_t, "state"), (rrr_msgs.arm_state_batch_t, "state_batch"),
                                            (rrr_msgs.loop_timing_t, "timing"), (rrr_msgs.status_t, "status"),
                                            (rrr_msgs.command_t, "command"),
                                            (rrr_msgs.parameter_estimate_t, "parameters"), (rrr_msgs.plan_t, "plan"),
                                            (rrr_msgs.planner_goal_t, "planner_goal"),
                                            (rrr_msgs.obstacles_t, "obstacles"))}
    comments = field_comments()
    counts, seen, skipped = {}, {}, {}
    try:
        log = lcm.EventLog(log_path, "r")
    except OSError as e:
        sys.exit(f"error: cannot read {log_path}: {e}")
    with open(out_path, "wb") as f:
        writer = Writer(f)
        writer.start(profile="", library="rrr lcmlog_to_mcap")
        schema_ids, channel_ids = {}, {}

        def channel(topic, cls):
            if topic not in channel_ids:
                if cls not in schema_ids:
                    schema = json.dumps(json_schema(cls, comments)).encode()
                    schema_ids[cls] = writer.register_schema(f"rrr_msgs.{cls.__name__}", "jsonschema", schema)
                channel_ids[topic] = writer.register_channel(topic, "json", schema_ids[cls])
                counts[topic] = 0
            return channel_ids[topic]

        def skip(ch, why):
            skipped[(ch, why)] = skipped.get((ch, why), 0) + 1

        state_times = {}  # "first", "last": (log, publish) time of a state message, ns

        def emit(topic, cls, msg, log_time_ns, per_tick):
            if cls is rrr_msgs.arm_state_t:
                state_times.setdefault("first", (log_time_ns, int(msg.utime) * 1000))
                state_times["last"] = (log_time_ns, int(msg.utime) * 1000)
            seen[topic] = seen.get(topic, 0) + 1
            if per_tick and (seen[topic] - 1) % every:
                return
            cid = channel(topic, cls)
            writer.add_message(cid, log_time=log_time_ns, publish_time=int(msg.utime) * 1000,
                               data=json.dumps(to_plain(msg), allow_nan=False).encode(), sequence=counts[topic])
            counts[topic] += 1

        for event in log:
            if channels and event.channel not in channels:
                continue
            kind_fn = dec.get(event.data[:8])
            if kind_fn is None:
                if event.channel != "LCM_SELF_TEST":  # LCM's own start-up probe
                    skip(event.channel, "of unknown type")
                continue
            kind, decode = kind_fn
            try:
                msg = decode(event.data)
            except Exception:  # truncated or corrupt (e.g. a malformed command someone sent)
                skip(event.channel, "undecodable")
                continue
            log_time_ns = int(event.timestamp) * 1000
            if kind == "state_batch":
                for s in msg.samples:  # one message per tick, on the per-tick topic
                    emit(state_topic, rrr_msgs.arm_state_t, s, log_time_ns, True)
            else:
                emit(event.channel, classes[kind], msg, log_time_ns, kind in PER_TICK_KINDS)
        if limits is not None and state_times:
            sid = writer.register_schema("rrr.torque_limits", "jsonschema", json.dumps(LIMITS_SCHEMA).encode())
            cid = writer.register_channel("RRR_LIMITS", "json", sid)
            body = json.dumps({"tau_max": list(limits), "tau_min": [-x for x in limits]}).encode()
            for k, (log_ns, pub_ns) in enumerate((state_times["first"], state_times["last"])):
                writer.add_message(cid, log_time=log_ns, publish_time=pub_ns, data=body, sequence=k)
            counts["RRR_LIMITS"] = 2
        writer.finish()
    return counts, skipped


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("log")
    ap.add_argument("--out", required=True, help="the MCAP file to write")
    ap.add_argument("--every", type=int, default=1, help="keep every Nth state and timing message (N >= 1)")
    ap.add_argument("--channels", default=None, help="comma-separated LCM channels to keep (default: all)")
    ap.add_argument("--state-topic", default="RRR_STATE", help="topic of the per-tick state (batches expand here)")
    ap.add_argument("--summary", default=None, help="the run's summary JSON: adds its torque limits as RRR_LIMITS")
    ap.add_argument("--types-path", default=None)
    a = ap.parse_args()
    if a.every < 1:
        ap.error("--every must be >= 1")
    rrr_msgs = common.import_types(a.types_path)
    channels = set(c for c in a.channels.split(",") if c) if a.channels else None
    limits = None
    if a.summary:
        try:
            limits = common.read_json(a.summary)["torque_limit_nm"]
        except (OSError, ValueError, KeyError) as e:
            sys.exit(f"error: --summary {a.summary}: no torque_limit_nm ({e})")
    counts, skipped = convert(a.log, a.out, rrr_msgs, a.every, channels, a.state_topic, limits)
    for topic, n in sorted(counts.items()):
        print(f"{a.out}: {topic}: {n} messages")
    for (ch, why), n in sorted(skipped.items()):
        print(f"skipped {n} messages on {ch}: {why}", file=sys.stderr)
    if not counts:
        sys.exit(f"error: no rrr_control messages in {a.log}")


if __name__ == "__main__":
    main()
