#!/usr/bin/env bash
# The main job, end to end, inside a private network namespace (LCM traffic
# never leaves it): lcm-logger records while rrr_control runs its default
# configuration in real time, then the log becomes CSV files and plots.
#
#   tools/demo.sh [DURATION_S] [OUT_DIR]       (defaults: 10 s, ./out)
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
DURATION="${1:-10}"
OUT="$(mkdir -p "${2:-out}" && cd "${2:-out}" && pwd)"
source "$ROOT/tools/lcm_env.sh"  # PY, LCM_BIN, LOGGER
[ -x "$ROOT/build/bin/rrr_control" ] || { echo "demo: build first (see README)" >&2; exit 2; }
rm -f "$OUT/run.lcmlog"

# lcm-logger is started directly (not through its Python wrapper) so that
# SIGTERM reaches it and it closes the log cleanly.
set +e
"$ROOT/tools/netns_run.sh" sh -c "
  $LOGGER --quiet '$OUT/run.lcmlog' & L=\$!
  sleep 0.5
  '$ROOT/build/bin/rrr_control' --duration '$DURATION' --summary '$OUT/summary.json'; rc=\$?
  sleep 0.3; kill -TERM \$L; wait \$L
  exit \$rc"
rc=$?
set -e
if [ "$rc" -eq 77 ]; then
  echo "demo: no network namespace here; running without LCM (summary only)" >&2
  "$ROOT/build/bin/rrr_control" --duration "$DURATION" --summary "$OUT/summary.json"
  exit $?
fi
[ "$rc" -eq 0 ] || { echo "demo: rrr_control exited $rc" >&2; exit "$rc"; }
"$PY" "$ROOT/tools/lcmlog_to_csv.py" "$OUT/run.lcmlog" --out "$OUT/csv"
"$PY" "$ROOT/tools/plot_run.py" "$OUT/run.lcmlog" --summary "$OUT/summary.json" --out "$OUT/plots" --gif
echo
echo "demo: log      $OUT/run.lcmlog"
echo "demo: summary  $OUT/summary.json"
echo "demo: CSV      $OUT/csv/"
echo "demo: plots    $OUT/plots/ (joints, tracking_error, torques, tip_path, timing, arm.gif)"
