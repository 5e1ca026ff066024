"""tools/study.py, the robustness study: every scenario of the grid gives a
row (a bad one is reported with its reason, not dropped), the tables and plots
are written, and the figures move the way the physics says. Run by CTest
through pytest; everything under pytest's tmp_path (build/test_tmp)."""
import csv
import json
import math
import os
import subprocess
import sys

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BUILD = os.environ.get("RRR_BUILD_DIR", os.path.join(ROOT, "build"))
STUDY = os.path.join(ROOT, "tools", "study.py")


def run_study(tmp_path, *extra):
    out = tmp_path / "study"
    p = subprocess.run([sys.executable, STUDY, "--robot", "rrr", "--quick", "--duration", "3", "--jobs", "2",
                        "--out", str(out), "--exe", os.path.join(BUILD, "bin", "rrr_control"), *extra],
                       capture_output=True, text=True, timeout=600)
    return p, out


def test_the_quick_grid_reports_every_scenario_and_a_bad_one_with_its_reason(tmp_path):
    extra = tmp_path / "extra.json"
    extra.write_text(json.dumps([
        {"factor": "bad", "level": "delay 5", "set": {"controller.torque_delay_ticks": 5}},
        {"factor": "bad", "level": "ok", "set": {}},
        # A key path through a number: set_path raises inside the study itself.
        {"factor": "bad", "level": "raises", "set": {"loop.duration_s.x": 1}},
    ]))
    p, out = run_study(tmp_path, "--scenarios", str(extra))
    assert p.returncode == 1, p.stderr  # one scenario could not be run at all
    with open(out / "study.csv") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == 16 + 3
    bad = next(r for r in rows if r["level"] == "delay 5")
    assert bad["status"] == "not run"
    assert "controller.torque_delay_ticks" in bad["reason"]
    assert "not run: bad = delay 5" in p.stdout
    raised = next(r for r in rows if r["level"] == "raises")
    assert raised["status"] == "not run" and raised["reason"].startswith("study error: TypeError"), raised
    assert "not run: bad = raises: study error" in p.stdout
    assert "19/19 scenarios" in p.stderr  # the progress bar reached the end
    md = (out / "study.md").read_text()
    assert md.count("\n") == 2 + 19
    plots = sorted(os.listdir(out / "plots"))
    assert plots == sorted(f"error_vs_{f}.png" for f in ("mass_mismatch", "payload_kg", "friction", "counts_per_rev",
                                                          "delay_ticks", "stiffness", "bad"))
    assert all((out / "plots" / name).stat().st_size > 10_000 for name in plots)
    by = {(r["factor"], r["level"]): r for r in rows}

    def err(factor, level):
        return float(by[(factor, level)]["max_error_rad"])

    # The perfect model tracks best; a 20 % mismatch either way costs 100x.
    assert err("mass_mismatch", "0.8") > 100 * err("mass_mismatch", "1.0")
    assert err("mass_mismatch", "1.2") > 100 * err("mass_mismatch", "1.0")
    # Unknown friction, coarse encoders and a tick of delay each cost tracking.
    assert err("friction", "stick_slip") > 100 * err("friction", "none")
    assert int(by[("friction", "stick_slip")]["friction_events"]) > 0
    assert err("counts_per_rev", "256") > 10 * err("counts_per_rev", "0")
    assert err("delay_ticks", "1") > 5 * err("delay_ticks", "0")
    # On lightly damped elastic joints the composite law beats rigid computed torque.
    assert err("stiffness_composite", "10000.0") < err("stiffness", "10000.0") / 100
    # Deterministic: the same configuration gives the same number.
    assert by[("bad", "ok")]["max_error_rad"] == by[("mass_mismatch", "1.0")]["max_error_rad"]
    # No temporary configurations are left behind.
    assert sorted(os.listdir(out)) == ["plots", "study.csv", "study.md"]


