#!/usr/bin/env bash
# Starts LCM's lcm-spy with our message classes on the CLASSPATH, so the
# RRR_* channels show decoded. Needs a JDK at build time (the build then makes
# build/lcm_java/rrr_msgs.jar) and a display. On a shared host, run it inside
# the same network namespace as rrr_control, or give an explicit URL:
#
#   tools/lcm_spy.sh [--lcm-url URL]
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
JAR="$ROOT/build/lcm_java/rrr_msgs.jar"
PY="$ROOT/.venv/bin/python"
[ -f "$JAR" ] || { echo "lcm_spy: $JAR not found: install a JDK (default-jdk) and rebuild" >&2; exit 2; }
LCM_BIN="$("$PY" -c 'import lcm, os; print(os.path.join(os.path.dirname(lcm.__file__), "..", "bin"))')"
LCM_JAR="$LCM_BIN/../share/java/lcm.jar"
export CLASSPATH="$JAR:$LCM_JAR${CLASSPATH:+:$CLASSPATH}"
exec "$LCM_BIN/lcm-spy" "$@"
