#!/usr/bin/env python3
"""Plots an rrr_control run from its LCM log, or live from the bus.

From a log (PNG, or SVG with --format svg), into --out DIR, for any number
of joints (the messages' num_joints):
  joints.png          q_i against q_des_i (true and measured where they differ)
  tracking_error.png  q_des - q per joint
  torques.png         commanded and applied torque, and |applied| / limit per
                      joint (how close each comes to its limit)
  tip_path.png        the tip's path, desired over actual, each waypoint reached
                      marked, the arm drawn at six instants from the
                      messages' frame origins: in its plane (2-D) when every
                      origin lies in z = 0 (the RRR arm), else in 3-D; with
                      the planner (plan_t on the log), the obstacles where
                      they were at those instants and the tool path each
                      instant's plan predicted
  timing.png          histograms of wake latency and compute time, deadline marked,
                      p99 as the summary defines it (its 2 % bin)
  sliding.png         (sliding_mode, adaptive: num_sliding > 0) the sliding
                      variable s = e' + Lambda e per joint, the boundary layer
                      +-phi marked when the summary gives it
  disturbance.png     (controller.observer: num_disturbance > 0) the
                      observer's estimate r per joint over the true torque it
                      estimates (disturbance_true), and the estimate's error
  parameters.png      (controller.type adaptive: parameter_estimate_t on the
                      log) each adapted parameter's estimate theta^ against
                      the plant's true value (when the plant has one) and its
                      start, and the ticks on which the projection acted
  arm.gif             (with --gif) an animation of the arm at its true angles
                      (the messages' frame origins): 25 frames/s, 500 px in
                      2-D; 12.5 frames/s, 320 px in 3-D; with the planner,
                      the obstacles and the latest plan's predicted tool path
                      in each frame

  plot_run.py LOG [--out DIR] [--summary rrr_control_summary.json] [--format png|svg] [--gif]
  plot_run.py --live [--window 5] [--duration S] [--until-stop] [--out DIR]   (LCM_DEFAULT_URL or --lcm-url)

The robot's name and torque limits come from the run's summary JSON when
given (defaults: the RRR arm for 3 joints, limits 20, 10, 2 N m; else
limits unknown). The arm's geometry comes from the messages alone (their
frame_origins and tip_position_des): this tool computes no kinematics. In live mode
without a display, the rolling window is written to DIR/live.png every redraw.
"""
import argparse
import json
import os
import sys
import time

# rrr_tools first: importing it re-runs the tool under the project's .venv
# (rrr_tools/__init__.py), before matplotlib is looked for.
from rrr_tools import common  # isort: split

import matplotlib

if not os.environ.get("DISPLAY"):
    matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

STATE_FIELDS = ["q", "qd", "q_true", "tau_cmd", "tau", "q_des", "qd_des", "error"]
# Present only with some laws or an observer (num_sliding, num_disturbance > 0).
OPTIONAL_FIELDS = ["sliding", "disturbance", "disturbance_true"]


def read_log(path, rrr_msgs):
    import lcm
    dec = common.decoders(rrr_msgs)
    rows = {k: [] for k in [*STATE_FIELDS, *OPTIONAL_FIELDS, "t", "tick", "tip", "tip_des", "frames"]}
    lat, comp, period = [], [], None
    params = []  # parameter_estimate_t messages (the adaptive law)
    plans = []   # plan_t messages (the planner), as plan_record()s
    skipped = 0

    def add(m):
        rows["t"].append(m.t)
        rows["tick"].append(m.tick)
        rows["tip"].append(list(m.tip_position))
        rows["tip_des"].append(list(m.tip_position_des))
        rows["frames"].append(common.arm_points(m))  # the arm as the loop's model placed it at q_true
        for k in (*STATE_FIELDS, *OPTIONAL_FIELDS):
            rows[k].append(list(getattr(m, k)))

    for event in lcm.EventLog(path, "r"):
        kind = dec.get(event.data[:8])
        if not kind:
            continue
        try:
            msg = kind[1](event.data)
        except Exception:  # truncated or corrupt message: skip it, keep the rest, and say so
            skipped += 1
            continue
        if kind[0] == "state":
            add(msg)
        elif kind[0] == "state_batch":
            for s in msg.samples:
                add(s)
        elif kind[0] == "parameters":
            params.append(msg)
        elif kind[0] == "plan":
            plans.append(plan_record(msg))
        elif kind[0] == "timing":
            lat.append(msg.wake_latency_us)
            comp.append(msg.compute_us)
            period = msg.period_us
    if skipped:
        print(f"plot_run: skipped {skipped} undecodable messages in {path}", file=sys.stderr)
    if not rows["t"]:
        sys.exit(f"error: no arm_state_t messages in {path}")
    sizes = {len(q) for q in rows["q"]}
    if len(sizes) != 1:
        sys.exit(f"error: {path} mixes arms of {sorted(sizes)} joints; plot one run at a time")
    n = sizes.pop()
    for k in OPTIONAL_FIELDS:  # an estimate is drawn only when every sample has it
        if any(len(v) != n for v in rows[k]):
            rows[k] = None
    # In tick order, each tick once: UDP may deliver datagrams out of order,
    # and the plots, the trail and the animation's clock read the samples in order.
    order = sorted(range(len(rows["tick"])), key=lambda i: rows["tick"][i])
    order = [i for j, i in enumerate(order) if j == 0 or rows["tick"][i] != rows["tick"][order[j - 1]]]
    if order != list(range(len(rows["tick"]))):
        print(f"plot_run: {path}: samples put in tick order ({len(rows['tick']) - len(order)} repeated ticks dropped)",
              file=sys.stderr)
        rows = {k: (None if v is None else [v[i] for i in order]) for k, v in rows.items()}
    data = {k: np.asarray(v) for k, v in rows.items() if k != "frames" and v is not None}
    data["frames"] = rows["frames"]  # per sample: a list of points (none for a non-finite state)
    data["planar"] = common.is_planar(rows["frames"])
    # How far the arm can reach: the sum of its drawn links' lengths (for the
    # RRR, L2 + L3: its workspace circle); how far it went: the farthest point.
    drawn = [np.asarray(pts, dtype=float) for pts in rows["frames"] if len(pts) > 1]
    data["reach"] = max(float(np.linalg.norm(np.diff(drawn[0], axis=0), axis=1).sum()) if drawn else 0.0, 1e-3)
    data["extent"] = max([float(np.linalg.norm(p, axis=1).max()) for p in drawn] + [1e-3])
    data["joints"] = n
    data["latency_us"], data["compute_us"], data["period_us"] = np.asarray(lat), np.asarray(comp), period
    if params:
        data["parameters"] = parameter_series(params)
    data["plans"] = sorted(plans, key=lambda p: (p["t0"], p["index"]))
    return data


