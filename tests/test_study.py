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
    ]))
    p, out = run_study(tmp_path, "--scenarios", str(extra))
    assert p.returncode == 1, p.stderr  # one scenario could not be run at all
    with open(out / "study.csv") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == 16 + 2
    bad = next(r for r in rows if r["level"] == "delay 5")
    assert bad["status"] == "not run"
    assert "controller.torque_delay_ticks" in bad["reason"]
    assert "not run: bad = delay 5" in p.stdout
    assert "18/18 scenarios" in p.stderr  # the progress bar reached the end
    md = (out / "study.md").read_text()
    assert md.count("\n") == 2 + 18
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


def test_bad_arguments_exit_2_naming_them(tmp_path):
    p, _ = run_study(tmp_path, "--jobs", "0")
    assert p.returncode == 2 and "--jobs" in p.stderr
    p, _ = run_study(tmp_path, "--duration", "nan")
    assert p.returncode == 2 and "--duration" in p.stderr
