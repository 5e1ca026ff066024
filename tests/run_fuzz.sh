#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (separate tree under the build
# directory) and runs each for a bounded time from a small seed corpus.
#   tests/run_fuzz.sh SOURCE_DIR BUILD_DIR SECONDS_PER_TARGET
# Exit 77 (CTest: skipped) only when clang is missing. A crash, a leak or a
# timeout fails (exit 1), printing the reproducer's path: libFuzzer's own
# error exit code is 77 by default, so it is set to 1 here.
set -euo pipefail
SRC="$1"; BUILD="$2"; SECS="${3:-60}"
CC=$(command -v clang-14 || command -v clang || true)
CXX=$(command -v clang++-14 || command -v clang++ || true)
if [ -z "$CXX" ]; then echo "run_fuzz: clang not found (./tools/install_deps.sh installs clang-14)"; exit 77; fi
mkdir -p "$BUILD"
cmake -S "$SRC" -B "$BUILD" -DCMAKE_C_COMPILER="$CC" -DCMAKE_CXX_COMPILER="$CXX" -DRRR_FUZZ=ON \
      -DCMAKE_BUILD_TYPE=RelWithDebInfo > "$BUILD/configure.log" 2>&1 || { cat "$BUILD/configure.log"; exit 1; }
cmake --build "$BUILD" -j2 --target fuzz_config fuzz_command > "$BUILD/build.log" 2>&1 || { tail -50 "$BUILD/build.log"; exit 1; }
CORPUS="$BUILD/corpus"
ARTIFACTS="$BUILD/artifacts"
rm -rf "$CORPUS" "$ARTIFACTS" && mkdir -p "$CORPUS/config" "$CORPUS/command" "$ARTIFACTS"
cp "$SRC/controller/rrr_control/config/default.json" "$SRC/controller/rrr_control/config/puma560.json" \
   "$SRC/tests/scenarios/golden_scenario.json" "$CORPUS/config/"
printf '{"loop": {"rate_hz": 500}, "trajectory": [{"tip": [0.3, 0.2], "duration": 1}]}' > "$CORPUS/config/small.json"
# Command seeds: valid messages of each kind, encoded by the generated Python
# types. The fuzz target reads its first byte as a selector (odd: prepend the
# fingerprint to the rest; even: the rest as is), so a whole message follows 0x00.
"$SRC/.venv/bin/python" - "$BUILD/lcm_gen" "$CORPUS/command" <<'PY'
import sys, os
sys.path.insert(0, sys.argv[1])
from rrr_msgs import command_t
out = sys.argv[2]
for i, (kind, n) in enumerate([(1, 1), (1, 3), (2, 0), (3, 0), (4, 0)]):
    c = command_t()
    c.seq, c.kind, c.num_waypoints, c.num_joints = i, kind, n, 3
    c.q = [[0.1 * j, -0.2, 0.3] for j in range(n)]
    c.duration = [1.0] * n
    open(os.path.join(out, f"seed{i}"), "wb").write(b"\x00" + c.encode())
PY
# The seeds (the 5 written above) must reach the decoder as valid commands:
# every call of the target accepts, and there are at least as many calls as seeds. (libFuzzer
# may call the target twice on one input: after a call that left more
# mallocs than frees it runs the input again to look for a leak; so the
# calls are not counted against the seeds for equality.)
report=$(RRR_FUZZ_REPORT=1 "$BUILD/fuzz/fuzz_command" "$CORPUS/command"/seed* 2>&1 | grep "^fuzz_command:" | tail -1 || true)
echo "${report:-fuzz_command: no report}"
decoded=$(echo "$report" | sed -n 's/^fuzz_command: \([0-9]*\) of \([0-9]*\) .*/\1/p')
calls=$(echo "$report" | sed -n 's/^fuzz_command: \([0-9]*\) of \([0-9]*\) .*/\2/p')
seeds=$(ls "$CORPUS/command" | wc -l)
echo "run_fuzz: ${decoded:-0} of ${calls:-0} calls on $seeds command seeds decoded as valid commands"
if [ "$seeds" -lt 5 ] || [ "${decoded:-0}" -ne "${calls:-0}" ] || [ "${calls:-0}" -lt "$seeds" ]; then
  echo "run_fuzz: the command seeds do not reach the decoder"; exit 1
fi

status=0
for target in config command; do
  echo "== fuzz_$target for ${SECS} s"
  log="$BUILD/fuzz_$target.log"
  set +e
  "$BUILD/fuzz/fuzz_$target" -max_total_time="$SECS" -max_len=4096 -print_final_stats=1 \
      -error_exitcode=1 -timeout_exitcode=1 -timeout=10 -artifact_prefix="$ARTIFACTS/$target-" \
      "$CORPUS/$target" > "$log" 2>&1
  rc=$?
  set -e
  grep -E "^#[0-9]+.*(DONE|pulse)|stat::number_of_executed_units|stat::peak_rss" "$log" | tail -3 || true
  if [ "$rc" -ne 0 ]; then
    echo "run_fuzz: fuzz_$target FAILED (exit $rc):"
    grep -E "ERROR|SUMMARY|Test unit written|artifact" "$log" | head -20 || tail -30 "$log"
    ls "$ARTIFACTS"/"$target"-* 2>/dev/null | sed 's/^/run_fuzz: reproducer: /' || true
    status=1
  fi
done
[ "$status" -eq 0 ] && echo "run_fuzz: no crash, leak or timeout in either target"
exit "$status"
