#!/usr/bin/env python3
"""Robustness study of computed-torque control, one command.

    .venv/bin/python tools/study.py [--robot puma560|rrr] [--duration S] [--jobs N]
                                    [--out DIR] [--quick] [--scenarios FILE]
                                    [--laws computed_torque,sliding_mode,adaptive]
                                    [--settle-band RAD]

Runs rrr_control offline (deterministic: the same configuration gives the
same numbers) on a grid of plant and controller conditions, one factor at a
time around the shipped configuration, over all cores:

  mass_mismatch  the controller's model of the links, times this (PUMA:
                 controller.model.mass_scale; RRR: controller.model m2, m3, I1, I2)
  payload_kg     a mass the controller does not know (PUMA: on link 6;
                 RRR: added to link 3's mass)
  friction       none | smooth | stick_slip (PUMA: Corke and Armstrong-Helouvry's
                 table; RRR: 0.2 N m Coulomb, 0.05 N m s/rad)
  counts_per_rev motor encoder counts per revolution (0: exact angles)
  delay_ticks    torque applied 0 or 1 tick late
  stiffness      flexible joints, Kj times this (RRR: base Kj = (1e5, 5e4, 2e4);
                 PUMA: (1e5, 2e5, 1e5, 1e4, 1e4, 1e4)), rigid computed torque on
                 the rigid limit, and the composite law ("stiffness_composite")

--laws runs the whole grid once per control law (controller.type), each
with the tuning its loop test uses (LAW_TUNING below); the default is
computed_torque alone. The flexible-joint factor (stiffness) is computed
torque's and the composite law's, and runs for computed_torque only.

For each run: tracking error RMS and max (rad, worst joint), peak torque as a
fraction of its limit (worst joint), the torque's total variation
sum_k |tau_k - tau_k-1| (N m, worst joint: chattering shows here), the
settling time (s: from when on the worst joint's |q - q_d| stays within
--settle-band rad, the true angles where the plant's sensors are imperfect;
"not settled" when the last tick is outside), saturated ticks, friction
events, and the run's status. A run that faults (a joint leaves its limits, the integrator
fails), cannot start, or trips the study itself (an exception: a bad key path
in --scenarios, a summary lacking a figure) is reported with its reason as a
"not run" row, never dropped, and the study goes on.

Writes DIR/study.csv, DIR/study.md and DIR/plots/error_vs_<factor>.png
(rigid and composite control share error_vs_stiffness.png), and with more
than one law DIR/plots/laws_vs_<factor>.png (max error, torque variation,
peak torque, settling time: law against law)
(default DIR: build/study). --scenarios FILE takes a JSON list of extra runs
{"factor": ..., "level": ..., "set": {"key.path": value, ...}}, each with an
optional "law" (default computed_torque) whose tuning its "set" overrides.
Exit code 0 when every scenario ran (faults included), 1 when one could not
be run at all (bad configuration, crash, timeout), 2 for bad arguments.
"""

import argparse
import concurrent.futures
import copy
import csv
import json
import math
import os
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "tools"))

from rrr_tools import common

CONFIGS = {"rrr": "default.json", "puma560": "puma560.json"}

# Flexible joints: base stiffness (N m/rad), damping (N m s/rad) and the
# composite law's gain Kf (N m s/rad) per robot. The RRR's B is the issue's
# (0.05, 0.02, 0.002) kg m^2; the PUMA's B is G^2 Jm (its default).
FLEXIBLE = {
    "rrr": {"stiffness": [1e5, 5e4, 2e4], "damping": [0.5, 0.2, 0.05], "motor_inertia": [0.05, 0.02, 0.002],
            "composite": [5.0, 2.0, 0.2]},
    "puma560": {"stiffness": [1e5, 2e5, 1e5, 1e4, 1e4, 1e4], "damping": [50, 100, 50, 2, 2, 2],
                "composite": [50, 100, 50, 2, 2, 2]},
}