def test_an_exception_in_every_scenario_still_gives_the_table_with_each_reason(tmp_path):
    # A stand-in for rrr_control that writes a summary lacking every figure:
    # reading it raises KeyError in the study, for each of the 16 scenarios.
    exe = tmp_path / "fake_rrr_control"
    exe.write_text(f"#!{sys.executable}\nimport json, sys\n"
                   "cfg = json.load(open(sys.argv[sys.argv.index('--config') + 1]))\n"
                   "json.dump({'stop_reason': 'completed'}, open(cfg['output']['summary_json'], 'w'))\n")
    exe.chmod(0o755)
    out = tmp_path / "study"
    p = subprocess.run([sys.executable, STUDY, "--robot", "rrr", "--quick", "--duration", "0.1", "--jobs", "2",
                        "--out", str(out), "--exe", str(exe)], capture_output=True, text=True, timeout=120)
    assert p.returncode == 1, p.stderr  # scenarios not run
    assert "Traceback" not in p.stderr, p.stderr
    with open(out / "study.csv") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == 16
    for r in rows:
        assert r["status"] == "not run" and r["reason"] == "study error: KeyError: 'torque_limit_nm'", r
    assert p.stdout.count("not run: ") == 16
    assert (out / "study.md").read_text().count("\n") == 2 + 16


def test_bad_arguments_exit_2_naming_them(tmp_path):
    # The messages, not the flag's name alone (argparse's usage line names every flag).
    p, _ = run_study(tmp_path, "--jobs", "0")
    assert p.returncode == 2 and "--jobs must be >= 1" in p.stderr
    p, _ = run_study(tmp_path, "--duration", "nan")
    assert p.returncode == 2 and "--duration must be a positive" in p.stderr
    p, _ = run_study(tmp_path, "--laws", "computed_torque,lqr")
    assert p.returncode == 2 and "--laws: unknown law lqr" in p.stderr
    p, _ = run_study(tmp_path, "--laws", "adaptive,adaptive")
    assert p.returncode == 2 and "--laws: a law given twice" in p.stderr
    p, _ = run_study(tmp_path, "--settle-band", "0")
    assert p.returncode == 2 and "--settle-band must be a positive" in p.stderr


@pytest.fixture
def saved_figures(monkeypatch):
    """Every figure the study saves, by file name, kept for inspection."""
    import matplotlib.figure
    figures = {}
    save = matplotlib.figure.Figure.savefig

    def keep(fig, path, **kw):
        figures[os.path.basename(path)] = fig
        return save(fig, path, **kw)

    monkeypatch.setattr(matplotlib.figure.Figure, "savefig", keep)
    return figures


def test_the_plots_name_each_axis_with_its_unit_and_never_join_categories(tmp_path, saved_figures):
    study = load_study()
    figures = saved_figures
    rows = []
    for factor, levels in (("stiffness", [1e3, 1e4]), ("stiffness_composite", [1e3, 1e4]),
                           ("friction", ["none", "smooth", "stick_slip"]), ("mass_mismatch", [0.8, 1.0, 1.2])):
        for k, level in enumerate(levels):
            rows.append({"factor": factor, "level": level, "status": "completed", "reason": "",
                         "rms_error_rad": 1e-4 * (k + 1), "max_error_rad": 3e-4 * (k + 1)})
    rows.append({"factor": "friction", "level": "bad", "status": "not run", "reason": "x"})
    study.plot(rows, str(tmp_path))
    ax = {name: fig.axes[0] for name, fig in figures.items()}
    assert sorted(ax) == ["error_vs_friction.png", "error_vs_mass_mismatch.png", "error_vs_stiffness.png"]
    assert "joint stiffness Kj1 of the flexible joints, N m/rad" in ax["error_vs_stiffness.png"].get_xlabel()
    assert ax["error_vs_stiffness.png"].get_xscale() == "log"
    assert "/ the plant's (1 = exact model)" in ax["error_vs_mass_mismatch.png"].get_xlabel()
    assert "friction model in the plant" in ax["error_vs_friction.png"].get_xlabel()
    for a in ax.values():
        assert a.get_ylabel() == "tracking error (rad, worst joint)"
    # Friction models are categories: markers only, no line between them (the
    # failed level's red marker line is unlabelled).
    lines = [ln for ln in ax["error_vs_friction.png"].get_lines() if not ln.get_label().startswith("_")]
    assert len(lines) == 2 and all(ln.get_linestyle() == "None" for ln in lines)
    # Stiffness is a scale: rigid and composite, RMS and max, each a line through its values.
    lines = [ln for ln in ax["error_vs_stiffness.png"].get_lines() if not ln.get_label().startswith("_")]
    assert len(lines) == 4 and all(ln.get_linestyle() != "None" for ln in lines)
    assert all(list(ln.get_xdata()) == [1e3, 1e4] for ln in lines)