def plan_record(m):
    """A plan_t as plotted: its time t0 (s), whether it was accepted, the
    tool path it predicted (nodes x 3, m, in {0}: the loop's kinematics) and
    the spheres of its solve (centres at t0, m; radii, m)."""
    return {"t0": m.t0, "index": m.solve_index, "accepted": bool(m.accepted),
            "path": np.asarray(m.tool_path, dtype=float).reshape(-1, 3),
            "centers": np.asarray(m.obstacle_center, dtype=float).reshape(-1, 3),
            "radii": np.asarray(m.obstacle_radius, dtype=float)}


def plans_at(d, t):
    """The planner's view at time t (s): the spheres of the latest solve at
    or before t, and the latest accepted plan's predicted tool path (None
    for either before there is one)."""
    latest = accepted = None
    for p in d.get("plans", []):
        if p["t0"] > t:
            break
        latest = p
        if p["accepted"]:
            accepted = p
    return latest, accepted


def plane_section(c, r):
    """The radius (m) of the circle a sphere (centre c, radius r) cuts in the
    plane z = 0, where the planar arm moves: sqrt(r^2 - z^2)."""
    return float(np.sqrt(r * r - c[2] * c[2]))


def sphere_outline(c, r, n=48):
    """Three great circles of a sphere (centre c, radius r, m): a 3-D wireframe
    cheap enough to redraw in every frame."""
    a = np.linspace(0, 2 * np.pi, n)
    cos, sin, zero = np.cos(a), np.sin(a), np.zeros(n)
    return [c + r * np.stack(v, axis=1) for v in ((cos, sin, zero), (cos, zero, sin), (zero, cos, sin))]


def draw_planner(ax, d, ticks, colors, dims):
    """The obstacles at each of the snapshot instants (drawn once per
    distinct position) and the tool path predicted by the plan followed at
    each (dashed, in that instant's colour). Nothing without plan_t."""
    if not d.get("plans"):
        return
    seen, path_label, sphere_label = set(), "predicted tool path (plan_t)", "obstacle (plan_t)"
    for k, color in zip(ticks, colors, strict=True):
        latest, accepted = plans_at(d, d["t"][k])
        if accepted is not None and len(accepted["path"]):
            ax.plot(*(accepted["path"][:, i] for i in range(dims)), ":", color=color, lw=2.0, label=path_label,
                    zorder=3.5)  # over the tips: it starts on the actual one
            path_label = None
        for c, r in zip(latest["centers"] if latest else [], latest["radii"] if latest else [], strict=True):
            key = (*np.round(c, 4), round(float(r), 4))
            if key in seen:
                continue
            seen.add(key)
            if dims == 2:
                if abs(c[2]) >= r:
                    continue  # off the arm's plane: it does not cut it
                ax.add_patch(plt.Circle((c[0], c[1]), plane_section(c, r), color="tab:red", alpha=0.3,
                                        label=sphere_label, zorder=0))
            else:
                for ring in sphere_outline(c, r):
                    ax.plot(ring[:, 0], ring[:, 1], ring[:, 2], color="tab:red", lw=0.8, alpha=0.6,
                            label=sphere_label)
                    sphere_label = None
            sphere_label = None


def parameter_series(msgs):
    """The adaptive law's estimates in tick order, each tick once: t (s),
    theta_hat (messages x p), and the run's constants from the last message
    (names, start, gamma, the plant's truth, NaN where none, and why)."""
    by_tick = {}
    for m in msgs:
        by_tick[(m.tick, m.run_ended)] = m
    ms = [by_tick[k] for k in sorted(by_tick)]
    last = ms[-1]
    return {"t": np.asarray([m.t for m in ms]), "theta_hat": np.asarray([m.theta_hat for m in ms]),
            "projection_ticks": np.asarray([m.projection_ticks for m in ms]), "names": list(last.names),
            "start": np.asarray(last.theta_start), "gamma": np.asarray(last.gamma),
            "true": np.asarray(last.theta_true, dtype=float), "truth_note": last.truth_note}


