#!/usr/bin/env bash
# Builds the project with a sanitizer in a separate tree and runs the tests:
#   address,undefined -> every test except the malloc-counting one (label alloc),
#                        the in-process LCM ones (label memq, see below), the
#                        60 s load runs (label load: throughput, not memory; they
#                        run in the normal build) and the Python tools (label
#                        tools: nothing of ours is compiled there);
#   thread            -> the threaded parts: ring, loop, LCM publisher and command server
#                        (labels ring, loop, faults, lcm, memq: only their binaries are built).
#   tests/run_sanitized.sh SOURCE_DIR BUILD_DIR SANITIZERS
# -g1: line tables for the sanitizers' stack traces, without -g's variable
# tracking (GCC gave up on it for the 7-joint mass matrix, "variable tracking
# size limit exceeded", after spending the time).
set -euo pipefail
SRC="$1"; BUILD="$2"; SAN="$3"
mkdir -p "$BUILD"
cmake -S "$SRC" -B "$BUILD" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DRRR_SANITIZE="$SAN" -DRRR_NESTED=ON \
      -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" > "$BUILD/configure.log" 2>&1 || { cat "$BUILD/configure.log"; exit 1; }
# thread: only the binaries of the groups it runs (tests/CMakeLists.txt, tsan_tests).
targets=()
if [ "$SAN" = "thread" ]; then targets=(--target tsan_tests); fi
cmake --build "$BUILD" -j2 "${targets[@]}" > "$BUILD/build.log" 2>&1 || { tail -50 "$BUILD/build.log"; exit 1; }
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:suppressions=$SRC/tests/tsan.supp"
if [ "$SAN" = "thread" ]; then
  # One test at a time: the real-time tests' timing (test_faults) is what
  # they check, and a TSan'd ring test spinning on both cores next to them
  # made their ticks late (tick 23 started 40.5 ms late, 3 runs in 17).
  # The groups are the ones tsan_tests built. A binary whose test list was
  # not discovered shows as an unlabelled <name>_NOT_BUILT entry and would
  # silently drop out of -L: none of them may.
  for f in tsan_labels.txt tsan_binaries.txt; do
    [ -s "$BUILD/$f" ] || { echo "run_sanitized: $BUILD/$f missing (tests/CMakeLists.txt writes it)"; exit 1; }
  done
  labels="$(cat "$BUILD/tsan_labels.txt")"
  binaries="$(cat "$BUILD/tsan_binaries.txt")"
  unbuilt="$(ctest --test-dir "$BUILD" -N | grep -oE "($(echo "$binaries" | tr ' ' '|'))_NOT_BUILT" | sort -u | tr '\n' ' ' || true)"
  [ -z "$unbuilt" ] || { echo "run_sanitized: not built under ThreadSanitizer: $unbuilt"; exit 1; }
  echo "run_sanitized: $(echo "$binaries" | wc -w) test binaries under ThreadSanitizer"
  ctest --test-dir "$BUILD" -L "$labels" --output-on-failure -j1
else
  # memq: under ASan, liblcm's in-process provider crashes inside its own
  # dispatch (reading a pointer whose value is the process id) before any of
  # our code runs; it does not happen in normal builds, and the cross-process
  # LCM path is tested in the namespace test. Left out here, noted in README.
  # planner: CasADi loads its solver plugins with dlopen(RTLD_DEEPBIND),
  # which the sanitizer runtime refuses ("incompatible with sanitizer
  # runtime", google/sanitizers#611); the planner's model (planner_model)
  # runs here, its solves in the main build only.
  ctest --test-dir "$BUILD" -LE "alloc|memq|load|tools|^planner$" --output-on-failure -j2
fi
