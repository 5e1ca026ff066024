#!/usr/bin/env bash
# Cross-process LCM test, run inside a private network namespace by
# tools/netns_run.sh (CTest: lcm_netns). Bounded: about 15 s.
#   1. rrr_control at 1 kHz for 5 s with lcm-logger recording: every tick is
#      published; the log may lack some (lcm-logger's LCM queue holds 30
#      messages, 15 ms at 1 kHz); each is counted from the ticks and reported by
#      the CSV converter; the converter and the plotting tool are checked on it.
#   2. rrr_control with commands from another process: a trajectory, invalid
#      commands, a malformed message, then an emergency stop (and its
#      zero-torque sample).
#   3. the live plot while rrr_control runs at 5 kHz (batched messages, on the
#      batch channel): every sample published is drawn or counted as lost.
#   4. the PUMA 560 (config/puma560.json) for 3 s with lcm-logger: six joints
#      in every message, the CSV and the plots (two columns of joints, the 3-D
#      tip path and animation).
set -euo pipefail
ROOT="$1"
BUILD="$2"
OUT="$BUILD/tests/netns_out"
source "$ROOT/tools/lcm_env.sh"  # PY, LCM_BIN, LOGGER
rm -rf "$OUT" && mkdir -p "$OUT"
export RRR_LCM_TYPES="$BUILD/lcm_gen"

echo "== run 1: 5 s at 1 kHz with lcm-logger"
$LOGGER --quiet "$OUT/run1.lcmlog" & L=$!
sleep 0.5
"$BUILD/bin/rrr_control" --duration 5 --quiet --summary "$OUT/run1_summary.json" > "$OUT/run1.out"
sleep 0.5
kill -TERM $L; wait $L || true
# The kernel's UDP counters in this namespace: RcvbufErrors counts datagrams a
# full receive buffer refused, should the log come up short.
awk '/^Udp:/' /proc/net/snmp
"$PY" "$ROOT/tools/lcmlog_to_csv.py" "$OUT/run1.lcmlog" --out "$OUT/run1_csv" 2> "$OUT/run1_csv.err"; cat "$OUT/run1_csv.err" >&2
"$PY" "$ROOT/tools/plot_run.py" "$OUT/run1.lcmlog" --summary "$OUT/run1_summary.json" --out "$OUT/run1_plots" --gif
"$PY" "$ROOT/tests/check_lcm_run.py" telemetry "$OUT/run1.lcmlog" "$OUT/run1_csv" "$OUT/run1_csv.err" "$OUT/run1_plots" "$OUT/run1_summary.json"

echo "== run 2: commands from another process"
$LOGGER --quiet "$OUT/run2.lcmlog" & L=$!
sleep 0.5
set +e
"$BUILD/bin/rrr_control" --duration 8 --quiet --summary "$OUT/run2_summary.json" > "$OUT/run2.out" & C=$!
"$PY" "$ROOT/tests/check_lcm_run.py" send
wait $C; rc=$?
set -e
sleep 0.5
kill -TERM $L; wait $L || true
echo "rrr_control exit code: $rc (3 = emergency stop)"
[ "$rc" -eq 3 ]
"$PY" "$ROOT/tests/check_lcm_run.py" commands "$OUT/run2.lcmlog" "$OUT/run2_summary.json"
# The tools on a log with commands and malformed messages in it: nothing
# dropped silently (commands get their CSV, the bad ones are counted).
"$PY" "$ROOT/tools/lcmlog_to_csv.py" "$OUT/run2.lcmlog" --out "$OUT/run2_csv" > "$OUT/run2_csv.out" 2> "$OUT/run2_csv.err"
"$PY" "$ROOT/tools/plot_run.py" "$OUT/run2.lcmlog" --out "$OUT/run2_plots" > /dev/null 2> "$OUT/run2_plots.err"
"$PY" "$ROOT/tests/check_lcm_run.py" tools "$OUT/run2_csv" "$OUT/run2_csv.err" "$OUT/run2_plots.err"
echo "== run 3: the live plot at 5 kHz (batched)"
# The plot says when it listens; the run starts only then, so every sample it
# lacks was lost on the way (it reports them, counted against the sender's).
"$PY" "$ROOT/tools/plot_run.py" --live --duration 60 --until-stop --window 2 --out "$OUT/live" > "$OUT/live.out" 2>&1 & P=$!
for _ in $(seq 300); do grep -q "^live: listening" "$OUT/live.out" && break; sleep 0.1; done
"$BUILD/bin/rrr_control" --rate 5000 --duration 2.5 --quiet --summary "$OUT/run3_summary.json" > "$OUT/run3.out"
wait $P
cat "$OUT/live.out"
"$PY" "$ROOT/tests/check_lcm_run.py" live "$OUT/live" "$OUT/live.out" "$OUT/run3_summary.json"
echo "== run 4: the PUMA 560, 3 s at 1 kHz with lcm-logger"
$LOGGER --quiet "$OUT/puma.lcmlog" & L=$!
sleep 0.5
"$BUILD/bin/rrr_control" --config "$ROOT/controller/rrr_control/config/puma560.json" --duration 3 --quiet \
  --summary "$OUT/puma_summary.json" > "$OUT/puma.out"
sleep 0.5
kill -TERM $L; wait $L || true
"$PY" "$ROOT/tools/lcmlog_to_csv.py" "$OUT/puma.lcmlog" --out "$OUT/puma_csv"
"$PY" "$ROOT/tools/plot_run.py" "$OUT/puma.lcmlog" --summary "$OUT/puma_summary.json" --out "$OUT/puma_plots" --gif
"$PY" "$ROOT/tests/check_lcm_run.py" puma "$OUT/puma.lcmlog" "$OUT/puma_csv" "$OUT/puma_plots" "$OUT/puma_summary.json"
echo "lcm_netns: all checks passed"
