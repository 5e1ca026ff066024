#!/usr/bin/env python3
"""Converts an .lcmlog of rrr_control into CSV files, one per channel, each with
a header naming every column and its unit (the state's frame origins, at
q_true and at the measured q, as frame{k}_{x,y,z}_m and
frame{k}_measured_{x,y,z}_m). State batches (RRR_STATE_BATCH) are
expanded into one row per tick; commands (RRR_COMMAND) get a row each, and
so do the planner's solves (RRR_PLAN: status, times, clearance, the goal,
the last predicted node and the spheres). The
adaptive law's estimates (RRR_PARAMETERS) get a row per message, theta^ and
the plant's truth per parameter ({symbol}_hat_{unit}, {symbol}_true_{unit};
an empty cell where there is no truth), and a second file,
RRR_PARAMETERS_table.csv, with one row per parameter: name, unit, theta^(0),
Gamma and truth, which do not change in a run.
Messages of unknown types and undecodable ones are counted and skipped (listed
at the end, per channel); nothing already converted is lost. Ticks missing from
a state channel (UDP multicast may lose datagrams at a busy receiver) are
found from the tick numbers and reported per channel: never a silent gap.

  lcmlog_to_csv.py LOG [--out DIR] [--types-path build/lcm_gen]
"""
import argparse
import csv
import itertools
import os
import sys

from rrr_tools import common


def convert(log_path, out_dir, rrr_msgs):
    import lcm
    dec = common.decoders(rrr_msgs)
    os.makedirs(out_dir, exist_ok=True)
    writers, files, counts, unknown, malformed = {}, {}, {}, {}, {}
    joints = {}  # state channel -> the (joints, motors, sliding, disturbance) counts of its CSV header
    frames = {}  # state channel -> the frame origins of its CSV header (the arm's, from its first sample)
    gaps = {}  # state channel -> the ticks seen on it, in log order
    parameter_names = {}  # parameter channel -> the names of its CSV header (its first message's)

    def writer(channel, header):
        if channel not in writers:
            path = os.path.join(out_dir, f"{channel}.csv")
            files[channel] = open(path, "w", newline="")  # noqa: SIM115 (closed in the finally below)
            writers[channel] = csv.writer(files[channel])
            writers[channel].writerow(header)
            counts[channel] = 0
        return writers[channel]

    try:
        log = lcm.EventLog(log_path, "r")
    except OSError as e:
        sys.exit(f"error: cannot read {log_path}: {e}")
    try:
        for event in log:
            kind_fn = dec.get(event.data[:8])
            if kind_fn is None:
                if event.channel == "LCM_SELF_TEST":  # LCM's own start-up probe
                    continue
                unknown[event.channel] = unknown.get(event.channel, 0) + 1
                continue
            kind, decode = kind_fn
            try:
                msg = decode(event.data)
            except Exception:  # truncated or corrupt (e.g. a malformed command someone sent)
                malformed[event.channel] = malformed.get(event.channel, 0) + 1
                continue
            samples = [msg] if kind == "state" else msg.samples if kind == "state_batch" else []
            if samples and joints.setdefault(event.channel, shape(samples[0])) != shape(samples[0]):
                # One table per channel: a message for an arm of another size (or
                # other estimates) does not fit it.
                malformed[event.channel] = malformed.get(event.channel, 0) + 1
                continue
            if samples:
                nf = frames.setdefault(event.channel, samples[0].num_frames)
            if kind == "state":
                columns = common.state_columns_of(msg, nf)
                writer(event.channel, columns).writerow(common.state_row(msg, nf))
                note_tick(gaps, event.channel, msg.tick)
            elif kind == "state_batch":
                if not samples:
                    continue
                w = writer(event.channel, common.state_columns_of(samples[0], nf))
                for s in msg.samples:
                    w.writerow(common.state_row(s, nf))
                    note_tick(gaps, event.channel, s.tick)
                    counts[event.channel] += 1
                continue
            elif kind == "timing":
                writer(event.channel, common.TIMING_COLUMNS).writerow(common.timing_row(msg))
            elif kind == "status":
                writer(event.channel, common.STATUS_COLUMNS).writerow(common.status_row(msg))
            elif kind == "command":
                writer(event.channel, common.COMMAND_COLUMNS).writerow(common.command_row(msg))
            elif kind == "plan":
                writer(event.channel, common.PLAN_COLUMNS).writerow(common.plan_row(msg))
            elif kind == "parameters":
                if parameter_names.setdefault(event.channel, list(msg.names)) != list(msg.names):
                    malformed[event.channel] = malformed.get(event.channel, 0) + 1  # another run's parameter set
                    continue
                if event.channel not in writers:
                    table = event.channel + "_table"
                    writer(table, common.PARAMETER_TABLE_COLUMNS).writerows(common.parameter_table(msg))
                    counts[table] = msg.num_parameters
                writer(event.channel, common.parameter_columns(msg.names)).writerow(common.parameter_row(msg))
            else:  # a kind this converter has no table for: say so, never drop it silently
                unknown[event.channel] = unknown.get(event.channel, 0) + 1
                continue
            counts[event.channel] += 1
    finally:
        for f in files.values():
            f.close()
    return counts, unknown, malformed, gaps


def shape(m):
    """What fixes a state CSV's columns: the joint, motor, sliding and observer counts."""
    return (m.num_joints, m.num_motors, m.num_sliding, m.num_disturbance)


def note_tick(ticks, channel, tick):
    ticks.setdefault(channel, []).append(tick)


def missing_ticks(ticks):
    """Ticks absent from one state channel. The state is published every
    publish_every-th tick (plus the final safe-stop sample, off that grid), so
    the stride is the most common step between ticks; every tick of the grid
    between the first and the last one seen should be there. Returns
    (ticks missing, gaps, first missing tick)."""
    steps = [b - a for a, b in itertools.pairwise(ticks) if b > a]
    if not steps:
        return 0, 0, None
    stride = max(set(steps), key=steps.count)
    grid = [t for t in ticks if t % stride == ticks[0] % stride]
    missing = n_gaps = 0
    first = None
    for a, b in itertools.pairwise(grid):
        if b > a + stride:
            missing += (b - a) // stride - 1
            n_gaps += 1
            first = a + stride if first is None else first
    return missing, n_gaps, first


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("log")
    ap.add_argument("--out", default=None, help="output folder (default: LOG without extension + '_csv')")
    ap.add_argument("--types-path", default=None)
    a = ap.parse_args()
    rrr_msgs = common.import_types(a.types_path)
    out = a.out or os.path.splitext(a.log)[0] + "_csv"
    counts, unknown, malformed, gaps = convert(a.log, out, rrr_msgs)
    for ch, n in sorted(counts.items()):
        print(f"{os.path.join(out, ch + '.csv')}: {n} rows")
    for ch, n in sorted(unknown.items()):
        print(f"skipped {n} messages of unknown type on {ch}", file=sys.stderr)
    for ch, n in sorted(malformed.items()):
        print(f"skipped {n} undecodable messages on {ch}", file=sys.stderr)
    for ch, ticks in sorted(gaps.items()):
        missing, n_gaps, first = missing_ticks(ticks)
        if missing:
            print(f"{ch}: {missing} ticks missing in {n_gaps} gaps (first missing tick {first});"
                  " the datagrams were lost in transport", file=sys.stderr)
    if not counts:
        sys.exit(f"error: no rrr_control messages in {a.log}")


if __name__ == "__main__":
    main()
