#!/usr/bin/env bash
# The live Foxglove view, end to end, in a private network namespace
# (tools/netns_run.sh; CTest: foxglove_bridge): tools/foxglove_bridge.py
# subscribes to LCM and serves a Foxglove WebSocket; a client speaking the
# Foxglove protocol subscribes to every advertised channel while rrr_control
# runs 3 s at 1 kHz with a trace, with a 1024-count encoder so that the
# measured q differs from the true q_true; every topic must deliver, every
# state published must be delivered or counted lost (at the bridge or between
# the bridge and the client), and the content must match the loop's own trace.
# Bounded: about 15 s.
set -euo pipefail
ROOT="$1"
BUILD="$2"
OUT="$BUILD/tests/foxglove_out"
source "$ROOT/tools/lcm_env.sh"  # PY
rm -rf "$OUT" && mkdir -p "$OUT"
export RRR_LCM_TYPES="$BUILD/lcm_gen"
# The shipped configuration with an encoder of 1024 counts a turn (one count:
# 2 pi / 1024 = 6.1 mrad): q is q_true rounded to a count.
sed 's/"counts_per_rev": 0,/"counts_per_rev": 1024,/' "$ROOT/controller/rrr_control/config/default.json" > "$OUT/config.json"
grep -q '"counts_per_rev": 1024,' "$OUT/config.json" || { echo "check failed: cannot set counts_per_rev in $OUT/config.json"; exit 1; }
"$PY" "$ROOT/tools/foxglove_bridge.py" --port 8765 --duration 15 > "$OUT/bridge.out" 2>&1 & B=$!
sleep 1.5
# The client collects until the run's final status came and 1 s passed without a message (at most 14 s).
"$PY" "$ROOT/tests/check_foxglove_bridge.py" collect ws://127.0.0.1:8765 14 "$OUT/client.json" & C=$!
sleep 1
"$BUILD/bin/rrr_control" --config "$OUT/config.json" --duration 3 --quiet --trace "$OUT/trace.csv" \
  --summary "$OUT/summary.json" > /dev/null
wait $C
kill -INT $B 2>/dev/null || true
wait $B || true
cat "$OUT/bridge.out"
"$PY" "$ROOT/tests/check_foxglove_bridge.py" check "$OUT/client.json" "$OUT/trace.csv" "$OUT/summary.json" \
  "$OUT/bridge.out"
echo "foxglove_bridge: all checks passed"