def plot_parameters(d, out, fmt, most=11):
    """Each adapted parameter's theta^ over time against the plant's truth
    (dashed) and its start (dotted), titled with its final relative error;
    the last panel the projection's tick count. With more than `most`
    adapted, the `most` that moved furthest relative to their scale."""
    p = d["parameters"]
    adapted = [k for k in range(len(p["names"])) if p["gamma"][k] > 0]
    if not adapted:
        return None
    hat, start, true = p["theta_hat"], p["start"], p["true"]

    def moved(k):
        scale = max(abs(start[k]), abs(true[k]) if np.isfinite(true[k]) else 0.0, 1e-12)
        return abs(hat[-1, k] - start[k]) / scale

    shown = sorted(adapted, key=moved, reverse=True)[:most] if len(adapted) > most else adapted
    shown = sorted(shown)
    panels = len(shown) + 1
    cols = min(3, panels)
    rows = (panels + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(4.2 * cols, 2.6 * rows), squeeze=False)
    axes = axes.ravel()
    for ax, k in zip(axes, shown, strict=False):
        symbol, _ = common.parameter_symbol_unit(p["names"][k])
        unit = p["names"][k].partition(" [")[2].rstrip("]")
        ax.plot(p["t"], hat[:, k], color="C0", lw=1.2, label="estimate")
        ax.axhline(start[k], color="0.5", ls=":", lw=1.0, label="start")
        title = f"{symbol}: {hat[-1, k]:.4g} {unit}"
        if np.isfinite(true[k]):
            ax.axhline(true[k], color="C3", ls="--", lw=1.2, label="plant")
            if abs(true[k]) >= 0.01 * np.abs(hat[:, k]).max():
                title += f" ({100.0 * (hat[-1, k] - true[k]) / abs(true[k]):+.1f} % of plant)"
            else:  # a plant value near 0 on this scale: a percentage would say nothing
                title += f" (plant {true[k]:.2g}, off by {abs(hat[-1, k] - true[k]):.2g})"
        ax.set_title(title, fontsize=9)
        ax.set_ylabel(unit)
        ax.grid(alpha=0.3)
        ax.ticklabel_format(axis="y", style="sci", scilimits=(-3, 4))
    axes[0].legend(loc="best", fontsize=7)
    ax = axes[len(shown)]
    ax.step(p["t"], p["projection_ticks"], where="post", color="C2")
    ax.set_title(f"projection acted on {int(p['projection_ticks'][-1])} ticks", fontsize=9)
    ax.set_ylabel("ticks")
    ax.grid(alpha=0.3)
    for ax in axes[panels:]:
        ax.set_visible(False)
    for ax in axes[:panels]:
        ax.set_xlabel("t (s)")
    head = f"Adaptive law: theta^ of {len(shown)} of {len(adapted)} adapted parameters ({len(p['names'])} in all)"
    if p["truth_note"]:
        head += f"\nno plant value: {p['truth_note']}"
    fig.suptitle(head)
    return save(fig, out, "parameters", fmt)


def settings(summary_path, joints):
    s = {"robot": "rrr" if joints == 3 else None,
         "limits": [20.0, 10.0, 2.0] if joints == 3 else None, "summary": None}
    if summary_path:
        with open(summary_path) as f:
            j = json.load(f)
        s["summary"] = j
        s["robot"] = j.get("robot", s["robot"])
        s["limits"] = j.get("torque_limit_nm", s["limits"])
    if s["limits"] is not None and len(s["limits"]) != joints:
        sys.exit(f"error: the summary has {len(s['limits'])} torque limits for a log of {joints} joints")
    return s


def joint_axes(n):
    """One axis per joint: a column for up to 3 joints (9 x 7 in), two
    columns of ceil(n/2) rows above (12 x 7 in)."""
    if n <= 3:
        fig, axes = plt.subplots(n, 1, sharex=True, figsize=(9, 7), squeeze=False)
        return fig, list(axes[:, 0])
    rows = (n + 1) // 2
    fig, axes = plt.subplots(rows, 2, sharex=True, figsize=(12, 7), squeeze=False)
    flat = [axes[r, c] for c in range(2) for r in range(rows)]
    for ax in flat[n:]:
        ax.set_visible(False)
    return fig, flat[:n]


def label_time_axis(axes):
    for ax in axes:
        if ax.get_subplotspec().is_last_row():
            ax.set_xlabel("t (s)")


def differs(d):
    """True where the plant is not ideal: the measured q is not the true one."""
    return bool(np.any(d["q"] != d["q_true"]))


def plot_joints(d, out, fmt):
    fig, axes = joint_axes(d["joints"])
    real = differs(d)
    for i, ax in enumerate(axes):
        ax.plot(d["t"], d["q_des"][:, i], "--", color="0.4", label="desired")
        ax.plot(d["t"], d["q_true"][:, i], color=f"C{i}", label="true" if real else "measured = true")
        if real:
            ax.plot(d["t"], d["q"][:, i], color="k", lw=0.6, alpha=0.6, label="measured")
        ax.set_ylabel(f"q{i + 1} (rad)")
        ax.grid(alpha=0.3)
    axes[0].legend(loc="upper right")
    label_time_axis(axes)
    fig.suptitle("Joint angles against their desired values" + (" (true and measured)" if real else ""))
    return save(fig, out, "joints", fmt)


def plot_error(d, out, fmt):
    fig, ax = plt.subplots(figsize=(9, 4))
    for i in range(d["joints"]):
        ax.plot(d["t"], d["error"][:, i], color=f"C{i}", label=f"joint {i + 1}")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("q_des - q (rad)")
    ax.ticklabel_format(axis="y", style="sci", scilimits=(-3, 3))
    ax.grid(alpha=0.3)
    ax.legend()
    ax.set_title("Tracking error")
    return save(fig, out, "tracking_error", fmt)


