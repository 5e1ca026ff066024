#!/usr/bin/env python3
"""Summarises build/bench/*.json: the telemetry table, the targets of the
performance issue as pass/fail, a Pareto plot of integrator cost against
error, and everything in one results.json."""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

out = sys.argv[1]


def load(name):
    with open(os.path.join(out, name)) as f:
        return json.load(f)


dyn, plant, loop, rt = load("dynamics.json"), load("plant.json"), load("loop.json"), load("rt.json")
adaptive_rows = load("loop_adaptive.json")["rows"]
adaptive = next(r for r in adaptive_rows if r.get("comparison") == "adaptive / computed_torque")
regressor = next(r for r in dyn if r["name"] == "PUMA 560 regressor / RNEA")
with open(os.path.join(out, "telemetry.jsonl")) as f:
    tele = [json.loads(line) for line in f if line.strip()]

print(f"{'case':40s} {'ticks':>8s} {'published':>10s} {'ring drop':>10s} {'sub recv':>9s} {'sub lost':>9s} "
      f"{'log recv':>9s} {'log lost':>9s} {'overruns':>9s}")
for t in tele:
    print(f"{t['case']:40s} {t['ticks']:8d} {t['published_samples']:10d} {t['ring_dropped']:10d} "
          f"{t['subscriber_received']:9d} {t['subscriber_lost']:9d} {t['logger_received']:9d} {t['logger_lost']:9d} "
          f"{t['overruns']:9d}")

# Pareto plot: closed-loop cost against closed-loop and open-loop error.
fig, axes = plt.subplots(1, 2, figsize=(12, 5))
for ax, key, title in [(axes[0], "closed_loop_max_error_rad", "closed loop: max error over the run"),
                       (axes[1], "open_loop_end_error_rad", "open loop: error after 10 s")]:
    pts = [(r["closed_loop_us_per_tick"]["median"], r[key], r["name"]) for r in plant
           if r[key] is not None and r[key] != float("inf") and r[key] > 0]
    for x, y, name in pts:
        color = "C3" if "default" in name else ("C2" if name.startswith("rk4") else ("C1" if "bdf" in name else "C0"))
        ax.scatter(x, y, color=color)
        ax.annotate(name, (x, y), fontsize=6, xytext=(3, 3), textcoords="offset points")
    front, best = [], float("inf")
    for x, y, _ in sorted(pts):
        if y < best:
            front.append((x, y))
            best = y
    ax.plot([p[0] for p in front], [p[1] for p in front], "k--", lw=0.8, label="Pareto front")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("cost per tick (us, whole tick, median)")
    ax.set_ylabel("error (rad)")
    ax.set_title(title)
    ax.grid(alpha=0.3, which="both")
    ax.legend()
fig.tight_layout()
fig.savefig(os.path.join(out, "pareto.png"), dpi=100)

# Targets (ratios and counts from this one run).
def row(name):
    return next(r for r in plant if r["name"] == name)

