#!/usr/bin/env python3
"""Plots an rrr_control run from its LCM log, or live from the bus.

From a log (PNG, or SVG with --format svg), into --out DIR, for any number
of joints (the messages' num_joints):
  joints.png          q_i against q_des_i
  tracking_error.png  q_des - q per joint
  torques.png         commanded and applied torque against the limits
  tip_path.png        the tip's path with the arm drawn at six instants: in its
                      vertical plane for the RRR arm, in 3-D for the PUMA 560
  timing.png          histograms of wake latency and compute time, deadline marked
  arm.gif             (with --gif) an animation of the arm (3-D for the PUMA)

  plot_run.py LOG [--out DIR] [--summary rrr_control_summary.json] [--format png|svg] [--gif]
  plot_run.py --live [--window 5] [--duration S] [--until-stop] [--out DIR]   (LCM_DEFAULT_URL or --lcm-url)

The robot, link lengths and torque limits come from the run's summary JSON
when given (defaults: the RRR arm for 3 joints, L2 0.4 m, L3 0.35 m, limits
20, 10, 2 N m; the PUMA 560 for 6 joints, limits unknown). In live mode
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

STATE_FIELDS = ["q", "qd", "tau_cmd", "tau", "q_des", "error"]


def read_log(path, rrr_msgs):
    import lcm
    dec = common.decoders(rrr_msgs)
    rows = {k: [] for k in [*STATE_FIELDS, "t", "tick", "tip"]}
    lat, comp, period = [], [], None
    skipped = 0

    def add(m):
        rows["t"].append(m.t)
        rows["tick"].append(m.tick)
        rows["tip"].append(list(m.tip_position))
        for k in STATE_FIELDS:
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
    data = {k: np.asarray(v) for k, v in rows.items()}
    data["joints"] = sizes.pop()
    data["latency_us"], data["compute_us"], data["period_us"] = np.asarray(lat), np.asarray(comp), period
    return data


def settings(summary_path, joints):
    s = {"robot": "rrr" if joints == 3 else "puma560", "L2": 0.4, "L3": 0.35,
         "limits": [20.0, 10.0, 2.0] if joints == 3 else None}
    if summary_path:
        with open(summary_path) as f:
            j = json.load(f)
        s["robot"] = j.get("robot", s["robot"])
        s["limits"] = j.get("torque_limit_nm", s["limits"])
        p = j.get("plant_parameters", {})
        s["L2"], s["L3"] = p.get("L2", s["L2"]), p.get("L3", s["L3"])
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


def plot_joints(d, out, fmt):
    fig, axes = joint_axes(d["joints"])
    for i, ax in enumerate(axes):
        ax.plot(d["t"], d["q_des"][:, i], "--", color="0.4", label="desired")
        ax.plot(d["t"], d["q"][:, i], color=f"C{i}", label="measured")
        ax.set_ylabel(f"q{i + 1} (rad)")
        ax.grid(alpha=0.3)
    axes[0].legend(loc="upper right")
    label_time_axis(axes)
    fig.suptitle("Joint angles against their desired values")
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


def plot_torques(d, out, fmt, limits):
    fig, axes = joint_axes(d["joints"])
    for i, ax in enumerate(axes):
        ax.plot(d["t"], d["tau_cmd"][:, i], ":", color="0.3", label="commanded")
        ax.plot(d["t"], d["tau"][:, i], color=f"C{i}", label="applied")
        if limits is None:  # no summary: the limits are not known here
            ax.set_ylabel(f"tau{i + 1} (N m)")
            ax.grid(alpha=0.3)
            continue
        for sign in (1, -1):
            ax.axhline(sign * limits[i], color="r", lw=0.8, ls="--")
        span = max(np.abs(d["tau_cmd"][:, i]).max(), 1e-3)
        if limits[i] <= 3 * span:  # limits within reach: show them to scale
            ax.set_ylim(-1.1 * max(limits[i], span), 1.1 * max(limits[i], span))
        else:  # far off: keep the torque readable and say where the limit is
            ax.set_ylim(-1.3 * span, 1.3 * span)
            ax.text(0.01, 0.92, f"limit +-{limits[i]:g} N m ({limits[i] / span:.0f}x the peak) is off scale",
                    transform=ax.transAxes, fontsize=8, color="r", va="top")
        ax.set_ylabel(f"tau{i + 1} (N m)")
        ax.grid(alpha=0.3)
    axes[0].legend(loc="upper right")
    label_time_axis(axes)
    fig.suptitle("Joint torques (red: limits +-{} N m)".format(", ".join(f"{x:g}" for x in limits)) if limits
                 else "Joint torques (limits unknown without --summary)")
    return save(fig, out, "torques", fmt)


def arm_points(q, L2, L3):
    elbow = np.array([L2 * np.cos(q[0]), L2 * np.sin(q[0])])
    tip = elbow + np.array([L3 * np.cos(q[1]), L3 * np.sin(q[1])])
    return np.array([[0.0, 0.0], elbow, tip])


def arm_points_3d(q):
    return np.asarray(common.puma560_points(q))


def setup_3d(ax, reach=0.9):
    # The pedestal under frame {0} (which sits at the shoulder), for orientation.
    ax.plot([0, 0], [0, 0], [-0.3, 0], color="0.45", lw=6, solid_capstyle="butt")
    ax.set_xlim(-reach, reach)
    ax.set_ylim(-reach, reach)
    ax.set_zlim(-0.3, 1.2 * reach)
    ax.set_box_aspect((2 * reach, 2 * reach, 1.5 * reach))
    ax.set_xlabel("x0 (m)")
    ax.set_ylabel("y0 (m)")
    ax.set_zlabel("z0 (m, up)")


def plot_tip_3d(d, out, fmt):
    fig = plt.figure(figsize=(6.5, 6.5))
    ax = fig.add_subplot(projection="3d")
    des = np.array([arm_points_3d(q)[-1] for q in d["q_des"]])
    ax.plot(des[:, 0], des[:, 1], des[:, 2], "--", color="0.5", label="desired tip")
    ax.plot(d["tip"][:, 0], d["tip"][:, 1], d["tip"][:, 2], color="C0", label="tip (frame {6})")
    for k in np.linspace(0, len(d["t"]) - 1, 6).astype(int):
        p = arm_points_3d(d["q"][k])
        ax.plot(p[:, 0], p[:, 1], p[:, 2], "-o", color="C1", alpha=0.35 + 0.65 * k / max(1, len(d["t"]) - 1), ms=3)
        ax.text(*p[-1], f"{d['t'][k]:.1f} s", fontsize=7)
    setup_3d(ax)
    ax.legend(loc="upper left")
    ax.set_title("PUMA 560 tip path (arm shown at 6 instants)")
    return save(fig, out, "tip_path", fmt)


def plot_tip(d, out, fmt, s):
    if s["robot"] == "puma560":
        return plot_tip_3d(d, out, fmt)
    fig, ax = plt.subplots(figsize=(6.5, 6.5))
    des = np.array([arm_points(q, s["L2"], s["L3"])[2] for q in d["q_des"]])
    ax.plot(des[:, 0], des[:, 1], "--", color="0.5", label="desired tip")
    ax.plot(d["tip"][:, 0], d["tip"][:, 1], color="C0", label="tip")
    for k in np.linspace(0, len(d["t"]) - 1, 6).astype(int):
        p = arm_points(d["q"][k], s["L2"], s["L3"])
        ax.plot(p[:, 0], p[:, 1], "-o", color="C1", alpha=0.35 + 0.65 * k / max(1, len(d["t"]) - 1), ms=3)
        ax.annotate(f"{d['t'][k]:.1f} s", p[2], fontsize=7)
    r = s["L2"] + s["L3"]
    ax.add_patch(plt.Circle((0, 0), r, fill=False, ls=":", color="0.7"))
    ax.set_xlim(-1.1 * r, 1.1 * r)
    ax.set_ylim(-1.1 * r, 1.1 * r)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m, up)")
    ax.grid(alpha=0.3)
    ax.legend(loc="lower left")
    ax.set_title("Arm tip path in the vertical plane (arm shown at 6 instants)")
    return save(fig, out, "tip_path", fmt)


def plot_timing(d, out, fmt):
    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    period = d["period_us"] or 1000.0
    for ax, key, title in [(axes[0], "latency_us", "Wake latency"), (axes[1], "compute_us", "Compute time")]:
        v = d[key]
        if len(v):
            hi = max(v.max(), period) * 1.05
            ax.hist(v, bins=np.linspace(0, hi, 120), color="C0")
            ax.set_yscale("log")
            p99 = np.percentile(v, 99)
            ax.axvline(p99, color="C1", ls="--", label=f"p99 {p99:.1f} us")
        ax.axvline(period, color="r", label=f"deadline (period {period:.0f} us)")
        ax.set_xlabel(f"{title.lower()} (us)")
        ax.set_ylabel("ticks")
        ax.set_title(title)
        ax.legend()
    return save(fig, out, "timing", fmt)


def frame_indices(d, fps):
    step = max(1, round(1.0 / fps / max(1e-9, d["t"][1] - d["t"][0]))) if len(d["t"]) > 1 else 1
    return range(0, len(d["t"]), step)


def animate_3d(d, out, fps=25):
    from matplotlib.animation import FuncAnimation, PillowWriter
    fig = plt.figure(figsize=(5, 5))
    ax = fig.add_subplot(projection="3d")
    setup_3d(ax)
    line, = ax.plot([], [], [], "-o", lw=3, color="C1")
    trail, = ax.plot([], [], [], color="C0", lw=1)
    label = ax.text2D(0.02, 0.95, "", transform=ax.transAxes)

    def draw(k):
        p = arm_points_3d(d["q"][k])
        line.set_data_3d(p[:, 0], p[:, 1], p[:, 2])
        trail.set_data_3d(d["tip"][:k + 1, 0], d["tip"][:k + 1, 1], d["tip"][:k + 1, 2])
        label.set_text(f"t = {d['t'][k]:.2f} s")
        return line, trail, label

    path = os.path.join(out, "arm.gif")
    FuncAnimation(fig, draw, frames=frame_indices(d, fps)).save(path, writer=PillowWriter(fps=fps))
    plt.close(fig)
    return path


def animate(d, out, s, fps=25):
    if s["robot"] == "puma560":
        return animate_3d(d, out, fps)
    from matplotlib.animation import FuncAnimation, PillowWriter
    fig, ax = plt.subplots(figsize=(5, 5))
    r = s["L2"] + s["L3"]
    ax.set_xlim(-1.1 * r, 1.1 * r)
    ax.set_ylim(-1.1 * r, 1.1 * r)
    ax.set_aspect("equal")
    ax.grid(alpha=0.3)
    line, = ax.plot([], [], "-o", lw=3, color="C1")
    trail, = ax.plot([], [], color="C0", lw=1)
    label = ax.text(0.02, 0.95, "", transform=ax.transAxes)
    frames = frame_indices(d, fps)

    def draw(k):
        p = arm_points(d["q"][k], s["L2"], s["L3"])
        line.set_data(p[:, 0], p[:, 1])
        trail.set_data(d["tip"][:k + 1, 0], d["tip"][:k + 1, 1])
        label.set_text(f"t = {d['t'][k]:.2f} s")
        return line, trail, label

    path = os.path.join(out, "arm.gif")
    FuncAnimation(fig, draw, frames=frames, blit=True).save(path, writer=PillowWriter(fps=fps))
    plt.close(fig)
    return path


def save(fig, out, name, fmt):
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
             plot_timing(d, a.out, a.format)]
    if a.gif:
        paths.append(animate(d, a.out, s))
    for p in paths:
        print(p)


if __name__ == "__main__":
    main()