def plot_sliding(d, out, fmt, summary=None):
    """s per joint; with the sliding-mode law's phi from the summary, the
    boundary layer |s| <= phi, inside which the law is linear."""
    fig, axes = joint_axes(d["joints"])
    gains = (summary or {}).get("controller_gains") or {}
    phi = gains.get("phi") if (summary or {}).get("controller") == "sliding_mode" else None
    for i, ax in enumerate(axes):
        ax.plot(d["t"], d["sliding"][:, i], color=f"C{i}", lw=0.8)
        if phi is not None and phi[i] > 0:
            ax.axhspan(-phi[i], phi[i], color="0.85", label="boundary layer |s| <= phi")
        ax.axhline(0.0, color="0.4", lw=0.5)
        ax.set_ylabel(f"s{i + 1} (rad/s)")
        ax.ticklabel_format(axis="y", style="sci", scilimits=(-3, 3))
        ax.grid(alpha=0.3)
    if phi is not None and any(p > 0 for p in phi):
        axes[0].legend(loc="upper right")
    label_time_axis(axes)
    fig.suptitle("Sliding variable s = (qd - qd_des) + Lambda (q - q_des)")
    return save(fig, out, "sliding", fmt)


def plot_disturbance(d, out, fmt):
    """The observer's r over the true torque it estimates, per joint, and
    r - true: a first-order lag of bandwidth K_O behind the truth, plus a
    one-tick skew (the truth under the torque from t_k, r from the torque up
    to t_k: a torque step shows as (M - M^) times its step in qdd)."""
    fig, axes = joint_axes(d["joints"])
    for i, ax in enumerate(axes):
        ax.plot(d["t"], d["disturbance_true"][:, i], color="0.4", lw=1.6, label="true (plant)")
        ax.plot(d["t"], d["disturbance"][:, i], "--", color=f"C{i}", lw=1.0, label="estimate r")
        err = d["disturbance"][:, i] - d["disturbance_true"][:, i]
        ax.plot(d["t"], err, color="C3", lw=0.6, alpha=0.7, label="r - true")
        ax.set_ylabel(f"joint {i + 1} (N m)")
        ax.grid(alpha=0.3)
    axes[0].legend(loc="upper right")
    label_time_axis(axes)
    fig.suptitle("Momentum observer: the estimated unmodelled torque against the plant's")
    return save(fig, out, "disturbance", fmt)


def torque_fractions(d, limits):
    """|applied torque| / limit per joint and tick (1 = at the limit): what the
    summary's peak_torque_nm / torque_limit_nm is the maximum of."""
    return np.abs(d["tau"]) / np.asarray(limits, dtype=float)


