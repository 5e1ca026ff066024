"""The shared package of the Python tools (tools/rrr_tools): the arm drawn
from the messages' frame origins (plot_run, the Foxglove scene), the CSV columns,
the gap finder, and the schema derivation. Run by CTest through pytest."""
import json
import math
import os
import subprocess
import sys
import warnings

import jsonschema
import numpy as np
import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "tools"))
import lcmlog_to_csv
import lcmlog_to_mcap
from rrr_tools import common, lcm_json

rrr_msgs = common.import_types()


def test_state_columns_have_one_column_per_joint_and_unit():
    for n, motors, frames, measured, sliding, observer in ((3, 0, 3, 0, 0, 0), (6, 0, 8, 8, 6, 6), (3, 3, 3, 3, 3, 0),
                                                           (7, 0, 9, 0, 0, 7)):
        cols = common.state_columns(n, motors, frames, sliding, observer)
        # utime, tick, t, num_joints; 11 joint fields; num_motors, 2 motor fields; num_sliding, s; num_disturbance,
        # r and its true value; tip pose (7); desired tip (3); num_frames and 3 per frame, twice (at q_true, at q);
        # safe_stop.
        estimates = 1 + sliding + 1 + 2 * observer
        assert len(cols) == 4 + 11 * n + 1 + 2 * motors + estimates + 7 + 3 + 2 * (1 + 3 * frames) + 1
        assert f"q{n}_rad" in cols and f"q{n + 1}_rad" not in cols and "tau_cmd1_nm" in cols
        assert "q_true1_rad" in cols and ("theta1_rad" in cols) == (motors > 0)
        assert f"frame{frames - 1}_z_m" in cols and f"frame{frames}_x_m" not in cols and cols[-1] == "safe_stop"
        s = rrr_msgs.arm_state_t()
        s.num_joints, s.num_motors = n, motors
        for name, _ in common.JOINT_FIELDS:
            setattr(s, name, [0.5] * n)
        s.theta, s.thetad = [0.25] * motors, [0.75] * motors
        s.num_sliding, s.sliding = sliding, [-0.125] * sliding
        s.num_disturbance, s.disturbance, s.disturbance_true = observer, [1.5] * observer, [2.5] * observer
        assert common.state_columns_of(s, frames) == cols
        s.tip_position, s.tip_orientation = [0.0] * 3, [1.0, 0.0, 0.0, 0.0]
        s.tip_position_des = [0.1, 0.2, 0.3]
        s.num_frames, s.frame_origins = frames, [[k, 10.0 * k, -1.0 * k] for k in range(frames)]
        s.num_frames_measured = measured
        s.frame_origins_measured = [[-k, 2.0 * k, 3.0 * k] for k in range(measured)]
        row = common.state_row(s, frames)
        assert len(row) == len(cols)
        if motors:
            assert row[cols.index("thetad3_rad_s")] == repr(0.75)
        assert (f"sliding{n}_rad_s" in cols) == (sliding > 0) and (f"disturbance_true{n}_nm" in cols) == (observer > 0)
        if sliding:
            assert row[cols.index(f"sliding{n}_rad_s")] == repr(-0.125)
        if observer:
            assert row[cols.index("disturbance1_nm")] == repr(1.5)
            assert row[cols.index(f"disturbance_true{n}_nm")] == repr(2.5)
        last = frames - 1
        assert [row[cols.index(f"frame{last}_{c}_m")] for c in "xyz"] == [repr(x) for x in s.frame_origins[last]]
        assert row[cols.index("tip_des_y_m")] == repr(0.2)
        # Measured frames: the message's, or empty cells while q equals q_true (none in the message).
        want = [repr(x) for x in s.frame_origins_measured[last]] if measured else ["", "", ""]
        assert [row[cols.index(f"frame{last}_measured_{c}_m")] for c in "xyz"] == want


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


# --- tools/plot_run.py, on logs rrr_control writes itself through LCM's file
# provider (file://...?mode=w: every message, no network, no loss).

BUILD = os.environ.get("RRR_BUILD_DIR", os.path.join(ROOT, "build"))
CONFIG_DIR = os.path.join(ROOT, "controller", "rrr_control", "config")


def logged_run(tmp, config, duration, *extra):
    log, summary = str(tmp / "run.lcmlog"), str(tmp / "summary.json")
    subprocess.run([os.path.join(BUILD, "bin", "rrr_control"), "--config", os.path.join(CONFIG_DIR, config),
                    "--duration", str(duration), "--quiet", "--lcm-url", f"file://{log}?mode=w",
                    "--summary", summary, *extra], check=True, capture_output=True, timeout=60)
    return log, summary


