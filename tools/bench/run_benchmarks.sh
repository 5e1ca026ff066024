#!/usr/bin/env bash
# The benchmark suite, one command (not part of the test suite):
#
#   tools/bench/run_benchmarks.sh [--quick]
#
# Runs every benchmark on this machine, prints the tables, and writes JSON
# and a Pareto plot (integrator cost against error) to build/bench/.
# Full run: about 15 minutes (bench_integrators, 9 of them, mostly its stiff rows;
# 60 s of 1 kHz telemetry among the rest); --quick: about 2.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
BUILD="$ROOT/build"
OUT="$BUILD/bench"
QUICK=0
[ "${1:-}" = "--quick" ] && QUICK=1
mkdir -p "$OUT"
for b in bench_dynamics bench_plant bench_integrators bench_loop bench_rt bench_subscriber rrr_control; do
  [ -x "$BUILD/bin/$b" ] || { echo "run_benchmarks: $BUILD/bin/$b missing: build first (see README)" >&2; exit 2; }
done
if [ "$QUICK" -eq 1 ]; then REP=3; RT_S=2; T1=5; T10=3; else REP=7; RT_S=10; T1=60; T10=10; fi

echo "# machine: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), $(nproc) cores, $(uname -r)"
echo "# $(date -u +%Y-%m-%dT%H:%M:%SZ), repeats $REP"
echo; echo "## dynamics (ns per call)"
"$BUILD/bin/bench_dynamics" --repeats "$REP" --json "$OUT/dynamics.json"
echo; echo "## plant integrators (10 s at 1 kHz)"
"$BUILD/bin/bench_plant" --repeats "$REP" --json "$OUT/plant.json"
echo; echo "## integrators on flexible joints and stick-slip friction (1e-6 rad end error)"
if [ "$QUICK" -eq 1 ]; then IQ=--quick; else IQ=; fi
"$BUILD/bin/bench_integrators" --repeats 3 $IQ --json "$OUT/integrators.json" --markdown "$OUT/integrators.md"
echo; echo "## full tick in offline mode"
"$BUILD/bin/bench_loop" --repeats "$REP" --json "$OUT/loop.json"
echo; echo "## full tick in offline mode, the PUMA 560 (config/puma560.json)"
"$BUILD/bin/bench_loop" --repeats "$REP" --config "$ROOT/controller/rrr_control/config/puma560.json" --json "$OUT/loop_puma560.json"
echo; echo "## the adaptive PUMA 560 against computed torque (config/puma560_adaptive_payload.json; RK4: the cheapest plant, the harshest ratio)"
"$BUILD/bin/bench_loop" --repeats "$REP" --integrator rk4 --config "$ROOT/controller/rrr_control/config/puma560_adaptive_payload.json" --json "$OUT/loop_adaptive.json"
if [ -x "$BUILD/bin/bench_pinocchio" ]; then
  echo; echo "## PUMA 560 rigid-body dynamics against Pinocchio (built with -DRRR_PINOCCHIO_BENCH=ON)"
  "$BUILD/bin/bench_pinocchio" --json "$OUT/pinocchio.json"
fi
echo; echo "## real time: wake latency and overruns, control loop against a bare sleep loop"
"$BUILD/bin/bench_rt" --seconds "$RT_S" --json "$OUT/rt.json"
echo; echo "## telemetry over LCM (network namespace): published, received, lost"
"$ROOT/tools/bench/bench_telemetry.sh" "$BUILD" "$OUT/telemetry" "$T1" "$T10" > "$OUT/telemetry.jsonl"
"$ROOT/.venv/bin/python" "$ROOT/tools/bench/summarize.py" "$OUT"
