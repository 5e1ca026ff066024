#!/usr/bin/env python3
"""Writes a Foxglove layout and a PlotJuggler layout for an MCAP file of
tools/lcmlog_to_mcap.py, for an arm of N joints: joints against desired,
tracking error, torques (commanded, applied) against the limits (the
RRR_LIMITS topic that --summary adds), and timing (wake latency, compute).

  viewer_layouts.py --joints N [--out DIR]
      DIR/foxglove_layout.json    Foxglove: Layouts > Import from file
      DIR/plotjuggler_layout.xml  PlotJuggler: File > Load layout (after loading the MCAP)

Topic and field names are those of the MCAP file: Foxglove paths read
`RRR_STATE.q[0]`; PlotJuggler's JSON parser names the series
`RRR_STATE/q[0]`. Times: Foxglove plots against the log (receive) time;
PlotJuggler's MCAP loader uses the publish time (the tick's wall clock).
"""
import argparse
import json
import os
from xml.sax.saxutils import quoteattr

COLORS = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b"]

# One panel per row: (title, [(topic, field, per-joint)]).
PANELS = [
    ("joints q and q_des (rad)", [("RRR_STATE", "q", True), ("RRR_STATE", "q_des", True)]),
    ("tracking error q_des - q (rad)", [("RRR_STATE", "error", True)]),
    ("torque: commanded, applied, limits (N m)",
     [("RRR_STATE", "tau_cmd", True), ("RRR_STATE", "tau", True), ("RRR_LIMITS", "tau_max", True),
      ("RRR_LIMITS", "tau_min", True)]),
    ("timing (us)", [("RRR_TIMING", "wake_latency_us", False), ("RRR_TIMING", "compute_us", False)]),
]


def series(joints):
    """Per panel: its title and its (topic, field path) pairs."""
    out = []
    for title, fields in PANELS:
        paths = []
        for topic, field, per_joint in fields:
            paths += [(topic, f"{field}[{i}]") for i in range(joints)] if per_joint else [(topic, field)]
        out.append((title, paths))
    return out


def foxglove_layout(joints):
    config, ids = {}, []
    for k, (title, paths) in enumerate(series(joints)):
        pid = f"Plot!rrr{k}"
        ids.append(pid)
        config[pid] = {
            "title": title,
            "paths": [{"value": f"{topic}.{path}", "enabled": True, "timestampMethod": "receiveTime",
                       "label": f"{topic}.{path}"} for topic, path in paths],
            "showLegend": True, "legendDisplay": "left", "showXAxisLabels": True, "showYAxisLabels": True,
            "isSynced": True, "xAxisVal": "timestamp",
        }
    # A column of the four plots, top to bottom.
    layout = ids[-1]
    for pid in reversed(ids[:-1]):
        layout = {"first": pid, "second": layout, "direction": "column",
                  "splitPercentage": 100.0 / (1 + (len(ids) - ids.index(pid) - 1))}
    return {"configById": config, "globalVariables": {}, "userNodes": {}, "linkedGlobalVariables": [],
            "playbackConfig": {"speed": 1}, "layout": layout}


def plotjuggler_layout(joints):
    panels = series(joints)
    sizes = ";".join([f"{1.0 / len(panels):.4f}"] * len(panels))
    lines = ["<?xml version='1.0' encoding='UTF-8'?>", "<root>",
             ' <tabbed_widget name="Main Window" parent="main_window">',
             ' <Tab tab_name="rrr_control" containers="1">', "  <Container>",
             f'   <DockSplitter orientation="-" sizes="{sizes}" count="{len(panels)}">']
    for title, paths in panels:
        lines.append(f"    <DockArea name={quoteattr(title)}>")
        lines.append('     <plot style="Lines" mode="TimeSeries" flip_x="false" flip_y="false">')
        for k, (topic, path) in enumerate(paths):
            lines.append(f"      <curve name={quoteattr(topic + '/' + path)} color=\"{COLORS[k % len(COLORS)]}\"/>")
        lines += ["     </plot>", "    </DockArea>"]
    lines += ["   </DockSplitter>", "  </Container>", " </Tab>", ' <currentTabIndex index="0"/>',
              " </tabbed_widget>", ' <use_relative_time_offset enabled="1"/>', "</root>", ""]
    return "\n".join(lines)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--joints", type=int, required=True, help="the arm's joints (1..7: 3 RRR, 6 PUMA 560, 7 Panda)")
    ap.add_argument("--out", default=".")
    a = ap.parse_args()
    if not 1 <= a.joints <= 7:
        ap.error("--joints must be 1..7")
    os.makedirs(a.out, exist_ok=True)
    fox = os.path.join(a.out, "foxglove_layout.json")
    with open(fox, "w") as f:
        json.dump(foxglove_layout(a.joints), f, indent=2)
    pj = os.path.join(a.out, "plotjuggler_layout.xml")
    with open(pj, "w") as f:
        f.write(plotjuggler_layout(a.joints))
    print(fox)
    print(pj)


if __name__ == "__main__":
    main()