# Each law's tuning per robot: the values its loop test runs (the shipped
# configurations' comments name them). The PUMA's adaptive damping is
# K_D = 20 M^_ii(q0), a 20 1/s bandwidth in s, M^ at the configuration's
# start pose (kg m^2: puma_adaptive_damping asks `rrr_model dynamics`). The keys of
# computed torque's gains are errors for these laws, so they are removed.
LAW_TUNING = {
    "sliding_mode": {
        "rrr": {"lambda": [20.0] * 3, "k": [1.5, 0.5, 0.1], "phi": [0.033, 0.05, 0.04]},
        "puma560": {"lambda": [20.0] * 6, "k": [12.0, 15.0, 6.0, 1.0, 3.0, 0.5],
                    "phi": [0.0056, 0.0045, 0.0103, 0.0098, 0.033, 0.0049]},
    },
    "adaptive": {
        "rrr": {"lambda": [20.0] * 3, "damping": [2.6, 0.6, 0.1], "gamma_relative": 100.0},
        "puma560": {"lambda": [20.0] * 6, "damping": None, "gamma_relative": 100.0},  # damping: see above
    },
}
LAWS = ["computed_torque", *LAW_TUNING]

COLUMNS = ["law", "factor", "level", "status", "reason", "rms_error_rad", "max_error_rad", "peak_torque_fraction",
           "torque_variation_nm", "settling_time_s", "saturated_ticks", "friction_events", "wall_s"]


def set_path(cfg, path, value):
    """cfg[a][b][c] = value for path "a.b.c"; value None removes the key."""
    node = cfg
    keys = path.split(".")
    for k in keys[:-1]:
        node = node.setdefault(k, {})
    if value is None:
        node.pop(keys[-1], None)
    else:
        node[keys[-1]] = value


def law_settings(law, robot, damping_puma=None):
    """The key paths that select a law and its tuning over the shipped
    configuration (computed_torque: none, the shipped law)."""
    if law == "computed_torque":
        return {}
    settings = {"controller.type": law, "controller.natural_frequency": None, "controller.damping_ratio": None}
    for key, value in LAW_TUNING[law][robot].items():
        settings[f"controller.{key}"] = damping_puma if value is None else value
    return settings


def puma_adaptive_damping(exe, q0):
    """K_D = 20 M^_ii(q0) (N m s/rad) for the PUMA's adaptive law, M^ (the
    controller's nominal model) from `rrr_model dynamics` (beside exe) at
    the configuration's start pose q0 (rad)."""
    model = os.path.join(os.path.dirname(exe), "rrr_model")
    zero = ",".join(["0"] * 6)
    q0 = ",".join(repr(float(v)) for v in q0)
    p = subprocess.run([model, "dynamics", "--robot", "puma560", "--q", q0, "--qd", zero, "--tau", zero],
                       capture_output=True, text=True, timeout=60)
    if p.returncode != 0:
        sys.exit(f"study: {model} dynamics failed (exit {p.returncode}): {p.stderr.strip()}")
    m = json.loads(p.stdout)["M"]
    return [20.0 * m[i][i] for i in range(6)]


def settling_time(trace_path, band):
    """The settling time, s: the first sample from which on the worst
    joint's |q - q_d| <= band (rad) to the end of the trace, on the true
    angles where the trace has them. 0 when every sample is inside; NaN
    (not settled) when the last sample is outside, when an error is not
    finite (a non-finite error is outside), or when the trace has no rows."""
    with open(trace_path, newline="") as f:
        rows = csv.reader(f)
        head = next(rows, None)
        if head is None:
            return math.nan
        truth = any(h.endswith("_true_rad") for h in head)
        n = sum(1 for h in head if h.endswith("_des_rad"))
        col = {h: i for i, h in enumerate(head)}
        t_col = col["t_s"]
        q_cols = [col[f"q{i}_true_rad" if truth else f"q{i}_rad"] for i in range(1, n + 1)]
        d_cols = [col[f"q{i}_des_rad"] for i in range(1, n + 1)]
        settled_at, inside = None, False
        for r in rows:
            errors = [float(r[a]) - float(r[b]) for a, b in zip(q_cols, d_cols, strict=True)]
            now_inside = all(abs(e) <= band for e in errors)  # False for NaN: abs(nan) <= band is False
            if now_inside and not inside:
                settled_at = float(r[t_col])
            inside = now_inside
    return settled_at if inside else math.nan


