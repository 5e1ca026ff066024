#!/usr/bin/env bash
# The main job, end to end, inside a private network namespace (LCM traffic
# never leaves it): lcm-logger records while rrr_control runs a shipped
# configuration in real time, then the log becomes CSV files and plots.
#
#   tools/demo.sh [--robot rrr|puma560|ur5|panda] [DURATION_S] [OUT_DIR]
#       defaults: rrr (config/default.json), 10 s, <repository>/out/<robot>/
#       (whatever the current directory; /out/ is ignored by git, and each
#       robot has its own folder, so one demo never overwrites the other's);
#       puma560 runs config/puma560.json (the PUMA 560, 6 joints, 3-D plots),
#       ur5 config/ur5.json (the UR5's URDF, 6 joints, 3-D plots) and panda
#       config/panda.json (the Panda's URDF, 7 joints, 3-D plots); the two URDF
#       arms need example-robot-data (tools/install_deps.sh).
#       An OUT_DIR given is taken relative to the current directory.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
CONFIG="$ROOT/controller/rrr_control/config/default.json"
ROBOT=rrr
if [ "${1:-}" = "--robot" ]; then
  case "${2:-}" in
    rrr) ;;
    puma560 | ur5 | panda) ROBOT="$2"; CONFIG="$ROOT/controller/rrr_control/config/$ROBOT.json" ;;
    *) echo "demo: --robot must be rrr, puma560, ur5 or panda (got '${2:-}')" >&2; exit 2 ;;
  esac
  shift 2
fi
case "${1:-}" in -*) echo "demo: unknown option '$1' (usage: tools/demo.sh [--robot rrr|puma560|ur5|panda] [DURATION_S] [OUT_DIR])" >&2; exit 2 ;; esac
DURATION="${1:-10}"
OUT_ARG="${2:-$ROOT/out/$ROBOT}"
OUT="$(mkdir -p "$OUT_ARG" && cd "$OUT_ARG" && pwd)"
source "$ROOT/tools/lcm_env.sh"  # PY, LCM_BIN, LOGGER
[ -x "$ROOT/build/bin/rrr_control" ] || { echo "demo: build first (see README)" >&2; exit 2; }
rm -f "$OUT/run.lcmlog"

# lcm-logger is started directly (not through its Python wrapper) so that
# SIGTERM reaches it and it closes the log cleanly. It runs at SCHED_FIFO 10
# (lcm_env.sh), below the loop thread's FIFO 50: it never outranks the loop.
set +e
"$ROOT/tools/netns_run.sh" sh -c "
  $LOGGER --quiet '$OUT/run.lcmlog' & L=\$!
  sleep 0.5
  '$ROOT/build/bin/rrr_control' --config '$CONFIG' --duration '$DURATION' --summary '$OUT/summary.json'; rc=\$?
  sleep 0.3; kill -TERM \$L; wait \$L
  exit \$rc"
rc=$?
set -e
if [ "$rc" -eq 77 ]; then
  # Not a success: without a namespace there is no LCM log, CSV or plots, and
  # publishing on the host's network is not allowed (see the network rule).
  echo "demo: FAILED: no private network namespace could be made here (see the message above)," >&2
  echo "demo: so no LCM log, CSV or plots. Run as root on Linux with iproute2, or run the loop" >&2
  echo "demo: alone without LCM: build/bin/rrr_control --summary $OUT/summary.json" >&2
  exit 77
fi
[ "$rc" -eq 0 ] || { echo "demo: rrr_control exited $rc" >&2; exit "$rc"; }
"$PY" "$ROOT/tools/lcmlog_to_csv.py" "$OUT/run.lcmlog" --out "$OUT/csv"
"$PY" "$ROOT/tools/plot_run.py" "$OUT/run.lcmlog" --summary "$OUT/summary.json" --out "$OUT/plots" --gif
# For Foxglove and PlotJuggler: the log as MCAP, with the torque limits, and a layout for each.
"$PY" "$ROOT/tools/lcmlog_to_mcap.py" "$OUT/run.lcmlog" --summary "$OUT/summary.json" --out "$OUT/run.mcap"
JOINTS="$("$PY" -c 'import json, sys; print(json.load(open(sys.argv[1]))["joints"])' "$OUT/summary.json")"
"$PY" "$ROOT/tools/viewer_layouts.py" --joints "$JOINTS" --out "$OUT/viewers"
echo
echo "demo: log      $OUT/run.lcmlog"
echo "demo: summary  $OUT/summary.json"
echo "demo: CSV      $OUT/csv/"
echo "demo: plots    $OUT/plots/ (joints, tracking_error, torques, tip_path, timing, arm.gif)"
echo "demo: MCAP     $OUT/run.mcap (Foxglove, PlotJuggler; layouts in $OUT/viewers/)"
