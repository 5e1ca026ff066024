"""The shared package of the Python tools (tools/rrr_tools): the PUMA's
drawing kinematics against the C++ model (rrr_model fk), the CSV columns,
the gap finder, and the schema derivation. Run by CTest through pytest."""
import json
import os
import random
import subprocess
import sys

import jsonschema

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "tools"))
import lcmlog_to_csv
from rrr_tools import common, lcm_json

rrr_msgs = common.import_types()
RRR_MODEL = os.path.join(os.environ.get("RRR_BUILD_DIR", os.path.join(ROOT, "build")), "bin", "rrr_model")


def test_the_puma_drawing_passes_through_every_frame_the_cpp_model_computes():
    rng = random.Random(3)
    for _ in range(10):
        q = [rng.uniform(-3, 3) for _ in range(6)]
        r = subprocess.run([RRR_MODEL, "fk", "--robot", "puma560", "--q", ",".join(repr(x) for x in q)],
                           capture_output=True, text=True, check=True)
        fk = json.loads(r.stdout)
        pts = common.puma560_points(q)
        for origin in fk["frames"]:
            assert min(max(abs(a - b) for a, b in zip(origin, p, strict=True)) for p in pts) < 1e-12, origin
        tool = [row[3] for row in fk["T"][:3]]
        assert max(abs(a - b) for a, b in zip(tool, pts[-1], strict=True)) < 1e-12


def test_state_columns_have_one_column_per_joint_and_unit():
    for n, motors in ((3, 0), (6, 0), (3, 3)):
        cols = common.state_columns(n, motors)
        assert len(cols) == 4 + 11 * n + 1 + 2 * motors + 8
        assert f"q{n}_rad" in cols and f"q{n + 1}_rad" not in cols and "tau_cmd1_nm" in cols
        assert "q_true1_rad" in cols and ("theta1_rad" in cols) == (motors > 0)
        s = rrr_msgs.arm_state_t()
        s.num_joints, s.num_motors = n, motors
        for name, _ in common.JOINT_FIELDS:
            setattr(s, name, [0.5] * n)
        s.theta, s.thetad = [0.25] * motors, [0.75] * motors
        s.tip_position, s.tip_orientation = [0.0] * 3, [1.0, 0.0, 0.0, 0.0]
        row = common.state_row(s)
        assert len(row) == len(cols)
        if motors:
            assert row[cols.index("thetad3_rad_s")] == repr(0.75)


def test_missing_ticks_finds_gaps_on_the_publishing_grid():
    assert lcmlog_to_csv.missing_ticks(list(range(10))) == (0, 0, None)
    assert lcmlog_to_csv.missing_ticks([0, 1, 2, 5, 6, 9]) == (4, 2, 3)
    # Every 5th tick published, and the safe-stop sample off the grid: no gap.
    assert lcmlog_to_csv.missing_ticks([*range(0, 100, 5), 103]) == (0, 0, None)
    assert lcmlog_to_csv.missing_ticks([0, 5, 10, 20, 25, 40, 41]) == (3, 2, 15)


def test_schemas_follow_the_generated_types_fixed_and_variable_arrays_and_nesting():
    comments = lcm_json.field_comments()
    batch = lcm_json.json_schema(rrr_msgs.arm_state_batch_t, comments)
    sample = batch["properties"]["samples"]["items"]
    assert sample["title"] == "rrr_msgs.arm_state_t"
    assert sample["properties"]["tip_position"]["minItems"] == 3
    assert "minItems" not in sample["properties"]["q"]  # num_joints long
    cmd = lcm_json.json_schema(rrr_msgs.command_t, comments)
    assert cmd["properties"]["q"]["items"]["type"] == "array"  # [num_waypoints][num_joints]
    s = rrr_msgs.arm_state_t()
    s.num_joints, s.q, s.tip_position, s.tip_orientation = 1, [float("nan")], [0.0] * 3, [1.0, 0.0, 0.0, 0.0]
    for name in ("qd", "q_true", "qd_true", "qdd", "tau_cmd", "tau", "q_des", "qd_des", "qdd_des", "error"):
        setattr(s, name, [0.0])
    plain = lcm_json.to_plain(s)
    assert plain["q"] == [None]
    jsonschema.validate(plain, lcm_json.json_schema(rrr_msgs.arm_state_t, comments))


def test_the_status_csv_names_each_mode_as_status_t_lcm_defines_it(tmp_path):
    import csv
    import re

    import lcm
    # The names and values as written in the message definition, read here
    # from the .lcm text, not from the generated code the converter uses.
    text = common.read_text(os.path.join(ROOT, "lcm_types", "status_t.lcm"))
    defined = {int(v): k for k, v in re.findall(r"const int8_t (\w+) = (\d+);", text)}
    assert sorted(defined.values()) == ["EMERGENCY_STOPPED", "FAULT", "HOLDING", "RUNNING", "STOPPED"]
    modes = [*sorted(defined), 42]  # 42: a value status_t does not define
    log = lcm.EventLog(str(tmp_path / "run.lcmlog"), "w", overwrite=True)
    for k, mode in enumerate(modes):
        s = rrr_msgs.status_t()
        s.utime, s.tick, s.mode, s.command_seq = 1_700_000_000_000_000 + k, k, mode, -1
        log.write_event(s.utime, "RRR_STATUS", s.encode())
    log.close()
    lcmlog_to_csv.convert(str(tmp_path / "run.lcmlog"), str(tmp_path / "csv"), rrr_msgs)
    with open(tmp_path / "csv" / "RRR_STATUS.csv") as f:
        rows = list(csv.DictReader(f))
    assert [int(r["mode"]) for r in rows] == modes  # the number is kept
    assert [r["mode_name"] for r in rows] == [defined[m] for m in modes[:-1]] + ["UNKNOWN_42"]
