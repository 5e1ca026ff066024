"""tools/lcmlog_to_mcap.py on a log built here message by message (no
network): read back with the mcap reader, counts against the LCM log after
batches are expanded, every message valid against its schema, every value
exact, times as documented, malformed and unknown messages counted and
reported, --every and --channels. Run by CTest through pytest."""
import json
import math
import os
import subprocess
import sys

import jsonschema
import lcm
import pytest
from mcap.reader import make_reader

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "tools"))
from rrr_tools import common

rrr_msgs = common.import_types()
TOOL = os.path.join(ROOT, "tools", "lcmlog_to_mcap.py")


def state(tick, joints=3):
    s = rrr_msgs.arm_state_t()
    s.utime, s.tick, s.t, s.num_joints = 1_700_000_000_000_000 + 1000 * tick, tick, 1e-3 * tick, joints
    for i, name in enumerate(["q", "qd", "q_true", "qd_true", "qdd", "tau_cmd", "tau", "q_des", "qd_des", "qdd_des",
                              "error"]):
        setattr(s, name, [0.1 * tick + i + 0.01 * j + 1e-17 * j for j in range(joints)])
    s.tip_position = [0.3, -0.2, 0.1 * tick]
    s.tip_orientation = [1.0, 0.0, 0.0, 0.0]
    s.safe_stop = tick == 19
    return s


def timing(tick):
    m = rrr_msgs.loop_timing_t()
    m.utime, m.tick = 1_700_000_000_000_000 + 1000 * tick, tick
    m.period_us, m.wake_latency_us, m.compute_us = 1000.0, 12.5, 3.25
    m.overruns, m.telemetry_dropped, m.integrator_steps, m.rhs_evals = 0, 0, 7, 17
    return m


@pytest.fixture
def log(tmp_path):
    """Ticks 0-9 one message each, ticks 10-19 in one batch, a timing message
    per tick, a status, a command, a truncated command, a message of a type
    the tools do not know, and a NaN acceleration at tick 3."""
    path = str(tmp_path / "run.lcmlog")
    out = lcm.EventLog(path, "w", overwrite=True)
    t_us = 5_000_000
    originals = {"RRR_STATE": [], "RRR_TIMING": [], "RRR_STATUS": [], "RRR_COMMAND": []}
    events = []
    for k in range(10):
        s = state(k)
        if k == 3:
            s.qdd[1] = float("nan")
        events.append(("RRR_STATE", s))
        events.append(("RRR_TIMING", timing(k)))
    batch = rrr_msgs.arm_state_batch_t()
    batch.utime = 1_700_000_000_020_000
    batch.samples = [state(k) for k in range(10, 20)]
    batch.count = len(batch.samples)
    events.append(("RRR_STATE_BATCH", batch))
    for k in range(10, 20):
        events.append(("RRR_TIMING", timing(k)))
    st = rrr_msgs.status_t()
    st.utime, st.tick, st.mode, st.fault, st.command_seq, st.reason = 1_700_000_000_021_000, 20, 3, "", -1, ""
    events.append(("RRR_STATUS", st))
    c = rrr_msgs.command_t()
    c.utime, c.seq, c.kind, c.num_waypoints, c.num_joints = 1_700_000_000_022_000, 7, 1, 1, 3
    c.q, c.duration = [[0.1, -0.2, 0.3]], [1.5]
    events.append(("RRR_COMMAND", c))
    for channel, msg in events:
        out.write_event(t_us, channel, msg.encode())
        if channel == "RRR_STATE_BATCH":
            originals["RRR_STATE"] += [(t_us, s) for s in msg.samples]
        else:
            originals[channel].append((t_us, msg))
        t_us += 1000
    out.write_event(t_us, "RRR_COMMAND", c.encode()[:20])  # truncated
    out.write_event(t_us + 1, "OTHER", b"\x01\x02\x03\x04\x05\x06\x07\x08 not an rrr message")
    out.close()
    return path, originals


