#!/usr/bin/env python3
"""Draws scenarios of bench_planner_scenarios (tools/bench/README.md) from its --json.

For each arm in the file, one figure of its first scenarios (those with the
executed motion kept, --keep-paths), a panel each:
  scenarios_rrr.png      the RRR in its vertical plane (x, y)
  scenarios_puma560.png  the PUMA 560 seen from above (x, y; the spheres'
                         heights are in the legend)
Each panel draws the spheres (at their own radius: the links' capsules, 0.05 m
for the RRR and 0.08 m for the PUMA, are not added, so a tip path outside a
circle can still be a collision of a link), the arm at the start (black) and at the goal
(green), and the tip's executed path of each formulation: the constraint
with the guide (blue), the seed author's penalty without the guide (red,
dashed) and the constraint without the guide (grey, dotted). A run that
collided has the arm drawn in its colour at its deepest overlap (a cross at
its tip). The geometry comes from the file (core's frame origins and the
planner's capsules): this tool computes no kinematics.

  plot_scenarios.py FILE [--out DIR] [--count 6] [--format png|svg]
"""
import argparse
import os
import sys

# rrr_tools first: importing it re-runs the tool under the project's .venv.
from rrr_tools import common  # isort: split

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

STYLES = [
    ("constraint + guide", dict(color="tab:blue", lw=1.6, ls="-")),
    ("penalty, no guide", dict(color="tab:red", lw=1.2, ls="--")),
    ("constraint, no guide", dict(color="0.5", lw=1.0, ls=":")),
]


def draw_arm(ax, origins, color):
    xs = [p[0] for p in origins]
    ys = [p[1] for p in origins]
    ax.plot(xs, ys, "-o", color=color, lw=2.5, ms=3, alpha=0.7)


def clearance(origins, spheres, segments, radii, tool_radius):
    """The smallest distance (m) between the capsules around the segments
    between the given origins (and the tool sphere) and the spheres."""
    best = float("inf")
    for x, y, z, r in spheres:
        c = np.array([x, y, z])
        for (i, j), rad in zip(segments, radii, strict=True):
            a, b = np.array(origins[i]), np.array(origins[j])
            ab = b - a
            t = np.clip(np.dot(c - a, ab) / np.dot(ab, ab), 0.0, 1.0)
            best = min(best, np.linalg.norm(a + t * ab - c) - rad - r)
        best = min(best, np.linalg.norm(np.array(origins[-1]) - c) - tool_radius - r)
    return best


def panel(ax, scenario, index, robot, geometry):
    for x, y, z, r in scenario["spheres"]:
        ax.add_patch(plt.Circle((x, y), r, color="tab:orange", alpha=0.45, lw=0))
        if robot != "rrr":
            ax.annotate(f"z {z:.2f}", (x, y), fontsize=6, ha="center", va="center")
    first = None
    for name, style in STYLES:
        run = scenario.get(name)
        if not run or "frame_origins_50hz" not in run:
            continue
        frames = run["frame_origins_50hz"]
        first = first or frames
        tip = [f[-1] for f in frames]
        verdict = "reached" if run["reached"] else "not reached"
        ax.plot([p[0] for p in tip], [p[1] for p in tip], label=f"{name}: {verdict}, {run['min_clearance']:+.3f} m",
                **style)
        if run["min_clearance"] < 0:
            # The arm at its deepest overlap (at 50 Hz), in the run's colour.
            depth = [clearance(f, scenario["spheres"], *geometry) for f in frames]
            worst = int(np.argmin(depth))
            draw_arm(ax, frames[worst], style["color"])
            ax.plot(frames[worst][-1][0], frames[worst][-1][1], "x", color=style["color"], ms=8)
    if first:
        draw_arm(ax, first[0], "black")
        draw_arm(ax, first[-1], "tab:green")
    reach = 0.8 if robot == "rrr" else 1.0
    ax.set_xlim(-reach, reach)
    ax.set_ylim(-reach, reach)
    ax.set_aspect("equal")
    ax.set_title(f"scenario {index + 1}", fontsize=8)
    ax.tick_params(labelsize=6)
    ax.legend(fontsize=5, loc="lower left")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("file")
    ap.add_argument("--out", default="plots")
    ap.add_argument("--count", type=int, default=6)
    ap.add_argument("--format", choices=["png", "svg"], default="png")
    args = ap.parse_args()
    if args.count < 1:
        sys.exit("plot_scenarios: --count must be >= 1")
    try:
        data = common.read_json(args.file)
    except (OSError, ValueError) as e:
        sys.exit(f"plot_scenarios: cannot read {args.file}: {e}")
    os.makedirs(args.out, exist_ok=True)
    wrote = []
    for robot, block in data.items():
        kept = [s for s in block.get("scenarios", []) if any("frame_origins_50hz" in s.get(n, {}) for n, _ in STYLES)]
        kept = kept[: args.count]
        if not kept:
            print(f"plot_scenarios: {robot}: no scenario with its motion kept (--keep-paths)", file=sys.stderr)
            continue
        geometry = (block["segments"], block["segment_radii"], block["tool_radius"])
        cols = min(3, len(kept))
        rows = (len(kept) + cols - 1) // cols
        fig, axes = plt.subplots(rows, cols, figsize=(3.6 * cols, 3.4 * rows), squeeze=False)
        for i, s in enumerate(kept):
            panel(axes[i // cols][i % cols], s, i, robot, geometry)
        for j in range(len(kept), rows * cols):
            axes[j // cols][j % cols].axis("off")
        view = "its vertical plane" if robot == "rrr" else "seen from above"
        fig.suptitle(f"{robot}: the tip's executed path around the spheres ({view}, m)", fontsize=9)
        fig.tight_layout()
        path = os.path.join(args.out, f"scenarios_{robot}.{args.format}")
        fig.savefig(path, dpi=130)
        plt.close(fig)
        wrote.append(path)
    if not wrote:
        sys.exit("plot_scenarios: nothing to draw")
    for p in wrote:
        print(p)


if __name__ == "__main__":
    main()