def load_study():
    import importlib.util
    spec = importlib.util.spec_from_file_location("study", STUDY)
    study = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(study)
    return study


def test_the_settling_time_is_when_the_worst_joint_enters_the_band_for_good(tmp_path):
    study = load_study()
    trace = tmp_path / "trace.csv"
    # Two joints; joint 2's error leaves the 1e-3 band at t = 0.1, comes back,
    # leaves it again at t = 0.3 and is inside from t = 0.4 on: the settling
    # time is 0.4, the first sample inside for good (not the first inside).
    head = "t_s,tick,q1_rad,q2_rad,qd1_rad_s,qd2_rad_s,tau1_nm,tau2_nm,q1_des_rad,q2_des_rad,safe_stop\n"
    rows = [(0.0, 0.0), (0.1, -2e-3), (0.2, 5e-4), (0.3, 2e-3), (0.4, -9e-4), (0.5, 1e-4)]
    trace.write_text(head + "".join(f"{t},{k},0.5,{0.1 + e},0,0,0,0,0.5,0.1,0\n" for k, (t, e) in enumerate(rows)))
    assert study.settling_time(str(trace), 1e-3) == 0.4
    assert study.settling_time(str(trace), 3e-3) == 0.0  # never outside
    assert math.isnan(study.settling_time(str(trace), 5e-5))  # the last row is outside: not settled
    # A non-finite error (a diverged state) is outside the band, wherever it is in the row.
    trace.write_text(head + "0.0,0,0.5,0.1,0,0,0,0,0.5,0.1,0\n0.1,1,nan,0.1,0,0,0,0,0.5,0.1,1\n")
    assert math.isnan(study.settling_time(str(trace), 1e-3))
    trace.write_text(head + "0.0,0,0.5,0.1,0,0,0,0,0.5,0.1,0\n0.1,1,0.5,nan,0,0,0,0,0.5,0.1,1\n")
    assert math.isnan(study.settling_time(str(trace), 1e-3))
    trace.write_text(head)  # no rows: nothing settled
    assert math.isnan(study.settling_time(str(trace), 1e-3))
    # With the true angles in the trace, they are what counts, not the measured ones.
    head_true = head.replace(",safe_stop", ",q1_true_rad,q2_true_rad,qd1_true_rad_s,qd2_true_rad_s,safe_stop")
    trace.write_text(head_true + "0.0,0,9,9,0,0,0,0,0.5,0.1,0.5,0.1,0,0,0\n0.1,1,9,9,0,0,0,0,0.5,0.1,0.5,0.1,0,0,0\n")
    assert study.settling_time(str(trace), 1e-3) == 0.0