@pytest.fixture(scope="module")
def rrr_run(tmp_path_factory):
    # 2.5 s: past the default trajectory's first waypoint (q = (0.8, 0.2, 1.5) at t = 2 s).
    return logged_run(tmp_path_factory.mktemp("rrr_run"), "default.json", 2.5)


@pytest.fixture
def figures(monkeypatch):
    """plot_run with every figure it saves (PNG or GIF) kept for inspection."""
    import plot_run
    kept = {}
    save, write_gif = plot_run.save, plot_run.write_gif

    def keep(fig, out, name, fmt, **kw):
        kept[name] = fig
        return save(fig, out, name, fmt, **kw)

    def keep_gif(fig, draw, frames, path, fps, **kw):
        kept["gif"] = fig
        return write_gif(fig, draw, frames, path, fps, **kw)

    monkeypatch.setattr(plot_run, "save", keep)
    monkeypatch.setattr(plot_run, "write_gif", keep_gif)
    return plot_run, kept


def test_the_torque_fraction_panel_peaks_at_the_summarys_peak_torque_over_its_limit(rrr_run, figures, tmp_path):
    plot_run, kept = figures
    log, summary = rrr_run
    d = plot_run.read_log(log, rrr_msgs)
    s = plot_run.settings(summary, d["joints"])
    plot_run.plot_torques(d, str(tmp_path), "png", s["limits"])
    j = common.read_json(summary)
    panel = kept["torques"].axes[-1]
    assert panel.get_ylabel() == "|applied| / limit"
    lines = {ln.get_label().split(":")[0]: ln for ln in panel.get_lines() if not ln.get_label().startswith("_")}
    assert list(lines.get("limit").get_ydata()) == [1.0, 1.0]  # the limit line is on the panel's scale
    for i, (peak, limit) in enumerate(zip(j["peak_torque_nm"], j["torque_limit_nm"], strict=True)):
        # The loop's own peak of |applied torque| (summary), against the panel's maximum.
        assert max(lines[f"joint {i + 1}"].get_ydata()) == pytest.approx(peak / limit, rel=1e-12)
    assert "red: limits" not in kept["torques"]._suptitle.get_text()


def test_timing_p99_is_the_summarys_bin_computed_from_the_log_alone(rrr_run):
    import plot_run
    log, summary = rrr_run
    d = plot_run.read_log(log, rrr_msgs)
    j = common.read_json(summary)
    for key, skey in (("latency_us", "wake_latency_us"), ("compute_us", "compute_us")):
        for p, name in ((50, "p50_bin"), (99, "p99_bin"), (99.9, "p99_9_bin")):
            assert plot_run.bin_percentile(d[key], p) == pytest.approx(tuple(j[skey][name]), rel=1e-12), (key, p)


def test_the_tip_path_marks_the_waypoint_reached_and_draws_desired_over_actual(rrr_run, figures, tmp_path):
    plot_run, kept = figures
    log, summary = rrr_run
    d = plot_run.read_log(log, rrr_msgs)
    plot_run.plot_tip(d, str(tmp_path), "png", plot_run.settings(summary, d["joints"]))
    ax = kept["tip_path"].axes[0]
    by = {ln.get_label(): ln for ln in ax.get_lines()}
    assert by["desired tip"].get_zorder() > by["actual tip"].get_zorder()
    assert ax.get_xlabel() == "x (m)" and ax.get_ylabel() == "y (m, up)"
    wp = by["waypoints reached (desired)"]
    assert len(wp.get_xdata()) == 1  # one waypoint reached in 2.5 s
    k = int(np.argmin(np.abs(d["t"] - 2.0)))
    # At the waypoint the loop's own tip position (C++ kinematics, in the log) is where the marker is.
    assert abs(wp.get_xdata()[0] - d["tip"][k, 0]) < 1e-3 and abs(wp.get_ydata()[0] - d["tip"][k, 1]) < 1e-3
    # No time text on the drawing to overlap (only the waypoint's number): the instants are in the legend.
    assert [t.get_text() for t in ax.texts] == ["1"] and sum(lab.startswith("arm at t = ") for lab in by) == 6


def test_the_rrr_gif_has_axes_and_a_title_and_the_pumas_stays_small(rrr_run, figures, tmp_path):
    from PIL import Image
    plot_run, kept = figures
    log, summary = rrr_run
    d = plot_run.read_log(log, rrr_msgs)
    path = plot_run.animate(d, str(tmp_path), plot_run.settings(summary, 3))
    ax = kept["gif"].axes[0]
    assert ax.get_xlabel() == "x (m)" and ax.get_ylabel() == "y (m, up)" and "RRR" in ax.get_title()
    with Image.open(path) as im:
        assert im.size == (500, 500) and im.n_frames == 63  # 2.5 s at 25 frames/s: ticks 0, 40, ..., 2480
    log, summary = logged_run(tmp_path, "puma560.json", 2.0)
    d = plot_run.read_log(log, rrr_msgs)
    path = plot_run.animate(d, str(tmp_path), plot_run.settings(summary, 6))
    with Image.open(path) as im:
        assert im.n_frames == 25 and im.size == (320, 320)  # 2 s at 12.5 frames/s, 64 dpi
    # Measured: 0.112 MB for these 2 s (0.48 MB for the demo's 10 s, which was
    # 4.4 MB before); bound 0.15 MB, a 34 % margin.
    assert os.path.getsize(path) < 150_000, os.path.getsize(path)