def plot_torques(d, out, fmt, limits):
    """One panel per joint (commanded and applied torque, N m; the limits drawn
    where they are within 3x the peak), and with the limits known a panel of
    every joint's |applied| / limit against the limit line at 1."""
    n = d["joints"]
    cols = 1 if n <= 3 else 2
    rows = n if n <= 3 else (n + 1) // 2
    extra = 1 if limits is not None else 0
    fig = plt.figure(figsize=(9, 7) if n <= 3 else (12, 7))
    grid = fig.add_gridspec(rows + extra, cols, height_ratios=[1] * rows + [1.3] * extra)
    cells = [(r, c) for c in range(cols) for r in range(rows)][:n]
    first = fig.add_subplot(grid[0, 0])
    axes = [first, *(fig.add_subplot(grid[r, c], sharex=first) for r, c in cells[1:])]
    for i, ax in enumerate(axes):
        ax.plot(d["t"], d["tau_cmd"][:, i], ":", color="0.3", label="commanded")
        ax.plot(d["t"], d["tau"][:, i], color=f"C{i}", label="applied")
        ax.set_ylabel(f"tau{i + 1} (N m)")
        ax.grid(alpha=0.3)
        if limits is None:
            continue
        span = max(np.abs(d["tau_cmd"][:, i]).max(), 1e-3)
        if limits[i] <= 3 * span:  # within reach: drawn to scale
            for sign in (1, -1):
                ax.axhline(sign * limits[i], color="r", lw=0.8, ls="--")
            ax.set_ylim(-1.1 * max(limits[i], span), 1.1 * max(limits[i], span))
    axes[0].legend(loc="upper right", fontsize=8)
    if limits is None:
        for ax in axes:
            if ax.get_subplotspec().is_last_row():
                ax.set_xlabel("t (s)")
        fig.suptitle("Joint torques (limits unknown without --summary)")
        return save(fig, out, "torques", fmt)
    frac = torque_fractions(d, limits)
    ax = fig.add_subplot(grid[rows, :], sharex=first)
    for i in range(n):
        k = int(np.argmax(frac[:, i]))
        ax.plot(d["t"], frac[:, i], color=f"C{i}", lw=1,
                label=f"joint {i + 1}: peak {frac[k, i]:.2g} of {limits[i]:g} N m")
        ax.plot(d["t"][k], frac[k, i], "v", color=f"C{i}", ms=6)
    ax.axhline(1.0, color="r", lw=1, ls="--", label="limit")
    ax.set_ylim(0, max(1.45, 1.05 * float(frac.max())))  # room for the legend above the limit line
    ax.set_ylabel("|applied| / limit")
    ax.set_xlabel("t (s)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, ncol=min(n + 1, 4), loc="upper right")
    for a in axes:
        a.tick_params(labelbottom=False)
    fig.suptitle("Joint torques (N m); below: how close each joint comes to its limit")
    return save(fig, out, "torques", fmt)


def arm_points(d, k):
    """The arm drawn at sample k: the message's frame origins at q_true (base,
    frames, tool; m, in {0}), as a (points, 3) array. No kinematics here."""
    return np.asarray(d["frames"][k], dtype=float).reshape(-1, 3)


def waypoint_ticks(qd_des):
    """Indices where the desired motion reaches a waypoint: the trajectory is
    rest-to-rest quintic segments (controller/include/controller/trajectory.hpp),
    so the desired speed falls to zero at each waypoint and only there. One
    index per run of near-zero speed (below 1e-3 of the peak), the slowest
    tick in it; the run at the start (the arm at rest before it moves) is not
    a waypoint."""
    v = np.abs(qd_des).max(axis=1)
    if not len(v) or v.max() <= 0:
        return []
    rest = v <= 1e-3 * v.max()
    out, k = [], 0
    while k < len(v):
        if not rest[k]:
            k += 1
            continue
        j = k
        while j < len(v) and rest[j]:
            j += 1
        if k > 0:
            out.append(k + int(np.argmin(v[k:j])))
        k = j
    return out


def snapshot_ticks(d):
    return np.linspace(0, len(d["t"]) - 1, 6).astype(int)


def setup_3d(ax, reach=0.9):
    reach = 1.1 * reach
    # The pedestal under frame {0} (which sits at the shoulder), for orientation.
    ax.plot([0, 0], [0, 0], [-0.3, 0], color="0.45", lw=6, solid_capstyle="butt")
    ax.set_xlim(-reach, reach)
    ax.set_ylim(-reach, reach)
    ax.set_zlim(-0.3, 1.2 * reach)
    # zoom < 1 leaves room for the z label, which the full-size box clipped.
    ax.set_box_aspect((2 * reach, 2 * reach, 1.5 * reach), zoom=0.85)
    ax.set_xlabel("x0 (m)")
    ax.set_ylabel("y0 (m)")
    ax.set_zlabel("z0 (m, up)")


def tip_paths(d):
    """The desired tip (the message's tip_position_des: the loop's model at
    q_des) and the actual one (tip_position, at q_true)."""
    return d["tip_des"], d["tip"]


def draw_tip(ax, d, dims):
    """Actual path under the desired one (drawn on top, dashed), the arm (its
    true angles) at six instants, coloured by time and named in the legend
    (no labels on the drawing to overlap), and each waypoint reached marked."""
    des, tip = tip_paths(d)
    ax.plot(*(tip[:, i] for i in range(dims)), color="C0", lw=3.5, alpha=0.45, label="actual tip", zorder=2)
    ax.plot(*(des[:, i] for i in range(dims)), "--", color="k", lw=1.0, label="desired tip", zorder=3)
    cmap = plt.get_cmap("viridis")
    ticks = snapshot_ticks(d)
    colors = [cmap(n / max(1, len(ticks) - 1)) for n in range(len(ticks))]
    for k, color in zip(ticks, colors, strict=True):
        p = arm_points(d, k)
        ax.plot(*(p[:, i] for i in range(dims)), "-o", color=color, ms=3, lw=1.5,
                alpha=0.8, label=f"arm at t = {d['t'][k]:.1f} s", zorder=1)
    draw_planner(ax, d, ticks, colors, dims)
    wps = waypoint_ticks(d["qd_des"])
    if wps:
        ax.plot(*(des[wps, i] for i in range(dims)), "X", color="tab:red", ms=9, mec="k", mew=0.6, zorder=4,
                label="waypoints reached (desired)")
        for n, k in enumerate(wps, start=1):
            if dims == 3:
                ax.text(*des[k], f" {n}", color="tab:red", fontsize=8, zorder=5)
            else:
                ax.annotate(str(n), des[k][:2], xytext=(5, 5), textcoords="offset points", color="tab:red", fontsize=8)


def robot_title(s):
    return {"rrr": "RRR arm", "puma560": "PUMA 560"}.get(s["robot"], str(s["robot"] or "Arm"))


def plot_tip_3d(d, out, fmt, s):
    fig = plt.figure(figsize=(6.5, 6.5))
    ax = fig.add_subplot(projection="3d")
    draw_tip(ax, d, 3)
    setup_3d(ax, d["extent"])
    ax.legend(loc="upper left", fontsize=7)
    ax.set_title(f"{robot_title(s)} tip path (arm shown at 6 instants)")
    return save(fig, out, "tip_path", fmt, tight=False)


def plot_tip(d, out, fmt, s):
    if not d["planar"]:  # drawn in 2-D only when every frame origin lies in z = 0
        return plot_tip_3d(d, out, fmt, s)
    fig, ax = plt.subplots(figsize=(6.5, 6.5))
    draw_tip(ax, d, 2)
    r = d["reach"]
    ax.add_patch(plt.Circle((0, 0), r, fill=False, ls=":", color="0.7"))
    ax.set_xlim(-1.1 * r, 1.1 * r)
    ax.set_ylim(-1.1 * r, 1.1 * r)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m, up)")
    ax.grid(alpha=0.3)
    ax.legend(loc="lower left", fontsize=7)
    ax.set_title("Arm tip path in the vertical plane (arm shown at 6 instants)")
    return save(fig, out, "tip_path", fmt)


# The loop's DurationHistogram (controller/loop/include/loop/duration_histogram.hpp):
# bin 0 is [0, 10 ns], bin b >= 1 is [10 ns 1.02^(b-1), 10 ns 1.02^b).
HIST_FIRST_NS, HIST_RATIO, HIST_BINS = 10.0, 1.02, 1100