default = next(r for r in plant if "default" in r["name"])
rk4_loop = next(r for r in loop["rows"] if r["integrator"].startswith("rk4") and r["drain"] == "ring")
cv_loop = next(r for r in loop["rows"] if r["integrator"].startswith("cvode") and r["drain"] == "ring")
rt1 = {r["what"] + str(int(r["spin_margin_us"])): r for r in rt if r["rate_hz"] == 1000}
rt10 = {r["what"] + str(int(r["spin_margin_us"])): r for r in rt if r["rate_hz"] == 10000}
targets = [
    ("dynamics within 1.2x of the block solve", dyn[0]["ratio_to_block_solve"] <= 1.2,
     f"{dyn[0]['ns']['median']:.1f} ns (generic solves {dyn[1]['ratio_to_block_solve']:.2f}x"
     f"-{dyn[3]['ratio_to_block_solve']:.2f}x)"),
    ("default CVODE: open-loop end error <= 1e-6 rad", default["open_loop_end_error_rad"] <= 1e-6,
     f"{default['open_loop_end_error_rad']:.1e} rad"),
    ("default CVODE: <= 6 us per tick", default["closed_loop_us_per_tick"]["median"] <= 6.0,
     f"{default['closed_loop_us_per_tick']['median']:.2f} us"),
    ("RK4 full tick <= 0.5 us (RT factor >= 2000)", rk4_loop["us_per_tick"]["median"] <= 0.5,
     f"{rk4_loop['us_per_tick']['median']:.3f} us, RT factor {rk4_loop['real_time_factor']['median']:.0f}"),
    ("CVODE full tick <= 1.2x the plant", cv_loop["tick_over_plant"] <= 1.2, f"{cv_loop['tick_over_plant']:.2f}x"),
    ("1 kHz loop p99 latency <= 1.1x bare",
     rt1["loop cvode0"]["latency_us"]["p99"] <= 1.1 * rt1["bare0"]["latency_us"]["p99"],
     f"{rt1['loop cvode0']['latency_us']['p99']:.1f} vs {rt1['bare0']['latency_us']['p99']:.1f} us"),
    ("1 kHz loop overruns <= bare", rt1["loop cvode0"]["overruns"] <= rt1["bare0"]["overruns"],
     f"{rt1['loop cvode0']['overruns']} vs {rt1['bare0']['overruns']}"),
    ("1 kHz spin margin p99 < 20 us", rt1["loop cvode150"]["latency_us"]["p99"] < 20.0,
     f"{rt1['loop cvode150']['latency_us']['p99']:.1f} us, "
     f"spinning {100 * rt1['bare150']['spin_cpu_fraction']:.0f} % of a core"),
    ("10 kHz loop (rk4) p99 latency <= 1.1x bare",
     rt10["loop rk40"]["latency_us"]["p99"] <= 1.1 * rt10["bare0"]["latency_us"]["p99"],
     f"{rt10['loop rk40']['latency_us']['p99']:.1f} vs {rt10['bare0']['latency_us']['p99']:.1f} us"),
    ("zero heap allocations per tick (RRR, adaptive PUMA)",
     all(r["allocations_per_tick"] == 0 for r in loop["rows"] + adaptive_rows if "allocations_per_tick" in r), "0"),
    ("PUMA 560 regressor <= 3x the RNEA", regressor["ratio"] <= 3.0, f"{regressor['ratio']:.2f}x"),
    ("adaptive PUMA tick <= 2x a computed-torque tick (RK4)", adaptive["tick_ratio"] <= 2.0,
     f"{adaptive['tick_ratio']:.2f}x ({adaptive['us_per_tick']['median']:.2f} against "
     f"{adaptive['computed_torque_us_per_tick']['median']:.2f} us; the law alone {adaptive['law_ratio']:.1f}x)"),
]
for t in tele:
    if t["rate_hz"] > 2000 and t["batch_size"] == 1:
        print(f"  (info) per-tick messages at {t['rate_hz']:.0f} Hz: subscriber lost {t['subscriber_lost']}, "
              f"logger lost {t['logger_lost']}: why batching is the default above 2 kHz")
        continue
    targets.append((f"telemetry lossless: {t['case']} ({t['seconds']:.0f} s)",
                    t["subscriber_lost"] == 0 and t["logger_lost"] == 0 and t["ring_dropped"] == 0,
                    f"subscriber lost {t['subscriber_lost']}, logger lost {t['logger_lost']}, "
                    f"ring dropped {t['ring_dropped']}"))
rss = max(t["peak_rss_mib"] for t in tele)
targets.append(("peak RSS of rrr_control < 32 MiB", rss < 32, f"{rss:.1f} MiB"))
print()
print("## targets")
for name, ok, figure in targets:
    print(f"  [{'met' if ok else 'MISSED':6s}] {name}: {figure}")
with open(os.path.join(out, "results.json"), "w") as f:
    json.dump({"dynamics": dyn, "plant": plant, "loop": loop, "rt": rt, "telemetry": tele,
               "targets": [{"target": n, "met": bool(ok), "figure": fig} for n, ok, fig in targets]}, f, indent=2)
print(f"\nwritten: {out}/results.json, {out}/pareto.png")