def grid(robot, quick):
    """The one-factor-at-a-time grid: (factor, level, {key path: value})."""
    rrr = robot == "rrr"
    n = 3 if rrr else 6
    runs = []

    def add(factor, level, settings):
        runs.append({"factor": factor, "level": level, "set": settings})

    for s in ([0.8, 1.0, 1.2] if quick else [0.6, 0.8, 0.9, 1.0, 1.1, 1.2, 1.4]):
        if rrr:
            nominal = {"m2": 0.8, "m3": 0.5, "I1": 0.02, "I2": 0.015}
            add("mass_mismatch", s, {"controller.model": {k: v * s for k, v in nominal.items()}})
        else:
            add("mass_mismatch", s, {"controller.model.mass_scale": s})
    for m in ([0.0, 1.0] if quick else [0.0, 0.5, 1.0, 2.0, 4.0]):
        if rrr:
            add("payload_kg", m, {"plant.parameters.m3": 0.5 + m})
        else:
            add("payload_kg", m, {"plant.puma560.payload_kg": m})
    for model in ["none", "smooth", "stick_slip"]:
        friction = {"model": model}
        if rrr and model != "none":
            friction.update({"coulomb_positive": [0.2] * n, "viscous": [0.05] * n, "smooth_velocity": 1e-3})
        add("friction", model, {"plant.friction": friction})
    for counts in ([0, 256] if quick else [0, 16384, 4096, 1024, 256, 64]):
        add("counts_per_rev", counts, {"sensing.counts_per_rev": counts})
    for d in [0, 1]:
        add("delay_ticks", d, {"controller.torque_delay_ticks": d})
    flex = FLEXIBLE[robot]
    for scale in ([1e-1, 1.0] if quick else [1e-2, 1e-1, 1.0, 1e1]):
        for composite in (False, True):
            joints = {"stiffness": [k * scale for k in flex["stiffness"]], "damping": flex["damping"]}
            if "motor_inertia" in flex:
                joints["motor_inertia"] = flex["motor_inertia"]
            settings = {"plant.flexible": joints, "integrator.method": "cvode-bdf"}
            if not rrr:
                settings["integrator.jacobian"] = "difference-quotient"
            if composite:
                settings["controller.motor_velocity_gain"] = flex["composite"]
            add("stiffness_composite" if composite else "stiffness", scale * flex["stiffness"][0], settings)
    return runs