def bin_percentile(values_us, p):
    """The p-th percentile of durations (us) as the summary defines it: the
    2 % histogram bin (lo, hi) in us holding the nearest-rank sample, hi
    clamped to the maximum. Returns None for no samples."""
    v = np.sort(np.asarray(values_us, dtype=float))
    if not len(v):
        return None
    x = v[max(1, int(np.ceil(p / 100.0 * len(v)))) - 1] * 1e3
    b = 0 if x <= HIST_FIRST_NS else min(HIST_BINS - 1, 1 + int(np.log(x / HIST_FIRST_NS) / np.log(HIST_RATIO)))
    lo = 0.0 if b == 0 else HIST_FIRST_NS * HIST_RATIO ** (b - 1)
    hi = v[-1] * 1e3 if b == HIST_BINS - 1 else min(HIST_FIRST_NS * HIST_RATIO**b, v[-1] * 1e3)
    return lo * 1e-3, hi * 1e-3


def plot_timing(d, out, fmt, summary=None):
    """Histograms of wake latency and compute time. p99 as the summary gives
    it (the 2 % bin over every tick) when the summary is given and has it,
    else by the same definition from the logged samples."""
    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    period = d["period_us"] or 1000.0
    for ax, key, skey, title in [(axes[0], "latency_us", "wake_latency_us", "Wake latency"),
                                 (axes[1], "compute_us", "compute_us", "Compute time")]:
        v = d[key]
        if len(v):
            hi = max(v.max(), period) * 1.05
            ax.hist(v, bins=np.linspace(0, hi, 120), color="C0")
            ax.set_yscale("log")
            fromsum = (summary or {}).get(skey, {}).get("p99_bin")
            p99, src = (tuple(fromsum), "summary, every tick") if fromsum else (bin_percentile(v, 99), "log")
            ax.axvspan(p99[0], p99[1], color="C1", alpha=0.5)
            ax.axvline(p99[1], color="C1", ls="--", label=f"p99 {p99[0]:.3g}-{p99[1]:.3g} us ({src})")
        ax.axvline(period, color="r", label=f"deadline (period {period:.0f} us)")
        ax.set_xlabel(f"{title.lower()} (us)")
        ax.set_ylabel("ticks")
        ax.set_title(title)
        ax.legend(fontsize=8)
    return save(fig, out, "timing", fmt)


def animation_frames(d, fps):
    """The animation's frames, fps per second of simulated time: frame j at
    T_j = t_0 + j / fps (s), for T_j up to the last sample, showing the last
    sample at or before T_j. By time, not by sample count: messages lost in
    transport hold the arm at its last known pose for as long as they are
    missing, and the animation keeps real time. Returns [(index, T_j)]."""
    t = np.asarray(d["t"], dtype=float)
    if len(t) == 0:
        return []
    n = int((t[-1] - t[0]) * fps + 1e-6) + 1
    times = t[0] + np.arange(n) / fps
    # 1 us of slack: a sample at T_j computed as tick / rate is that frame's, not the next.
    index = np.searchsorted(t, times + 1e-6, side="right") - 1
    return [(int(k), float(T)) for k, T in zip(index, times, strict=True)]


def frame_label(d, k, T, fps):
    """'t = T s', and when the shown sample is older than a frame period plus
    the log's usual sample spacing (its median: a decimated log is not a
    lossy one): the time of the last sample received before T."""
    t = np.asarray(d["t"], dtype=float)
    spacing = float(np.median(np.diff(t))) if len(t) > 1 else 0.0
    if T - t[k] > 1.0 / fps + spacing:
        return f"t = {T:.2f} s (no data since {t[k]:.3f} s)"
    return f"t = {T:.2f} s"


def write_gif(fig, draw, frames, path, fps, dpi=100, colors=48):
    """Renders each frame and writes a GIF with one shared palette of `colors`
    colours and no dithering: frames then differ only where the arm moved,
    which the GIF encoder stores as small patches (the PUMA's 3-D frames
    with PillowWriter's per-frame dithered palettes took 4.3 MB for 10 s)."""
    from PIL import Image
    fig.set_dpi(dpi)

    def render(k):
        draw(k)
        fig.canvas.draw()
        w, h = fig.canvas.get_width_height()
        return Image.frombuffer("RGBA", (w, h), fig.canvas.buffer_rgba()).convert("RGB")

    # The palette from the last frame, which holds every colour (the whole trail).
    palette = render(frames[-1]).quantize(colors=colors, method=Image.Quantize.MEDIANCUT, dither=Image.Dither.NONE)
    images = [render(k).quantize(palette=palette, dither=Image.Dither.NONE) for k in frames]
    images[0].save(path, save_all=True, append_images=images[1:], duration=round(1000 / fps), loop=0,
                   optimize=False)
    plt.close(fig)
    return path


# The PUMA's 3-D frames change over most of their area (the perspective box,
# the moving arm): fewer pixels and colours keep the GIF small.
# With 12.5 frames/s, 64 dpi (320 x 320 px) and 24 colours, 10 s of the PUMA
# demo take 0.35 MB instead of 4.3 MB (25 frames/s, 500 px, dithered).
PUMA_GIF = {"dpi": 64, "colors": 24}