def test_the_animation_keeps_real_time_when_messages_are_lost():
    import plot_run
    dt = 1.0 / 1000  # t = tick * (1 / rate), as the loop computes it (not tick / rate: they differ in the last bit)
    # 3 s at 1 kHz, ticks 0..2999; 12.5 frames/s is a frame every 80 ticks: 38 frames (ticks 0..2960).
    ticks = np.arange(3000)
    full = plot_run.animation_frames({"t": ticks * dt}, 12.5)
    assert [k for k, _ in full] == list(range(0, 2961, 80))
    # 200 samples lost in transport (ticks 1000..1199) and 5 scattered: the
    # same 38 frames at the same times; within the gap the arm is held at the
    # last sample before it (tick 999), and the label says so.
    kept = np.array([t for t in ticks if not 1000 <= t < 1200 and t not in (7, 81, 1500, 2000, 2960)])
    d = {"t": kept * dt}
    frames = plot_run.animation_frames(d, 12.5)
    assert [T for _, T in frames] == [T for _, T in full]
    shown = [int(kept[k]) for k, _ in frames]
    assert shown[12:16] == [960, 999, 999, 1200]  # frames at 0.96, 1.04, 1.12, 1.20 s
    assert shown[25] == 1999 and shown[37] == 2959  # ticks 2000 and 2960 lost: the sample just before
    assert all(s_ == 80 * j for j, s_ in enumerate(shown) if j not in (13, 14, 25, 37))  # every other frame on time
    assert plot_run.frame_label(d, frames[14][0], frames[14][1], 12.5) == "t = 1.12 s (no data since 0.999 s)"
    assert plot_run.frame_label(d, frames[13][0], frames[13][1], 12.5) == "t = 1.04 s"  # 41 ms stale: within a frame
    assert plot_run.frame_label(d, frames[3][0], frames[3][1], 12.5) == "t = 0.24 s"
    # The first tick lost: the clock starts at the first sample received (tick 1),
    # and frames fall on ticks 1, 81, ...; the last 100 lost: it ends at tick 2899.
    first = plot_run.animation_frames({"t": ticks[1:] * dt}, 12.5)
    assert [int(ticks[1:][k]) for k, _ in first] == list(range(1, 2962, 80))
    last = plot_run.animation_frames({"t": ticks[:2900] * dt}, 12.5)
    assert [int(k) for k, _ in last] == list(range(0, 2881, 80))
    # A log decimated to 20 Hz (lcm.publish_every = 50) has lost nothing: no "no data" label.
    sparse = {"t": ticks[::50] * dt}
    assert all("no data" not in plot_run.frame_label(sparse, k, T, 12.5) for k, T in
               plot_run.animation_frames(sparse, 12.5))


def test_a_log_out_of_tick_order_is_read_in_tick_order_with_each_tick_once(rrr_run, tmp_path, capsys):
    import lcm
    import plot_run
    log, _ = rrr_run
    dec = common.decoders(rrr_msgs)
    events = [(e.timestamp, e.channel, e.data) for e in lcm.EventLog(log, "r")]
    state = [i for i, (_, _, data) in enumerate(events) if dec.get(data[:8], ("",))[0] == "state"]
    # As UDP may deliver them: two state messages swapped, one twice.
    a, b, c = state[10], state[11], state[20]
    shuffled = list(events)
    shuffled[a], shuffled[b] = events[b], events[a]
    shuffled.insert(c + 1, events[c])
    out = lcm.EventLog(str(tmp_path / "shuffled.lcmlog"), "w", overwrite=True)
    for ts, ch, data in shuffled:
        out.write_event(ts, ch, data)
    out.close()
    d0 = plot_run.read_log(log, rrr_msgs)
    d = plot_run.read_log(str(tmp_path / "shuffled.lcmlog"), rrr_msgs)
    assert list(d["tick"]) == list(d0["tick"]) and np.array_equal(d["q"], d0["q"]) and np.array_equal(d["t"], d0["t"])
    assert "samples put in tick order (1 repeated ticks dropped)" in capsys.readouterr().err


# --- The arm as the tools draw it: the messages' frame origins, nothing computed.