def test_the_laws_side_by_side_move_as_the_theory_says(tmp_path):
    study = load_study()
    smc = study.LAW_TUNING["sliding_mode"]["rrr"]
    extra = tmp_path / "extra.json"
    extra.write_text(json.dumps([
        {"law": "sliding_mode", "factor": "boundary_layer", "level": 0.0, "set": {"controller.phi": [0.0] * 3}},
        {"law": "sliding_mode", "factor": "boundary_layer", "level": 1.0, "set": {}},
    ]))
    p, out = run_study(tmp_path, "--laws", "computed_torque,sliding_mode,adaptive", "--scenarios", str(extra))
    assert p.returncode == 0, p.stderr
    with open(out / "study.csv") as f:
        rows = list(csv.DictReader(f))
    # 16 computed-torque runs; the other laws skip the 4 flexible-joint ones.
    assert len(rows) == 16 + 12 + 12 + 2
    assert not any(r["factor"].startswith("stiffness") for r in rows if r["law"] != "computed_torque")
    assert all(r["status"] == "completed" for r in rows), [r for r in rows if r["status"] != "completed"]
    by = {(r["law"], r["factor"], r["level"]): r for r in rows}

    def fig(law, factor, level, key="max_error_rad"):
        return float(by[(law, factor, level)][key])

    # Sliding mode: once on the boundary layer |s_i| <= phi_i, |e_i| <= phi_i / lambda_i
    # (Slotine and Li 1991, 7.2); a 20 % mass error stays within the tightest
    # joint's bound (measured 9.1e-4 rad against 1.65e-3).
    bound = min(phi / lam for phi, lam in zip(smc["phi"], smc["lambda"], strict=True))
    for level in ("0.8", "1.2"):
        assert fig("sliding_mode", "mass_mismatch", level) < bound
        assert fig("computed_torque", "mass_mismatch", level) > bound  # computed torque alone does not hold it
    # Adaptive: a 20 % mass error costs computed torque 27x the RMS error of the
    # adaptive law here (0.013 against 4.8e-4 rad); asked for 10x. Adaptation
    # brings the error into the 1 mrad band for good (measured at 0.17 s; asked
    # before 1 s, 6x margin); computed torque never does.
    assert fig("adaptive", "mass_mismatch", "0.8", "rms_error_rad") < fig("computed_torque", "mass_mismatch", "0.8",
                                                                          "rms_error_rad") / 10
    assert 0 < fig("adaptive", "mass_mismatch", "0.8", "settling_time_s") < 1.0
    assert math.isnan(fig("computed_torque", "mass_mismatch", "0.8", "settling_time_s"))
    assert fig("computed_torque", "mass_mismatch", "1.0", "settling_time_s") == 0.0  # the exact model: always inside
    # Chattering: with phi = 0 the switching term -k sign(s) flips every tick, so the
    # torque's total variation is near 2 k_1 per tick on joint 1, the largest k
    # (3 s at 1 kHz: 2 x 1.5 x 3000 = 9000 N m; measured 9.08e3). The boundary layer
    # takes it down to the trajectory's own variation (2.91 N m, as computed torque's).
    rate_hz = 1000.0
    chatter = 2 * max(smc["k"]) * 3.0 * rate_hz
    assert abs(fig("sliding_mode", "boundary_layer", "0.0", "torque_variation_nm") - chatter) < 0.05 * chatter
    assert fig("sliding_mode", "boundary_layer", "1.0", "torque_variation_nm") < chatter / 1000
    # The laws' rows are in the table and the figures share one plot per factor.
    md = (out / "study.md").read_text()
    assert md.count("| adaptive | mass_mismatch |") == 3 and md.count("not settled") > 0
    # The side-by-side table: one row per level that all three laws ran: the
    # quick grid's 12 rigid-joint levels, of which 5 are the baseline (mass
    # 1.0, payload 0, friction none, 0 counts, 0 ticks: one run) and shown
    # once, so 8; the boundary layer is sliding mode's alone. The smallest
    # max error in bold, one per row here (no ties).
    laws_md = (out / "study_laws.md").read_text().splitlines()
    assert laws_md[0] == "| factor | level | computed_torque | sliding_mode | adaptive |"
    table = [ln for ln in laws_md[2:] if ln.startswith("| ")]
    assert len(table) == 8 and all(ln.count("**") == 2 for ln in table)
    assert sum(ln.startswith("| ideal plant") for ln in table) == 1
    row_08 = next(ln for ln in table if ln.startswith("| mass_mismatch | 0.8 |"))
    assert row_08.split(" | ")[2].endswith("not settled") and "**" not in row_08.split(" | ")[2]
    # The win counts, from study.csv by hand: per shared level (the baseline
    # once), the law with the smallest max error.
    levels = {}
    for r in rows:
        if (r["factor"], r["level"]) in {("payload_kg", "0.0"), ("friction", "none"), ("counts_per_rev", "0"),
                                         ("delay_ticks", "0")}:
            continue  # the baseline, counted once at mass_mismatch 1.0
        levels.setdefault((r["factor"], r["level"]), {})[r["law"]] = float(r["max_error_rad"])
    expect = dict.fromkeys(("computed_torque", "sliding_mode", "adaptive"), 0)
    for errs in levels.values():
        if len(errs) == 3:
            expect[min(errs, key=errs.get)] += 1
    assert sum(expect.values()) == 8
    assert laws_md[-1] == "Smallest max error (ties to each): " + ", ".join(f"{w} {n} of 8" for w, n in expect.items())
    for law, n in expect.items():
        assert f"study: {law}: smallest max error in {n} of 8 shared levels" in p.stdout
        assert sum(ln.split(" | ")[2 + list(expect).index(law)].startswith("**") for ln in table) == n
    factors = ("mass_mismatch", "payload_kg", "friction", "counts_per_rev", "delay_ticks")
    alone = ("stiffness", "boundary_layer")  # one law each: an error_vs plot, no laws_vs
    assert sorted(os.listdir(out / "plots")) == sorted([f"error_vs_{f}.png" for f in factors + alone] +
                                                       [f"laws_vs_{f}.png" for f in factors])
    assert all((out / "plots" / f"laws_vs_{f}.png").stat().st_size > 20_000 for f in factors)