def convert(tmp_path, log_path, *args):
    out = str(tmp_path / "run.mcap")
    r = subprocess.run([sys.executable, TOOL, log_path, "--out", out, *args], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return out, r


def read(path):
    with open(path, "rb") as f:
        reader = make_reader(f)
        summary = reader.get_summary()
        messages = {}
        for schema, channel, message in reader.iter_messages():
            messages.setdefault(channel.topic, []).append((schema, channel, message))
    return summary, messages


def plain(value):
    if hasattr(value, "__slots__"):
        return {f: plain(getattr(value, f)) for f in value.__slots__}
    if isinstance(value, (list, tuple)):
        return [plain(v) for v in value]
    if isinstance(value, float) and math.isnan(value):
        return None
    return value


def test_counts_schemas_values_and_times_match_the_lcm_log(tmp_path, log):
    log_path, originals = log
    out, _r = convert(tmp_path, log_path)
    summary, messages = read(out)
    assert sorted(messages) == ["RRR_COMMAND", "RRR_STATE", "RRR_STATUS", "RRR_TIMING"]
    for topic, sent in originals.items():
        got = messages[topic]
        assert len(got) == len(sent), topic  # batches expanded: 20 states
        for (schema, channel, message), (t_us, original) in zip(got, sent, strict=False):
            assert channel.message_encoding == "json" and schema.encoding == "jsonschema"
            data = json.loads(message.data)
            jsonschema.validate(data, json.loads(schema.data))
            assert data == plain(original), f"{topic} values differ"  # floats compared exactly
            assert message.log_time == t_us * 1000
            assert message.publish_time == original.utime * 1000
    assert messages["RRR_STATE"][3][2].data.count(b"null") == 1  # the NaN acceleration
    assert summary.statistics.message_count == 20 + 20 + 1 + 1


def test_schemas_carry_the_units_of_the_lcm_definitions(tmp_path, log):
    out, _ = convert(tmp_path, log[0])
    summary, _ = read(out)
    schemas = {s.name: json.loads(s.data) for s in summary.schemas.values()}
    state_props = schemas["rrr_msgs.arm_state_t"]["properties"]
    assert "rad" in state_props["q"]["description"]
    assert "N m" in state_props["tau"]["description"]
    assert state_props["tip_orientation"]["minItems"] == 4
    assert "microseconds" in schemas["rrr_msgs.loop_timing_t"]["properties"]["compute_us"]["description"]
    # Derived, not written by hand: every field of the generated type is there.
    assert list(state_props) == list(rrr_msgs.arm_state_t.__slots__)


def test_a_malformed_and_an_unknown_message_are_reported_and_the_rest_converted(tmp_path, log):
    out, r = convert(tmp_path, log[0])
    assert "skipped 1 messages on RRR_COMMAND: undecodable" in r.stderr
    assert "skipped 1 messages on OTHER: of unknown type" in r.stderr
    _, messages = read(out)
    assert len(messages["RRR_COMMAND"]) == 1


def test_every_n_decimates_the_per_tick_topics_only_and_channels_selects(tmp_path, log):
    out, _ = convert(tmp_path, log[0], "--every", "5")
    _, messages = read(out)
    assert [json.loads(m.data)["tick"] for _, _, m in messages["RRR_STATE"]] == [0, 5, 10, 15]
    assert len(messages["RRR_TIMING"]) == 4
    assert len(messages["RRR_STATUS"]) == 1 and len(messages["RRR_COMMAND"]) == 1
    out, _ = convert(tmp_path, log[0], "--channels", "RRR_STATUS,RRR_STATE_BATCH")
    _, messages = read(out)
    assert sorted(messages) == ["RRR_STATE", "RRR_STATUS"]
    assert [json.loads(m.data)["tick"] for _, _, m in messages["RRR_STATE"]] == list(range(10, 20))


def test_bad_arguments_are_refused(tmp_path, log):
    r = subprocess.run([sys.executable, TOOL, log[0], "--out", str(tmp_path / "x.mcap"), "--every", "0"],
                       capture_output=True, text=True)
    assert r.returncode == 2 and "--every must be >= 1" in r.stderr
    r = subprocess.run([sys.executable, TOOL, str(tmp_path / "missing.lcmlog"), "--out", str(tmp_path / "x.mcap")],
                       capture_output=True, text=True)
    assert r.returncode != 0 and "cannot read" in r.stderr


def test_the_summary_adds_the_torque_limits_at_the_first_and_last_state(tmp_path, log):
    summary = tmp_path / "summary.json"
    summary.write_text(json.dumps({"torque_limit_nm": [20.0, 10.0, 2.0]}))
    out, _ = convert(tmp_path, log[0], "--summary", str(summary))
    _, messages = read(out)
    limits = messages["RRR_LIMITS"]
    states = messages["RRR_STATE"]
    assert [m.log_time for _, _, m in limits] == [states[0][2].log_time, states[-1][2].log_time]
    for schema, _, m in limits:
        data = json.loads(m.data)
        jsonschema.validate(data, json.loads(schema.data))
        assert data == {"tau_max": [20.0, 10.0, 2.0], "tau_min": [-20.0, -10.0, -2.0]}


def resolve(message, path):
    """`field[i]` or `field` of a decoded JSON message; KeyError/IndexError if absent."""
    field, _, index = path.partition("[")
    value = message[field]
    return value[int(index.rstrip("]"))] if index else value


def test_every_series_of_both_layouts_exists_in_a_converted_run(tmp_path, log):
    summary = tmp_path / "summary.json"
    summary.write_text(json.dumps({"torque_limit_nm": [20.0, 10.0, 2.0]}))
    out, _ = convert(tmp_path, log[0], "--summary", str(summary))
    _, messages = read(out)
    first = {topic: json.loads(m[0][2].data) for topic, m in messages.items()}
    tool = os.path.join(ROOT, "tools", "viewer_layouts.py")
    r = subprocess.run([sys.executable, tool, "--joints", "3", "--out", str(tmp_path)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    fox = common.read_json(tmp_path / "foxglove_layout.json")
    paths = [p["value"] for panel in fox["configById"].values() for p in panel["paths"]]
    assert len(fox["configById"]) == 4 and len(paths) == 3 * 2 + 3 + 3 * 4 + 2
    for p in paths:
        topic, _, field = p.partition(".")
        assert isinstance(resolve(first[topic], field), (int, float)), p
    # PlotJuggler: "topic/field[i]", as its JSON parser flattens a message.
    import xml.etree.ElementTree as ET
    curves = [c.get("name") for c in ET.parse(tmp_path / "plotjuggler_layout.xml").iter("curve")]
    assert sorted(curves) == sorted(p.replace(".", "/", 1) for p in paths)
    for c in curves:
        topic, _, field = c.partition("/")
        assert isinstance(resolve(first[topic], field), (int, float)), c
