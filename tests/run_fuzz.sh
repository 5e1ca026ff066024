#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (separate tree) and runs each for a
# bounded time from a small seed corpus. Exit 77 (skipped) without clang.
#   tests/run_fuzz.sh SOURCE_DIR BUILD_DIR SECONDS_PER_TARGET
set -euo pipefail
SRC="$1"; BUILD="$2"; SECS="${3:-60}"
CC=$(command -v clang-14 || command -v clang || true)
CXX=$(command -v clang++-14 || command -v clang++ || true)
if [ -z "$CXX" ]; then echo "run_fuzz: clang not found (./tools/install_deps.sh installs clang-14)"; exit 77; fi
cmake -S "$SRC" -B "$BUILD" -DCMAKE_C_COMPILER="$CC" -DCMAKE_CXX_COMPILER="$CXX" -DRRR_FUZZ=ON \
      -DCMAKE_BUILD_TYPE=RelWithDebInfo > "$BUILD.configure.log" 2>&1 || { cat "$BUILD.configure.log"; exit 1; }
cmake --build "$BUILD" -j2 --target fuzz_config fuzz_command > "$BUILD.build.log" 2>&1 || { tail -50 "$BUILD.build.log"; exit 1; }
CORPUS="$BUILD/corpus"
rm -rf "$CORPUS" && mkdir -p "$CORPUS/config" "$CORPUS/command"
cp "$SRC/app/config/default.json" "$SRC/tests/scenarios/golden_scenario.json" "$CORPUS/config/"
printf '{"loop": {"rate_hz": 500}, "trajectory": [{"tip": [0.3, 0.2], "duration": 1}]}' > "$CORPUS/config/small.json"
# Command seeds: valid messages of each kind, encoded by the generated Python types.
"$SRC/.venv/bin/python" - "$BUILD/lcm_gen" "$CORPUS/command" <<'PY'
import sys, os
sys.path.insert(0, sys.argv[1])
from rrr_msgs import command_t
out = sys.argv[2]
for i, (kind, n) in enumerate([(1, 1), (1, 3), (2, 0), (3, 0), (4, 0)]):
    c = command_t()
    c.seq, c.kind, c.num_waypoints = i, kind, n
    c.q = [[0.1 * j, -0.2, 0.3] for j in range(n)]
    c.duration = [1.0] * n
    data = c.encode()
    open(os.path.join(out, f"seed{i}"), "wb").write(b"\x00" + data)  # first byte even: used as is
PY
for target in config command; do
  echo "== fuzz_$target for ${SECS} s"
  "$BUILD/fuzz/fuzz_$target" -max_total_time="$SECS" -max_len=4096 -print_final_stats=1 "$CORPUS/$target" 2>&1 \
    | grep -E "^#[0-9]+.*(DONE|pulse)|stat::number_of_executed_units|stat::peak_rss|ERROR|SUMMARY" | tail -5
done
echo "run_fuzz: no crash in either target"
