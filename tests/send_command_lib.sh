# Sourced by the netns scripts that drive rrr_control with tools/send_command.py
# (send_command_run.sh, planner_send_run.sh): given ROOT, BUILD and OUT, it
# sets PY (the project's Python), RRR_LCM_TYPES and SEND, makes OUT afresh,
# and defines fail and send.
source "$ROOT/tools/lcm_env.sh"  # PY
rm -rf "$OUT" && mkdir -p "$OUT"
export RRR_LCM_TYPES="$BUILD/lcm_gen"
SEND="$ROOT/tools/send_command.py"

fail() { echo "check failed: $*" >&2; exit 1; }

# send NAME EXPECTED_RC ARGS...: runs the tool, keeps its output in $OUT/NAME.out.
send() {
  local name="$1" want="$2"; shift 2
  set +e
  "$SEND" "$@" > "$OUT/$name.out" 2>&1
  local rc=$?
  set -e
  sed "s/^/  $name: /" "$OUT/$name.out"
  [ "$rc" -eq "$want" ] || fail "$name: send_command.py exited $rc, expected $want"
}