def animate_3d(d, out, s, fps=12.5):
    fig = plt.figure(figsize=(5, 5))
    ax = fig.add_subplot(projection="3d")
    setup_3d(ax, d["extent"])
    ax.set_title(f"{robot_title(s)} (true joint angles)", fontsize=10)
    line, = ax.plot([], [], [], "-o", lw=3, color="C1")
    trail, = ax.plot([], [], [], color="C0", lw=1)
    predicted, = ax.plot([], [], [], ":", color="tab:green", lw=1.5)
    spheres = []
    label = ax.text2D(0.02, 0.95, "", transform=ax.transAxes)

    def draw(frame):
        k, T = frame
        p = arm_points(d, k)
        line.set_data_3d(p[:, 0], p[:, 1], p[:, 2])
        trail.set_data_3d(d["tip"][:k + 1, 0], d["tip"][:k + 1, 1], d["tip"][:k + 1, 2])
        latest, accepted = plans_at(d, d["t"][k])
        path = accepted["path"] if accepted else np.zeros((0, 3))
        predicted.set_data_3d(path[:, 0], path[:, 1], path[:, 2])
        while spheres:
            spheres.pop().remove()
        for c, r in zip(latest["centers"] if latest else [], latest["radii"] if latest else [], strict=True):
            for ring in sphere_outline(c, r, n=24):
                spheres.append(ax.plot(ring[:, 0], ring[:, 1], ring[:, 2], color="tab:red", lw=0.8)[0])
        label.set_text(frame_label(d, k, T, fps))

    return write_gif(fig, draw, animation_frames(d, fps), os.path.join(out, "arm.gif"), fps, **PUMA_GIF)


def animate(d, out, s, fps=25):
    if not d["planar"]:
        return animate_3d(d, out, s)
    fig, ax = plt.subplots(figsize=(5, 5))
    r = d["reach"]
    ax.set_xlim(-1.1 * r, 1.1 * r)
    ax.set_ylim(-1.1 * r, 1.1 * r)
    ax.set_aspect("equal")
    ax.grid(alpha=0.3)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m, up)")
    ax.set_title(f"{robot_title(s)} in its vertical plane (true joint angles)", fontsize=10)
    line, = ax.plot([], [], "-o", lw=3, color="C1")
    trail, = ax.plot([], [], color="C0", lw=1)
    predicted, = ax.plot([], [], ":", color="tab:green", lw=1.5)  # the latest plan's tool path (plan_t)
    spheres = []
    label = ax.text(0.02, 0.95, "", transform=ax.transAxes)
    fig.tight_layout()

    def draw(frame):
        k, T = frame
        p = arm_points(d, k)
        line.set_data(p[:, 0], p[:, 1])
        trail.set_data(d["tip"][:k + 1, 0], d["tip"][:k + 1, 1])
        latest, accepted = plans_at(d, d["t"][k])
        path = accepted["path"] if accepted else np.zeros((0, 3))
        predicted.set_data(path[:, 0], path[:, 1])
        while spheres:
            spheres.pop().remove()
        for c, r in zip(latest["centers"] if latest else [], latest["radii"] if latest else [], strict=True):
            if abs(c[2]) < r:  # its cut through the arm's plane z = 0
                spheres.append(ax.add_patch(plt.Circle((c[0], c[1]), plane_section(c, r), color="tab:red", alpha=0.35)))
        label.set_text(frame_label(d, k, T, fps))

    return write_gif(fig, draw, animation_frames(d, fps), os.path.join(out, "arm.gif"), fps)


def save(fig, out, name, fmt, tight=True):
    if tight:  # not for 3-D axes, whose labels tight_layout does not see
        fig.tight_layout()
    path = os.path.join(out, f"{name}.{fmt}")
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