def states_of(log):
    import lcm
    dec = common.decoders(rrr_msgs)
    out = []
    for e in lcm.EventLog(log, "r"):
        k = dec.get(e.data[:8])
        if k and k[0] == "state":
            out.append(k[1](e.data))
        elif k and k[0] == "state_batch":
            out += list(k[1](e.data).samples)
    return out


@pytest.fixture(scope="module")
def puma_run(tmp_path_factory):
    return logged_run(tmp_path_factory.mktemp("puma_run"), "puma560.json", 1.0)


@pytest.mark.parametrize("which", ["rrr", "puma"])
def test_plot_run_draws_the_arm_through_the_messages_frame_origins(which, rrr_run, puma_run, figures, tmp_path):
    plot_run, kept = figures
    log, summary = rrr_run if which == "rrr" else puma_run
    states = states_of(log)
    d = plot_run.read_log(log, rrr_msgs)
    assert len(states) == len(d["t"]) > 100
    # The RRR's origins lie in z = 0 (its vertical plane): 2-D; the PUMA's do not: 3-D.
    assert d["planar"] == (which == "rrr")
    for k in (0, len(states) // 3, len(states) - 1):
        want = [list(p) for p in states[k].frame_origins]
        assert len(want) == (3 if which == "rrr" else 8)
        assert plot_run.arm_points(d, k).tolist() == want
    # The drawn tip paths are the messages' tip_position_des and tip_position.
    des, tip = plot_run.tip_paths(d)
    assert des.tolist() == [list(m.tip_position_des) for m in states]
    assert tip.tolist() == [list(m.tip_position) for m in states]
    # And the figure: the six arms drawn are the frame origins of the six snapshot ticks.
    plot_run.plot_tip(d, str(tmp_path), "png", plot_run.settings(summary, d["joints"]))
    ax = kept["tip_path"].axes[0]
    arms = [ln for ln in ax.get_lines() if ln.get_label().startswith("arm at t = ")]
    assert len(arms) == 6
    for ln, k in zip(arms, plot_run.snapshot_ticks(d), strict=True):
        want = np.asarray(states[k].frame_origins)
        if which == "rrr":
            assert np.array_equal(np.column_stack(ln.get_data()), want[:, :2])
        else:
            assert np.array_equal(np.column_stack(ln.get_data_3d()), want)


def test_the_rrr_plot_circle_is_its_reach_from_the_drawn_links(rrr_run):
    import plot_run
    d = plot_run.read_log(rrr_run[0], rrr_msgs)
    j = common.read_json(rrr_run[1])
    # The summary's link lengths (the plant's parameters), not the tool's: L2 + L3.
    p = j["plant_parameters"]
    assert d["reach"] == pytest.approx(p["L2"] + p["L3"], rel=1e-12)


def test_the_foxglove_scene_is_the_messages_frame_origins(rrr_run, puma_run):
    import foxglove_bridge
    for log in (rrr_run[0], puma_run[0]):
        states = states_of(log)
        for m in (states[0], states[len(states) // 2], states[-1]):
            scene = foxglove_bridge.scene_update(m)
            ents = {e["id"]: e for e in scene["entities"]}
            pts = [[p["x"], p["y"], p["z"]] for p in ents["arm"]["lines"][0]["points"]]
            assert pts == [list(p) for p in m.frame_origins]
            assert [[s["pose"]["position"][c] for c in "xyz"] for s in ents["arm"]["spheres"]] == pts
            # Ideal sensors: no measured frames in the message, so no measured arm, and its deletion.
            assert m.num_frames_measured == 0 and "arm_measured" not in ents
            assert scene["deletions"][0]["id"] == "arm_measured"
        # A message with measured frames gets them drawn as "arm_measured".
        m = states[-1]
        m.num_frames_measured = m.num_frames
        m.frame_origins_measured = [[x + 0.01 for x in p] for p in m.frame_origins]
        ents = {e["id"]: e for e in foxglove_bridge.scene_update(m)["entities"]}
        assert [[p["x"], p["y"], p["z"]] for p in ents["arm_measured"]["lines"][0]["points"]] == \
            m.frame_origins_measured


def test_the_sliding_variable_and_the_observers_estimate_and_truth_reach_the_log_csv_and_plots(tmp_path, figures):
    """The PUMA under sliding mode with smooth friction in the plant, a
    friction feed-forward 20 % low (scale 0.8: what the model lacks is 0.2 f,
    part of the truth through f^) and the observer's estimate fed forward,
    logged through LCM's file provider: the CSV carries s, r and the true
    unmodelled torque, r follows that truth (the publisher's own derivation),
    s is the law's and stays in the boundary layer, and plot_run draws both."""
    import csv
    plot_run, kept = figures
    cfg = common.read_jsonc(os.path.join(CONFIG_DIR, "puma560.json"))
    cfg["plant"]["friction"] = {"model": "smooth"}  # the PUMA's sourced table, unknown to the controller
    ctl = cfg["controller"]
    for key in ("natural_frequency", "damping_ratio"):
        ctl.pop(key)
    ctl.update({"type": "sliding_mode", "lambda": [20.0] * 6, "k": [12.0, 15.0, 6.0, 1.0, 3.0, 0.5],
                "phi": [0.0056, 0.0045, 0.0103, 0.0098, 0.033, 0.0049], "observer": {"gain": [500.0] * 6},
                "disturbance_feedforward": True, "friction_compensation": {"scale": 0.8}})
    path = tmp_path / "puma_sliding_observer.json"
    path.write_text(json.dumps(cfg))
    log, summary = logged_run(tmp_path, str(path), 1.5, "--offline")  # offline: no sample dropped
    lcmlog_to_csv.convert(log, str(tmp_path / "csv"), rrr_msgs)
    with open(tmp_path / "csv" / "RRR_STATE_BATCH.csv") as f:  # offline: batched states
        rows = list(csv.DictReader(f))
    assert len(rows) == 1500  # every tick, none lost through the file provider
    assert {r["num_sliding"] for r in rows} == {"6"} and {r["num_disturbance"] for r in rows} == {"6"}
    miss = sum((float(r[f"disturbance{i}_nm"]) - float(r[f"disturbance_true{i}_nm"])) ** 2
               for r in rows[1:] for i in range(1, 7))
    truth = sum(float(r[f"disturbance_true{i}_nm"]) ** 2 for r in rows[1:] for i in range(1, 7))
    # The truth is the friction f^ misses, -(f - f^) = -0.2 f, r lagging it
    # by 1 / K_O = 2 ms. Measured: RMS(true) 2.58 N m, RMS(r - true) /
    # RMS(true) = 8.3e-3; bound 0.05 (6x). A truth the publisher leaves unset
    # (no observer model) is 0; one without f^ is -f, ratio 0.8 (tried); r of the wrong sign 2.
    truth_rms = math.sqrt(truth / (len(rows) * 6))
    miss_ratio = math.sqrt(miss / truth) if truth > 0 else math.inf  # an all-zero truth fails below, not here
    warnings.warn(f"truth RMS {truth_rms:.3g} N m, RMS(r - true) / RMS(true) {miss_ratio:.3g}",
                  stacklevel=1)  # the figures, in pytest's summary (ctest -V)
    assert truth_rms > 1.0
    assert miss_ratio < 0.05
    d = plot_run.read_log(log, rrr_msgs)
    assert d["sliding"].shape == d["disturbance"].shape == d["disturbance_true"].shape == (1500, 6)
    # s on the CSV is the law's: inside the boundary layer phi on every joint once it has slid in.
    phi = ctl["phi"]
    late = [r for r in rows if float(r["t_s"]) >= 0.5]
    s_phi_ratio = max(abs(float(r[f"sliding{i + 1}_rad_s"])) / phi[i] for r in late for i in range(6))
    # s as the law defines it from the CSV's own columns, with its Lambda of
    # 20 1/s (to rounding): a wrong Lambda or sign shows here.
    worst = max(abs(float(r[f"sliding{i}_rad_s"]) - ((float(r[f"qd{i}_rad_s"]) - float(r[f"qd_des{i}_rad_s"]))
                                                     + 20.0 * (float(r[f"q{i}_rad"]) - float(r[f"q_des{i}_rad"]))))
                for r in rows for i in range(1, 7))
    s_max = max(abs(float(r[f"sliding{i}_rad_s"])) for r in rows for i in range(1, 7))
    warnings.warn(f"s: max |s - definition| {worst:.3g}, max |s| {s_max:.3g} rad/s, "
                  f"max |s| / phi from 0.5 s {s_phi_ratio:.3g}", stacklevel=1)
    assert worst < 1e-12
    assert s_max > 1e-6  # measured 3.2e-5 rad/s (the run starts on the reference at rest)
    # Measured: max |s| / phi from 0.5 s on 5.9e-4 (without the feed-forward
    # the friction, up to 30 N m against k = 12, drives s to 965 phi); bound 3e-3 (5x).
    assert s_phi_ratio < 3e-3
    s = plot_run.settings(summary, d["joints"])
    plot_run.plot_sliding(d, str(tmp_path), "png", s["summary"])
    plot_run.plot_disturbance(d, str(tmp_path), "png")
    assert {"sliding", "disturbance"} <= set(kept)
    # MCAP (what Foxglove and PlotJuggler read): the same fields, schema and values.
    from mcap.reader import make_reader
    lcmlog_to_mcap.convert(log, str(tmp_path / "run.mcap"), rrr_msgs)
    with open(tmp_path / "run.mcap", "rb") as f:
        states = [(sc, json.loads(m.data)) for sc, ch, m in make_reader(f).iter_messages() if ch.topic == "RRR_STATE"]
    assert len(states) == 1500
    schema = json.loads(states[0][0].data)
    assert {"sliding", "disturbance", "disturbance_true"} <= set(schema["properties"])
    last = states[-1][1]
    assert last["num_disturbance"] == 6
    assert last["disturbance_true"] == [float(rows[-1][f"disturbance_true{i}_nm"]) for i in range(1, 7)]
    bands = [p for p in kept["sliding"].axes[0].patches]  # the layer |s| <= phi, drawn from the summary
    assert len(bands) == 1


def test_the_adaptive_laws_estimates_reach_the_csv_the_mcap_and_a_convergence_plot(tmp_path, figures):
    """puma560_adaptive_payload.json logged through LCM's file provider: the
    parameter channel carries theta^ every 10 ms and once after the last
    tick; the CSV's last row is the summary's final estimate and its truth
    the summary's plant value (the 4 kg payload on Armstrong's 0.09 kg link
    6), the table Gamma as the file names it; the MCAP carries the same
    values; plot_run draws one panel per adapted parameter and the
    projection count. Under plant friction the truth is empty and the
    reason is given."""
    import csv
    plot_run, kept = figures
    log, summary = logged_run(tmp_path, "puma560_adaptive_payload.json", 3.0, "--offline")  # deterministic
    lcmlog_to_csv.convert(log, str(tmp_path / "csv"), rrr_msgs)
    with open(tmp_path / "csv" / "RRR_PARAMETERS.csv") as f:
        rows = list(csv.DictReader(f))
    with open(tmp_path / "csv" / "RRR_PARAMETERS_table.csv") as f:
        table = {r["symbol"]: r for r in csv.DictReader(f)}
    assert len(rows) == 301  # ticks 0, 10, ..., 2990, then 2999 after the last tick
    assert [int(r["tick"]) for r in rows] == [*range(0, 3000, 10), 2999]
    assert [r["run_ended"] for r in rows] == ["0"] * 300 + ["1"]
    adaptation = common.read_json(summary)["adaptation"]
    by_symbol = {common.parameter_symbol_unit(p["name"]): p for p in adaptation["parameters"]}
    assert len(by_symbol) == 72 == len(table)
    for (symbol, unit), p in by_symbol.items():
        assert float(rows[-1][f"{symbol}_hat_{unit}"]) == p["final"]  # the summary's, to the bit (repr)
        assert float(rows[-1][f"{symbol}_true_{unit}"]) == p["plant"]
        assert float(table[symbol]["start"]) == p["initial"]
    assert int(rows[-1]["projection_ticks"]) == adaptation["projection_ticks"] > 0
    # The truth by hand: Armstrong's link 6 (0.09 kg, centre of mass 0.032 m
    # along z, I_c = diag(1.5e-4, 1.5e-4, 4e-5) kg m^2) with a 4 kg point at
    # 0.1 m along z; first moments m r, inertias about the frame's origin by
    # the parallel-axis theorem, I = I_c + m (|r|^2 1 - r r^T).
    truth = {"m_6_true_kg": 0.09 + 4.0, "mr_x_6_true_kgm": 0.0, "mr_z_6_true_kgm": 0.09 * 0.032 + 4.0 * 0.1,
             "Ixx_6_true_kgm2": 1.5e-4 + 0.09 * 0.032**2 + 4.0 * 0.1**2,
             "Iyy_6_true_kgm2": 1.5e-4 + 0.09 * 0.032**2 + 4.0 * 0.1**2, "Izz_6_true_kgm2": 4e-5,
             "Ixy_6_true_kgm2": 0.0}
    for column, value in truth.items():
        assert float(rows[-1][column]) == pytest.approx(value, abs=1e-12), column
    assert float(table["m_6"]["gamma"]) == 5000.0 and float(table["Izz_6"]["gamma"]) == 0.5
    assert float(table["m_5"]["gamma"]) == 0.0
    # Where the estimates are at 3 s, as the READMEs quote them (offline runs
    # are bit-reproducible): m_6 +0.18 %, mr_z_6 -13.7 %, Ixx_6 -16.2 %,
    # Iyy_6 -9.9 %; bounds +-1 point around each. The goal for the
    # mass is 5 % by the end of the shipped trajectory.
    def off(symbol_unit):
        return 100.0 * (float(rows[-1][f"{symbol_unit[0]}_hat_{symbol_unit[1]}"]) /
                        float(rows[-1][f"{symbol_unit[0]}_true_{symbol_unit[1]}"]) - 1.0)
    errors = {s: off(s) for s in (("m_6", "kg"), ("mr_z_6", "kgm"), ("Ixx_6", "kgm2"), ("Iyy_6", "kgm2"))}
    warnings.warn(f"theta^ at 3 s, % off the plant: {errors}; projection on {adaptation['projection_ticks']} ticks",
                  stacklevel=1)
    assert -0.82 < errors[("m_6", "kg")] < 1.18
    assert -14.7 < errors[("mr_z_6", "kgm")] < -12.7
    assert -17.2 < errors[("Ixx_6", "kgm2")] < -15.2
    assert -10.9 < errors[("Iyy_6", "kgm2")] < -8.9
    assert 2400 < adaptation["projection_ticks"] < 2800  # measured 2589
    assert float(rows[0]["m_6_hat_kg"]) < 0.2  # after one tick, still near the start (0.09 kg)
    # MCAP: the same messages and values.
    from mcap.reader import make_reader
    lcmlog_to_mcap.convert(log, str(tmp_path / "run.mcap"), rrr_msgs)
    with open(tmp_path / "run.mcap", "rb") as f:
        msgs = [(sc, json.loads(m.data)) for sc, ch, m in make_reader(f).iter_messages()
                if ch.topic == "RRR_PARAMETERS"]
    assert len(msgs) == 301
    import lcm
    sizes = {len(e.data) for e in lcm.EventLog(log, "r") if e.channel == "RRR_PARAMETERS"}
    assert sizes == {3688}  # the PUMA's 72 parameters, as lcm_types/README.md gives it
    jsonschema.validate(msgs[-1][1], json.loads(msgs[-1][0].data))
    assert msgs[-1][1]["theta_hat"][50] == float(rows[-1]["m_6_hat_kg"])
    # The convergence plot: ten adapted parameters and the projection count.
    d = plot_run.read_log(log, rrr_msgs)
    assert d["parameters"]["theta_hat"].shape == (301, 72)
    assert plot_run.plot_parameters(d, str(tmp_path), "png")
    axes = [ax for ax in kept["parameters"].axes if ax.get_visible()]
    assert len(axes) == 11
    assert axes[0].get_title().startswith("m_6: 4.") and "% of plant" in axes[0].get_title()
    assert axes[-1].get_title() == f"projection acted on {adaptation['projection_ticks']} ticks"

    # With friction in the plant the truth is not what theta^ converges to: empty cells, and why.
    cfg = common.read_jsonc(os.path.join(CONFIG_DIR, "puma560_adaptive_payload.json"))
    cfg["plant"]["friction"] = {"model": "smooth"}
    path = tmp_path / "friction.json"
    path.write_text(json.dumps(cfg))
    log, _ = logged_run(tmp_path, str(path), 0.1)
    lcmlog_to_csv.convert(log, str(tmp_path / "csv_friction"), rrr_msgs)
    with open(tmp_path / "csv_friction" / "RRR_PARAMETERS.csv") as f:
        rows = list(csv.DictReader(f))
    with open(tmp_path / "csv_friction" / "RRR_PARAMETERS_table.csv") as f:
        table = list(csv.DictReader(f))
    assert len(rows) == 11 and rows[-1]["m_6_true_kg"] == "" and rows[-1]["m_6_hat_kg"] != ""
    assert {r["truth_note"] for r in table} == {"plant friction is not in the plant's model parameters"}


# --- the planner's telemetry (plan_t) in plot_run and the Foxglove bridge, on
# rrr_control's own log of the shipped RRR planner demo (offline: the same
# run each time).

@pytest.fixture(scope="module")
def planner_run(tmp_path_factory):
    return logged_run(tmp_path_factory.mktemp("planner_run"), "rrr_planner.json", 3.0, "--offline")


def plans_of(log):
    import lcm
    dec = common.decoders(rrr_msgs)
    return [k[1](e.data) for e in lcm.EventLog(log, "r") if (k := dec.get(e.data[:8])) and k[0] == "plan"]


def test_each_plan_starts_at_the_logged_tip_of_the_state_it_was_solved_from(planner_run):
    """Every solve is on the log as plan_t, and its predicted tool path starts
    where the state stream says the tip was at the tick it answers (ideal
    sensors: the solve starts at the measured state)."""
    log, summary = planner_run
    plans, states = plans_of(log), {s.tick: s for s in states_of(log)}
    j = common.read_json(summary)
    assert len(plans) == j["planner"]["solves"] == 60  # 3 s at 20 Hz
    assert [p.solve_index for p in plans] == list(range(60))
    for p in plans:
        assert p.accepted and p.num_nodes == 21 and p.num_joints == 3
        tip = states[p.answers_tick].tip_position
        assert max(abs(a - b) for a, b in zip(p.tool_path[0], tip, strict=True)) < 1e-9, p.answers_tick
        assert p.t0 == pytest.approx(p.answers_tick * 1e-3, abs=1e-12)
        # The shipped file's sphere (rrr_planner.json), which does not move.
        assert [list(c) for c in p.obstacle_center] == [[0.45, 0.45, 0.0]] and list(p.obstacle_radius) == [0.08]
        assert list(p.goal) == [1.2, 1.9, 0.5]


def test_the_tip_path_draws_the_planners_sphere_and_predicted_paths(planner_run, figures, tmp_path):
    plot_run, kept = figures
    log, summary = planner_run
    d = plot_run.read_log(log, rrr_msgs)
    assert len(d["plans"]) == 60
    plot_run.plot_tip(d, str(tmp_path), "png", plot_run.settings(summary, d["joints"]))
    ax = kept["tip_path"].axes[0]
    spheres = [p for p in ax.patches if p.get_label() == "obstacle (plan_t)"]
    assert len(spheres) == 1  # one sphere that never moves: drawn once
    assert tuple(spheres[0].center) == (0.45, 0.45) and spheres[0].radius == 0.08
    predicted = [ln for ln in ax.get_lines() if ln.get_linestyle() == ":"]
    assert len(predicted) == 6  # one per snapshot instant
    plans = plans_of(log)
    for ln, k in zip(predicted, plot_run.snapshot_ticks(d), strict=True):
        # The plan followed at that instant: the latest solved at or before it.
        p = [p for p in plans if p.t0 <= d["t"][k]][-1]
        assert list(ln.get_xdata()) == [x for x, _, _ in p.tool_path]


def test_the_gif_draws_the_sphere_and_the_latest_predicted_path_in_each_frame(planner_run, figures, tmp_path):
    from PIL import Image
    plot_run, kept = figures
    log, summary = planner_run
    d = plot_run.read_log(log, rrr_msgs)
    path = plot_run.animate(d, str(tmp_path), plot_run.settings(summary, 3))
    ax = kept["gif"].axes[0]
    from matplotlib.patches import Circle
    # The last frame drawn: the sphere and the last plan's path.
    assert [(tuple(c.center), c.radius) for c in ax.patches if isinstance(c, Circle)] == [((0.45, 0.45), 0.08)]
    last = plans_of(log)[-1]
    green = [ln for ln in ax.get_lines() if ln.get_linestyle() == ":"]
    assert len(green) == 1 and list(green[0].get_xdata()) == [x for x, _, _ in last.tool_path]
    with Image.open(path) as im:
        assert im.n_frames == 75  # 3 s at 25 frames/s


def test_the_foxglove_scene_draws_the_plans_spheres_and_predicted_path(planner_run):
    import foxglove_bridge
    log, _ = planner_run
    p = plans_of(log)[10]
    ents = {e["id"]: e for e in foxglove_bridge.plan_scene(p)["entities"]}
    s = ents["obstacles"]["spheres"]
    assert [[x["pose"]["position"][c] for c in "xyz"] for x in s] == [[0.45, 0.45, 0.0]]
    assert s[0]["size"] == {"x": 0.16, "y": 0.16, "z": 0.16}  # the diameter, 2 r
    pts = [[q["x"], q["y"], q["z"]] for q in ents["plan_path"]["lines"][0]["points"]]
    assert pts == [list(q) for q in p.tool_path]
    # A refused plan has no path: the scene keeps the last one (no plan_path entity, no deletion).
    p.accepted, p.num_nodes, p.q, p.qd, p.tool_path = False, 0, [], [], []
    scene = foxglove_bridge.plan_scene(p)
    assert [e["id"] for e in scene["entities"]] == ["obstacles"] and scene["deletions"] == []


def test_each_solve_is_a_row_of_the_plan_csv_and_a_message_of_the_mcap(planner_run, tmp_path):
    import csv

    import lcmlog_to_csv
    import lcmlog_to_mcap
    log, _ = planner_run
    plans = plans_of(log)
    counts, unknown, malformed, _ = lcmlog_to_csv.convert(log, str(tmp_path / "csv"), rrr_msgs)
    assert counts["RRR_PLAN"] == 60 and "RRR_PLAN" not in unknown and not malformed
    with open(tmp_path / "csv" / "RRR_PLAN.csv") as f:
        rows = list(csv.DictReader(f))
    assert [int(r["solve_index"]) for r in rows] == list(range(60))
    for r, p in zip(rows, plans, strict=True):
        assert [float(x) for x in r["final_q_rad"].split()] == list(p.q[-1])
        assert r["obstacles_m"] == "0.45 0.45 0.0 0.08" and r["status"] == p.status
    topics, skipped = lcmlog_to_mcap.convert(log, str(tmp_path / "run.mcap"), rrr_msgs)
    assert topics["RRR_PLAN"] == 60 and not skipped