def run_one(exe, base_cfg, scenario, duration, workdir, index, timeout, settle_band):
    cfg = copy.deepcopy(base_cfg)
    for path, value in scenario["set"].items():
        set_path(cfg, path, value)
    set_path(cfg, "loop.duration_s", duration)
    set_path(cfg, "loop.offline", True)
    summary = os.path.join(workdir, f"run{index:03d}_summary.json")
    trace = os.path.join(workdir, f"run{index:03d}_trace.csv")
    set_path(cfg, "output.summary_json", summary)
    set_path(cfg, "output.trace_csv", trace)
    set_path(cfg, "output.trace_every", 1)
    set_path(cfg, "output.progress", False)
    cfg_path = os.path.join(workdir, f"run{index:03d}.json")
    with open(cfg_path, "w") as f:
        json.dump(cfg, f)
    row = {"law": scenario.get("law", "computed_torque"), "factor": scenario["factor"], "level": scenario["level"],
           "status": "", "reason": ""}
    t0 = time.monotonic()
    try:
        p = subprocess.run([exe, "--config", cfg_path, "--quiet"], capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        row.update(status="not run", reason=f"timed out after {timeout} s")
        return row
    row["wall_s"] = round(time.monotonic() - t0, 3)
    if p.returncode not in (0, 1) or not os.path.exists(summary):
        last = (p.stderr.strip().splitlines() or ["no output"])[-1]
        row.update(status="not run", reason=f"exit {p.returncode}: {last}")
        return row
    s = common.read_json(summary)
    limits = s["torque_limit_nm"]
    row.update(
        status="completed" if s["stop_reason"] == "completed" else "fault",
        reason=s["fault"],
        rms_error_rad=max(s["tracking_error_rad"]["rms"]),
        max_error_rad=max(s["tracking_error_rad"]["max"]),
        peak_torque_fraction=max(p_ / lim for p_, lim in zip(s["peak_torque_nm"], limits, strict=True)),
        torque_variation_nm=max(s["torque_total_variation_nm"]),
        # A run that stopped early has not settled, whatever its last samples say.
        settling_time_s=settling_time(trace, settle_band) if s["stop_reason"] == "completed" else math.nan,
        saturated_ticks=s["saturation"]["ticks"],
        friction_events=s["plant_realism"]["friction_events"],
    )
    os.remove(trace)  # 10 s of a 1 kHz PUMA is 6 MB: one at a time per worker
    return row


def run_safe(*args):
    """run_one, with any exception of the study's own (a scenario file's bad
    key path, a summary missing a key) kept as that scenario's row with its
    reason, so that one scenario never aborts the whole study."""
    scenario = args[2]
    try:
        return run_one(*args)
    except Exception as e:
        return {"law": scenario.get("law", "computed_torque"), "factor": scenario.get("factor", "?"),
                "level": scenario.get("level", "?"), "status": "not run",
                "reason": f"study error: {type(e).__name__}: {e}"}


def progress(done, total, failed, t0):
    width = 30
    filled = int(width * done / total)
    elapsed = time.monotonic() - t0
    eta = elapsed / done * (total - done) if done else 0.0
    sys.stderr.write(f"\r[{'#' * filled}{'.' * (width - filled)}] {done}/{total} scenarios, {failed} not completed, "
                     f"{elapsed:.0f} s elapsed, eta {eta:.0f} s ")
    sys.stderr.flush()
    if done == total:
        sys.stderr.write("\n")


def fmt(v, key=None):
    """A table cell; key "settling_time_s" reads NaN as "not settled"."""
    if isinstance(v, float):
        if math.isnan(v) and key == "settling_time_s":
            return "not settled"
        return f"{v:.3g}"
    return str(v)


def write_tables(rows, out):
    with open(os.path.join(out, "study.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=COLUMNS)
        w.writeheader()
        for r in rows:
            w.writerow({c: r.get(c, "") for c in COLUMNS})
    head = ["law", "factor", "level", "status", "RMS error (rad)", "max error (rad)", "peak torque / limit",
            "torque variation (N m)", "settling time (s)", "saturated ticks", "friction events", "reason"]
    keys = ["law", "factor", "level", "status", "rms_error_rad", "max_error_rad", "peak_torque_fraction",
            "torque_variation_nm", "settling_time_s", "saturated_ticks", "friction_events", "reason"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for r in rows:
        lines.append("| " + " | ".join(fmt(r.get(k, ""), k) for k in keys) + " |")
    with open(os.path.join(out, "study.md"), "w") as f:
        f.write("\n".join(lines) + "\n")


# Each factor's level that is the shipped configuration itself (the ideal
# plant): the same run under five names, so the side-by-side table shows it once.
BASELINE_LEVELS = {"mass_mismatch": 1.0, "payload_kg": 0.0, "friction": "none", "counts_per_rev": 0,
                   "delay_ticks": 0}


def compare_laws(rows):
    """With more than one law: the factor levels that every law ran, each
    with every law's row and the smallest finite max error among the
    completed ones (None if none), the grid's baselines folded into one
    "ideal plant" level; and per law how often its max error was that
    smallest one (ties to each). A law that ran one level twice keeps its
    first row, with a warning on stderr. Returns (laws, [(factor, level,
    {law: row}, best)], {law: wins}); ([], [], {}) for one law."""
    laws = list(dict.fromkeys(r.get("law", "computed_torque") for r in rows))
    if len(laws) < 2:
        return [], [], {}
    cells = {}
    for r in rows:
        law = r.get("law", "computed_torque")
        cell = cells.setdefault((r["factor"], r["level"]), {})
        if law in cell:
            print(f"study: {law} ran {r['factor']} = {r['level']} twice; the side-by-side table shows the first",
                  file=sys.stderr)
            continue
        cell[law] = r
    shared, baseline_seen = [], False
    for (factor, level), c in cells.items():
        if len(c) != len(laws):
            continue
        if BASELINE_LEVELS.get(factor, object()) == level:
            if baseline_seen:
                continue
            baseline_seen = True
            factor, level = "ideal plant (each factor's baseline)", "-"
        errs = [e for w in laws if c[w]["status"] == "completed"
                and isinstance(e := c[w].get("max_error_rad"), float) and math.isfinite(e)]
        shared.append((factor, level, c, min(errs) if errs else None))
    wins = dict.fromkeys(laws, 0)
    for _, _, c, best in shared:
        for w in laws:
            wins[w] += best is not None and c[w]["status"] == "completed" and c[w].get("max_error_rad") == best
    return laws, shared, wins


def write_law_table(rows, out):
    """DIR/study_laws.md, with more than one law: a row per factor level that
    every law ran, a column per law: max error (rad, worst joint), then
    settling time (s, or "not settled"); the smallest max error in bold; a
    run that did not complete shows its status. Returns its path or None."""
    laws, shared, wins = compare_laws(rows)
    if not laws:
        return None
    lines = ["| factor | level | " + " | ".join(laws) + " |", "|" + "---|" * (2 + len(laws))]
    for factor, level, c, best in shared:
        cell = []
        for w in laws:
            r = c[w]
            if r["status"] != "completed":
                cell.append(r["status"])
                continue
            err = fmt(r["max_error_rad"])
            err = f"**{err}**" if best is not None and r["max_error_rad"] == best else err
            cell.append(f"{err}, {fmt(r['settling_time_s'], 'settling_time_s')}")
        lines.append(f"| {factor} | {fmt(level)} | " + " | ".join(cell) + " |")
    lines.append("")
    lines.append("Smallest max error (ties to each): " + ", ".join(f"{w} {wins[w]} of {len(shared)}" for w in laws))
    path = os.path.join(out, "study_laws.md")
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")
    return path


# What each factor's axis means, with its unit, and whether its levels are
# numbers on a scale (plotted at their values, joined by lines) or categories
# (friction models, encoder resolutions with 0 = exact, whole ticks: plotted as
# markers at evenly spaced labels, never joined).
AXES = {
    "mass_mismatch": ("controller model's link masses and inertias / the plant's (1 = exact model)", "linear"),
    "payload_kg": ("payload on the last link in the plant, kg (the controller's model has none)", "linear"),
    "friction": ("friction model in the plant (the controller models none)", "categorical"),
    "counts_per_rev": ("motor encoder resolution, counts per revolution (0: exact angles)", "categorical"),
    "delay_ticks": ("torque applied late by this many ticks of the loop", "categorical"),
    "stiffness": ("joint stiffness Kj1 of the flexible joints, N m/rad (the other joints scaled alike)",
                  "log"),
    "boundary_layer": ("sliding mode's boundary layer phi / the tuned phi (0 = pure switching)", "linear"),
}


def plot(rows, out):
    """One figure per factor (DIR/plots/error_vs_<factor>.png): RMS and max
    tracking error (rad, worst joint) against the factor's levels.
    Returns the paths written."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    os.makedirs(os.path.join(out, "plots"), exist_ok=True)
    # One figure per factor; "stiffness_composite" shares the stiffness figure,
    # so rigid and composite control read against each other.
    groups = {}
    for r in rows:
        groups.setdefault(r["factor"].removesuffix("_composite"), []).append(r)
    written = []
    for group, members in groups.items():
        xlabel, scale = AXES.get(group, (f"{group} (a --scenarios factor)", "categorical"))
        if scale != "categorical" and not all(isinstance(r["level"], int | float) for r in members):
            scale = "categorical"  # extra levels that are not numbers
        fig, ax = plt.subplots(figsize=(6.4, 4.0))
        labels = list(dict.fromkeys(fmt(r["level"]) for r in members))
        # One series per (factor, law): rigid against composite, and law against law.
        factors = list(dict.fromkeys((r["factor"], r.get("law", "computed_torque")) for r in members))
        several_laws = len({law for _, law in factors}) > 1
        finite = []
        for n_factor, (factor, law) in enumerate(factors):
            pts = [r for r in members if r["factor"] == factor and r.get("law", "computed_torque") == law]
            if scale == "categorical":
                # Side by side within a category, so that no marker hides another.
                x = [labels.index(fmt(r["level"])) + 0.12 * (n_factor - (len(factors) - 1) / 2) for r in pts]
            else:
                pts.sort(key=lambda r: r["level"])
                x = [r["level"] for r in pts]
            for key, label, marker, line in (("rms_error_rad", "RMS", "o", "-"), ("max_error_rad", "max", "s", "--")):
                name = label
                if several_laws:
                    name += f", {law}" + (" (composite)" if factor.endswith("_composite") else "")
                elif len(factors) > 1:
                    name += ", composite law" if factor.endswith("_composite") else ", rigid computed torque"
                y = [r.get(key, math.nan) for r in pts]
                finite += [v for v in y if isinstance(v, float) and math.isfinite(v) and v > 0]
                ax.plot(x, y, marker=marker, linestyle="none" if scale == "categorical" else line, label=name,
                        color=f"C{(2 * n_factor + (key == 'max_error_rad')) % 10}")
            for xi, r in zip(x, pts, strict=True):
                if r["status"] != "completed":
                    ax.axvline(xi, color="tab:red", alpha=0.3)
                    tag = f"{factor}, {law}" if several_laws else factor
                    ax.annotate(f"{tag}: {r['status']}", (xi, 0.5), xycoords=("data", "axes fraction"), rotation=90,
                                color="tab:red", ha="center", va="center", fontsize=7)
        if scale == "categorical":
            ax.set_xticks(range(len(labels)), labels, rotation=30 if len(labels) > 4 else 0)
            ax.set_xlim(-0.5, len(labels) - 0.5)
        elif scale == "log":
            ax.set_xscale("log")
        if finite:  # a log axis needs a positive value: none when every run failed
            ax.set_yscale("log")
        else:
            ax.text(0.5, 0.9, "no run gave a tracking error", transform=ax.transAxes, ha="center", color="tab:red")
        ax.set_xlabel(xlabel, fontsize=9)
        ax.set_ylabel("tracking error (rad, worst joint)")
        ax.set_title(f"tracking error against {group}")
        ax.grid(True, which="both", alpha=0.3)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=8)
        fig.tight_layout()
        path = os.path.join(out, "plots", f"error_vs_{group}.png")
        fig.savefig(path, dpi=110)
        plt.close(fig)
        written.append(path)
    return written


# The law comparison's panels: (key, axis label, log scale).
LAW_PANELS = [
    ("max_error_rad", "max tracking error (rad, worst joint)", True),
    ("torque_variation_nm", "torque total variation (N m, worst joint)", True),
    ("peak_torque_fraction", "peak torque / limit (worst joint)", False),
    ("settling_time_s", "settling time (s; x: not settled)", False),
]


def plot_laws(rows, out):
    """With more than one law: one figure per factor
    (DIR/plots/laws_vs_<factor>.png), four panels (max error, torque total
    variation, peak torque against its limit, settling time) against the
    factor's levels, one series per law. Levels are categories, drawn side
    by side per law. Returns the paths written."""
    laws = list(dict.fromkeys(r.get("law", "computed_torque") for r in rows))
    if len(laws) < 2:
        return []
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    os.makedirs(os.path.join(out, "plots"), exist_ok=True)
    groups = {}
    for r in rows:
        if not r["factor"].endswith("_composite"):  # the composite law is computed torque's own figure
            groups.setdefault(r["factor"], []).append(r)
    written = []
    for group, members in groups.items():
        if len({r.get("law", "computed_torque") for r in members}) < 2:
            continue  # one law's factor (the flexible joints, a --scenarios factor): its error_vs plot has it
        labels = list(dict.fromkeys(fmt(r["level"]) for r in members))
        fig, axes = plt.subplots(2, 2, figsize=(10.0, 6.4), sharex=True)
        for ax, (key, ylabel, log) in zip(axes.flat, LAW_PANELS, strict=True):
            positive = False
            for n_law, law in enumerate(laws):
                pts = [r for r in members if r.get("law", "computed_torque") == law]
                x = [labels.index(fmt(r["level"])) + 0.15 * (n_law - (len(laws) - 1) / 2) for r in pts]
                y = [r.get(key, math.nan) if r["status"] == "completed" else math.nan for r in pts]
                y = [v if isinstance(v, float | int) else math.nan for v in y]
                positive |= any(math.isfinite(v) and v > 0 for v in y)
                ax.plot(x, y, marker="os^dv"[n_law % 5], linestyle="none", color=f"C{n_law % 10}", label=law)
            if key == "settling_time_s":
                # Not settled (a completed run outside the band at its end): an x above the settled ones.
                top = max([v for r in members if isinstance(v := r.get(key), float) and math.isfinite(v)] + [0.0])
                top = 1.1 * top if top > 0 else 1.0
                for n_law, law in enumerate(laws):
                    xs = [labels.index(fmt(r["level"])) + 0.15 * (n_law - (len(laws) - 1) / 2) for r in members
                          if r.get("law", "computed_torque") == law and r["status"] == "completed"
                          and isinstance(r.get(key), float) and math.isnan(r[key])]
                    if xs:
                        ax.plot(xs, [top] * len(xs), marker="x", linestyle="none", color=f"C{n_law % 10}",
                                label=f"{law}: not settled")
                ax.legend(fontsize=7)
            if log and positive:
                ax.set_yscale("log")
            ax.set_ylabel(ylabel, fontsize=8)
            ax.grid(True, which="both", alpha=0.3)
        for ax in axes[1]:
            ax.set_xticks(range(len(labels)), labels, rotation=30 if len(labels) > 4 else 0)
            ax.set_xlim(-0.5, len(labels) - 0.5)
            ax.set_xlabel(AXES.get(group, (f"{group} (a --scenarios factor)",))[0], fontsize=8)
        axes[0][0].legend(fontsize=8)
        fig.suptitle(f"the control laws against {group}")
        fig.tight_layout()
        path = os.path.join(out, "plots", f"laws_vs_{group}.png")
        fig.savefig(path, dpi=100)
        plt.close(fig)
        written.append(path)
    return written


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--robot", choices=sorted(CONFIGS), default="puma560")
    ap.add_argument("--duration", type=float, default=None, help="s per run (default: the shipped configuration's)")
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1, help="parallel runs (default: all cores)")
    ap.add_argument("--out", default=os.path.join(ROOT, "build", "study"))
    ap.add_argument("--quick", action="store_true", help="two or three levels per factor")
    ap.add_argument("--scenarios", help="JSON file: extra runs [{factor, level, set: {key.path: value}}]")
    ap.add_argument("--exe", default=os.path.join(ROOT, "build", "bin", "rrr_control"))
    ap.add_argument("--timeout", type=float, default=600.0, help="s per run")
    ap.add_argument("--laws", default="computed_torque",
                    help=f"comma-separated control laws, each over the whole grid ({', '.join(LAWS)})")
    ap.add_argument("--settle-band", type=float, default=1e-3,
                    help="rad: the settling time is when |q - q_d| enters this band for good (default 1e-3)")
    args = ap.parse_args()
    laws = [w.strip() for w in args.laws.split(",") if w.strip()]
    unknown = [w for w in laws if w not in LAWS]
    if unknown or not laws:
        ap.error(f"--laws: unknown law {', '.join(unknown) or '(none given)'}; the laws: {', '.join(LAWS)}")
    if len(set(laws)) != len(laws):
        ap.error(f"--laws: a law given twice ({args.laws})")
    if not (math.isfinite(args.settle_band) and args.settle_band > 0):
        ap.error("--settle-band must be a positive number of radians")
    if args.jobs < 1:
        ap.error("--jobs must be >= 1")
    if args.duration is not None and not (math.isfinite(args.duration) and args.duration > 0):
        ap.error("--duration must be a positive number of seconds")
    if not os.access(args.exe, os.X_OK):
        sys.exit(f"study: {args.exe} missing: build first (see README)")
    base = common.read_jsonc(os.path.join(ROOT, "controller", "rrr_control", "config", CONFIGS[args.robot]))
    duration = args.duration if args.duration is not None else base["loop"]["duration_s"]
    extra = []
    if args.scenarios:
        extra = common.read_json(args.scenarios)
        if not isinstance(extra, list) or not all(isinstance(e, dict) and {"factor", "level", "set"} <= e.keys()
                                                  for e in extra):
            sys.exit(f"study: {args.scenarios}: must be a list of {{factor, level, set}} objects")
        for e in extra:
            if e.get("law", "computed_torque") not in LAWS:
                sys.exit(f"study: {args.scenarios}: unknown law {e['law']!r}; the laws: {', '.join(LAWS)}")
    adaptive_puma = args.robot == "puma560" and "adaptive" in laws + [e.get("law") for e in extra]
    damping_puma = puma_adaptive_damping(args.exe, base["plant"]["initial_q"]) if adaptive_puma else None
    scenarios = []
    for law in laws:
        law_set = law_settings(law, args.robot, damping_puma)
        for sc in grid(args.robot, args.quick):
            if law != "computed_torque" and sc["factor"].startswith("stiffness"):
                continue  # the flexible-joint factor is computed torque's and the composite law's
            scenarios.append({"law": law, "factor": sc["factor"], "level": sc["level"],
                              "set": {**law_set, **sc["set"]}})
    for e in extra:  # an extra run may name its law: the law's tuning first, then its own keys
        law = e.get("law", "computed_torque")
        scenarios.append({**e, "law": law, "set": {**law_settings(law, args.robot, damping_puma), **e["set"]}})
    os.makedirs(args.out, exist_ok=True)
    rows = [None] * len(scenarios)
    failed = 0
    t0 = time.monotonic()
    print(f"study: {len(scenarios)} scenarios of {duration:g} s on the {args.robot} ({', '.join(laws)}), "
          f"{args.jobs} at a time",
          file=sys.stderr)
    with tempfile.TemporaryDirectory(dir=args.out) as work, \
            concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as pool:
        futures = {pool.submit(run_safe, args.exe, base, s, duration, work, i, args.timeout, args.settle_band): i
                   for i, s in enumerate(scenarios)}
        progress(0, len(scenarios), 0, t0)
        for done, fut in enumerate(concurrent.futures.as_completed(futures), start=1):
            i = futures[fut]
            rows[i] = fut.result()
            failed += rows[i]["status"] != "completed"
            progress(done, len(scenarios), failed, t0)
    write_tables(rows, args.out)
    law_table = write_law_table(rows, args.out)
    plots = plot(rows, args.out) + plot_laws(rows, args.out)
    not_run = [r for r in rows if r["status"] == "not run"]
    faults = [r for r in rows if r["status"] == "fault"]
    print(f"study: {len(rows)} scenarios in {time.monotonic() - t0:.0f} s: {len(rows) - len(faults) - len(not_run)} "
          f"completed, {len(faults)} faulted, {len(not_run)} not run")
    for r in faults + not_run:
        print(f"  {r['status']}: {r['factor']} = {r['level']}" + (f" ({r['law']})" if len(laws) > 1 else "") +
              f": {r['reason']}")
    if law_table:
        table_laws, shared, wins = compare_laws(rows)
        for law in table_laws:
            mine = [r for r in rows if r["law"] == law]
            unsettled = sum(1 for r in mine if r["status"] == "completed" and math.isnan(r.get("settling_time_s", 0.0)))
            print(f"study: {law}: smallest max error in {wins[law]} of {len(shared)} shared levels; "
                  f"not settled in {unsettled} of {len(mine)} runs")
    print(f"study: wrote {os.path.join(args.out, 'study.csv')}, study.md" +
          (", study_laws.md" if law_table else "") + f" and {len(plots)} plots in {os.path.join(args.out, 'plots')}")
    return 1 if not_run else 0


if __name__ == "__main__":
    sys.exit(main())
