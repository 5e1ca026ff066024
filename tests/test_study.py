"""tools/study.py, the robustness study: every scenario of the grid gives a
row (a bad one is reported with its reason, not dropped), the tables and plots
are written, and the figures move the way the physics says. Run by CTest
through pytest; everything under pytest's tmp_path (build/test_tmp)."""
import csv
import json
import os
import subprocess
import sys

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
    p, _ = run_study(tmp_path, "--jobs", "0")
    assert p.returncode == 2 and "--jobs" in p.stderr
    p, _ = run_study(tmp_path, "--duration", "nan")
    assert p.returncode == 2 and "--duration" in p.stderr


def test_the_plots_name_each_axis_with_its_unit_and_never_join_categories(tmp_path, monkeypatch):
    import importlib.util

    import matplotlib.figure
    spec = importlib.util.spec_from_file_location("study", STUDY)
    study = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(study)
    figures = {}
    save = matplotlib.figure.Figure.savefig

    def keep(fig, path, **kw):
        figures[os.path.basename(path)] = fig
        return save(fig, path, **kw)

    monkeypatch.setattr(matplotlib.figure.Figure, "savefig", keep)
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
