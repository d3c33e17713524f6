# Shared by the vcan scripts (tests/can/can_rig_vcan.sh, tests/daemon/daemon_vcan.sh): the rig emulator bikesim-rig on
# vcan0 in the background. Needs RIG (the bikesim-rig executable), WORK (the logs' folder) and checks.sh sourced.
# Source it: . "$(dirname "$0")/../support/rig_emulator.sh"
# `start_rig NAME CONFIG [ARGS...]` starts it with CONFIG and ARGS, its stderr in $WORK/NAME.rig.log, and waits up to
# 10 s (the guest is slow) for it to emulate the drive, a failed check otherwise; `stop_rig` ends it.
RIG_PID=
start_rig() {
  local name=$1 config=$2
  shift 2
  "$RIG" --can vcan0 --config "$config" "$@" 2> "$WORK/$name.rig.log" &
  RIG_PID=$!
  wait_for_log "$WORK/$name.rig.log" "emulating drive node" 100 && return 0
  bad "$name: the emulator did not come up"
  cat "$WORK/$name.rig.log"
}
stop_rig() {
  kill -TERM "$RIG_PID" 2> /dev/null
  wait "$RIG_PID" 2> /dev/null
}
