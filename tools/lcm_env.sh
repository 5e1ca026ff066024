# Sourced by the LCM scripts (demo, tests, benchmarks): the project's Python,
# the lcm wheel's binaries, and the logger command. The logger runs with a
# real-time priority where permitted, as one would on a rig, so that a busy
# machine does not starve it into dropping datagrams.
ROOT="${ROOT:-$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)}"
PY="$ROOT/.venv/bin/python"
LCM_BIN="$("$PY" -c 'import lcm, os; print(os.path.join(os.path.dirname(lcm.__file__), "..", "bin"))')"
LOGGER="$LCM_BIN/lcm-logger"
if chrt -f 10 true 2>/dev/null; then LOGGER="chrt -f 10 $LOGGER"; fi