def live(a, rrr_msgs):
    """Draws the last --window seconds of the bus, every 0.2 s at most.

    Nothing is dropped silently. Each pass first drains every message LCM holds
    (handle_timeout handles one message per call), and the subscriptions' queues
    are deep (LCM's default of 30 messages drops silently the moment a redraw
    takes longer than 30 messages' time: 30 ms at 1 kHz). Samples that never
    arrive are counted from the tick sequence (a gap of g * publish_every ticks
    lost g - 1 samples), and from the sender's own count: the final status
    message's telemetry_published, so that a loss at the end is counted too.
    Both appear in the plot's title and in the last line printed."""
    import lcm
    url = a.lcm_url or os.environ.get("LCM_DEFAULT_URL")
    if not url:
        sys.exit("error: no LCM URL: pass --lcm-url or set LCM_DEFAULT_URL (use tools/netns_run.sh on a shared host)")
    lc = lcm.LCM(url)
    buf = {"t": [], "q": [], "q_des": []}
    # received: samples decoded; gap_lost: samples missing between two received
    # ticks; last_tick: the newest tick; final: the sender's final status.
    acct = {"received": 0, "gap_lost": 0, "first_tick": None, "last_tick": None, "final": None}

    def take(m):
        last = acct["last_tick"]
        if last is not None and m.tick > last + a.publish_every and not m.safe_stop:
            acct["gap_lost"] += (m.tick - last) // a.publish_every - 1
        if acct["first_tick"] is None:
            acct["first_tick"] = m.tick
        acct["last_tick"] = m.tick if last is None else max(last, m.tick)
        acct["received"] += 1
        buf["t"].append(m.t)
        buf["q"].append(list(m.q))
        buf["q_des"].append(list(m.q_des))

    def on_state(_channel, data):
        take(rrr_msgs.arm_state_t.decode(data))

    def on_batch(_channel, data):
        for m in rrr_msgs.arm_state_batch_t.decode(data).samples:
            take(m)

    def on_status(_channel, data):
        st = rrr_msgs.status_t.decode(data)
        if st.mode >= rrr_msgs.status_t.STOPPED and acct["final"] is None:
            acct["final"], acct["final_at"] = st, time.time()

    for channel, handler in ((a.state_channel, on_state), (a.batch_channel, on_batch), (a.status_channel, on_status)):
        lc.subscribe(channel, handler).set_queue_capacity(100000)
    os.makedirs(a.out, exist_ok=True)
    png = os.path.join(a.out, "live.png")
    print(f"live: listening on {url}", flush=True)  # a script may start the sender from here on

    def losses():
        """The receiver's loss, in words: from the sender's count when its
        final status came, else from the gaps in the tick sequence."""
        f = acct["final"]
        if f is not None and f.telemetry_publish_failures == 0:
            lost = f.telemetry_published - acct["received"]
            return lost, (f"received {acct['received']} of {f.telemetry_published} samples published, "
                          f"{lost} lost in transport ({acct['gap_lost']} in gaps of the tick sequence)")
        sender = "" if f is None else f"; the sender failed {f.telemetry_publish_failures} publish calls"
        return acct["gap_lost"], (f"received {acct['received']} samples, {acct['gap_lost']} lost in gaps of the "
                                  f"tick sequence (the sender's final count not received{sender})")

    fig, axes = None, None
    start, last_draw, drawn = time.time(), 0.0, 0
    while a.duration is None or time.time() - start < a.duration:
        if a.until_stop and acct["final"] is not None and last_draw > acct["final_at"]:
            break  # the sender's final status came, and a redraw since
        lc.handle_timeout(50)
        while lc.handle_timeout(0) > 0:  # everything pending before drawing
            pass
        if time.time() - last_draw < 0.2 or not buf["t"]:
            continue
        t = np.asarray(buf["t"])
        keep = t >= t[-1] - a.window
        for k in buf:
            buf[k] = [x for x, kept in zip(buf[k], keep, strict=True) if kept]
        t = t[keep]
        drawn = len(t)
        q, qd = np.asarray(buf["q"]), np.asarray(buf["q_des"])
        if fig is None:  # the first samples say how many joints
            fig, axes = joint_axes(q.shape[1])
        for i, ax in enumerate(axes):
            ax.cla()
            ax.plot(t, qd[:, i], "--", color="0.4", label="q_des")
            ax.plot(t, q[:, i], color=f"C{i}", label="q (measured)")
            ax.set_ylabel(f"q{i + 1} (rad)")
        axes[0].legend(loc="upper right", fontsize="small")
        for ax in axes:
            if ax.get_subplotspec().is_last_row():
                ax.set_xlabel("t (s, simulated)")
        lost, _ = losses()
        # What the window holds, not what it may hold: span and count drawn.
        fig.suptitle(f"live: {drawn} samples over the last {t[-1] - t[0]:.3f} s (window {a.window:g} s)\n"
                     f"{lost} samples lost in transport", fontsize="medium")
        if matplotlib.get_backend().lower() == "agg":
            fig.savefig(png, dpi=80)
        else:
            plt.pause(0.001)
        last_draw = time.time()  # after drawing: a slow draw does not starve the receiving
    _, words = losses()
    print(f"live: {drawn} samples in the last window; {words}; {png}")
    if acct["received"] == 0:
        sys.exit(f"error: no samples received on {a.state_channel} or {a.batch_channel} from {url}")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("log", nargs="?")
    ap.add_argument("--out", default="plots")
    ap.add_argument("--summary", default=None)
    ap.add_argument("--format", choices=["png", "svg"], default="png")
    ap.add_argument("--gif", action="store_true")
    ap.add_argument("--live", action="store_true")
    ap.add_argument("--window", type=float, default=5.0)
    ap.add_argument("--duration", type=float, default=None, help="live: end after S seconds")
    ap.add_argument("--until-stop", action="store_true",
                    help="live: end once the run's final status has come (and a last redraw)")
    ap.add_argument("--lcm-url", default=None)
    ap.add_argument("--state-channel", default="RRR_STATE", help="the config's lcm.state_channel")
    ap.add_argument("--batch-channel", default="RRR_STATE_BATCH", help="the config's lcm.batch_channel")
    ap.add_argument("--status-channel", default="RRR_STATUS", help="the config's lcm.status_channel")
    ap.add_argument("--publish-every", type=int, default=1, help="the config's lcm.publish_every (for the gap count)")
    ap.add_argument("--types-path", default=None)
    a = ap.parse_args()
    rrr_msgs = common.import_types(a.types_path)
    if a.live:
        return live(a, rrr_msgs)
    if not a.log:
        ap.error("a LOG file is required (or --live)")
    os.makedirs(a.out, exist_ok=True)
    d = read_log(a.log, rrr_msgs)
    s = settings(a.summary, d["joints"])
    paths = [plot_joints(d, a.out, a.format), plot_error(d, a.out, a.format),
             plot_torques(d, a.out, a.format, s["limits"]), plot_tip(d, a.out, a.format, s),
             plot_timing(d, a.out, a.format, s["summary"])]
    if "sliding" in d:
        paths.append(plot_sliding(d, a.out, a.format, s["summary"]))
    if "disturbance" in d:
        paths.append(plot_disturbance(d, a.out, a.format))
    if "parameters" in d and (path := plot_parameters(d, a.out, a.format)):
        paths.append(path)
    if a.gif:
        paths.append(animate(d, a.out, s))
    for p in paths:
        print(p)


if __name__ == "__main__":
    main()