def test_the_law_plots_have_a_panel_per_figure_and_mark_runs_that_did_not_settle(tmp_path, saved_figures):
    study = load_study()
    figures = saved_figures
    rows = []
    for n, law in enumerate(("computed_torque", "adaptive")):
        for k, level in enumerate((0.8, 1.0)):
            rows.append({"law": law, "factor": "mass_mismatch", "level": level, "status": "completed", "reason": "",
                         "max_error_rad": 1e-3 * (k + 1), "torque_variation_nm": 60.0 + n,
                         "peak_torque_fraction": 0.2, "settling_time_s": math.nan if law == "computed_torque" else 0.5})
    assert study.plot_laws([r for r in rows if r["law"] == "adaptive"], str(tmp_path)) == []  # one law: no figure
    assert [os.path.basename(p) for p in study.plot_laws(rows, str(tmp_path))] == ["laws_vs_mass_mismatch.png"]
    axes = figures["laws_vs_mass_mismatch.png"].axes
    assert [a.get_ylabel() for a in axes] == [label for _, label, _ in study.LAW_PANELS]
    settle = axes[3]
    marks = {ln.get_label(): ln for ln in settle.get_lines()}
    # Computed torque never settled: two x marks above adaptive's 0.5 s; adaptive's drawn at 0.5.
    assert list(marks["computed_torque: not settled"].get_ydata()) == [0.55, 0.55]
    assert list(marks["adaptive"].get_ydata()) == [0.5, 0.5]
    assert "adaptive: not settled" not in marks
    assert axes[0].get_yscale() == "log" and axes[2].get_yscale() == "linear"


def test_the_puma_laws_run_with_their_tuning_and_the_adaptive_damping_from_the_model(tmp_path):
    # The PUMA's path, which the RRR runs above do not take: its sliding-mode
    # tuning and its adaptive K_D = 20 M^_ii(q0), asked of rrr_model. A smoke
    # test: the damping is positive, the wrist's far below the shoulder's (M^
    # is dominated by the big links and rotors), and every run completes.
    study = load_study()
    damping = study.puma_adaptive_damping(os.path.join(BUILD, "bin", "rrr_control"), [0.0] * 6)
    assert len(damping) == 6 and all(d > 0 for d in damping)
    assert max(damping[3:]) < min(damping[:3]) / 2  # measured: 85, 136, 24 against 4.1, 3.6, 4.1 N m s/rad
    out = tmp_path / "study"
    p = subprocess.run([sys.executable, STUDY, "--robot", "puma560", "--quick", "--duration", "0.5", "--jobs", "2",
                        "--laws", "sliding_mode,adaptive", "--out", str(out),
                        "--exe", os.path.join(BUILD, "bin", "rrr_control")],
                       capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stderr
    with open(out / "study.csv") as f:
        rows = list(csv.DictReader(f))
    assert {r["law"] for r in rows} == {"sliding_mode", "adaptive"}
    assert all(r["status"] == "completed" for r in rows), [r for r in rows if r["status"] != "completed"]
