#!/usr/bin/env bash
# Self-test of tests/vm/run-in-vm, run on the host (ctest vcan.harness): exit statuses are propagated, a hang is
# killed with the timeout status, a panic gives the harness status, the guest has vcan0, the caller's cwd and
# environment, separate stdout/stderr, the shared folder read-write and the host root protected.
#   test-harness.sh SCRATCH_DIR     (a folder inside a tree shared read-write, e.g. the build dir)
set -uo pipefail
run=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/run-in-vm
scratch=${1:?usage: test-harness.sh SCRATCH_DIR}
mkdir -p "$scratch"
scratch=$(cd "$scratch" && pwd -P)
cd "$scratch" || exit 1
rm -f ./*.out ./*.err ./*.status from-guest
failures=0
passes=0
check() {  # check <description> <command...>
  local what=$1
  shift
  if "$@"; then
    echo "ok   - $what"
    passes=$((passes + 1))
  else
    echo "FAIL - $what"
    failures=$((failures + 1))
  fi
}

# The hang starts first and sleeps (an idle guest costs little CPU) while the other guests boot one after the
# other: SMP guests booted in parallel on a loaded host slow each other down badly (vCPUs spinning on locks held
# by descheduled vCPUs), so nothing else runs in parallel.
"$run" --timeout 20 -- sh -c 'echo started; sleep 600' >hang.out 2>hang.err &
hang_pid=$!
for _ in $(seq 300); do grep -q started hang.out 2>/dev/null && break; sleep 0.1; done

status_of() {  # status_of <label> <run-in-vm args...>: the status lands in <label>.status
  local label=$1
  shift
  "$run" "$@" >"$label.out" 2>"$label.err"
  echo $? >"$label.status"
}
status_of false -- false
status_of exit3 -- sh -c 'exit 3'
status_of panic -- sh -c 'echo c >/proc/sysrq-trigger'
# A guest that dies before init starts the command is booted again (3 attempts), then reported as a harness failure.
# (mem=8M makes the kernel panic within a fraction of a second of boot: a cheap stand-in for emulation trouble.)
BIKESIM_VM_KERNEL_ARGS=mem=8M status_of early -- true
# init's own failures (here: a module the kernel refuses) are reported at once, without another boot.
BIKESIM_VM_KERNEL_ARGS=module_blacklist=vcan status_of initfail -- true

probe=/etc/bikesim-vm-harness-probe-$$
BIKESIM_HARNESS_PROBE="a b'c" "$run" -- bash -c '
  echo "cwd=$(pwd)"
  echo "env=$BIKESIM_HARNESS_PROBE"
  echo "to stderr" >&2
  ip link show vcan0 >/dev/null && echo "vcan0=$(cat /sys/class/net/vcan0/operstate)"
  test ! -e /sys/kernel/realtime && echo "kernel=standard"
  echo written >from-guest
  echo scratch >'"$probe"' && echo "overlay-write=ok"
  test -t 1 || echo "stdout=pipe"
  uname -r
  true' >combined.out 2>combined.err
s=$?
check "combined probe ending in true -> 0 (got $s)" test "$s" -eq 0
check "same working directory" grep -qx "cwd=$scratch" combined.out
check "environment passed (with quoting)" grep -qx "env=a b'c" combined.out
check "stderr separate from stdout" bash -c "grep -qx 'to stderr' combined.err && ! grep -q 'to stderr' combined.out"
check "vcan0 exists and is up" grep -Eqx 'vcan0=(up|unknown)' combined.out
check "standard kernel without --rt" grep -qx "kernel=standard" combined.out
check "shared folder is read-write" grep -qx written from-guest
check "writes elsewhere land in the tmpfs overlay" grep -qx "overlay-write=ok" combined.out
check "... and never on the host root" test ! -e "$probe"
check "the command's stdout is a pipe, not a tty" grep -qx "stdout=pipe" combined.out
check "guest runs Debian's kernel, not the host's" bash -c "! grep -qx '$(uname -r)' combined.out"

"$run" --no-such-option -- true 2>badopt.err; s=$?
check "bad option -> 125 without booting (got $s)" test "$s" -eq 125

for t in "false 1" "exit3 3" "panic 125" "early 125" "initfail 125"; do
  set -- $t
  s=$(cat "$1.status" 2>/dev/null)
  check "$1 -> $2 (got ${s:-nothing})" test "${s:-x}" = "$2"
done
check "panic reported as such" grep -q "panicked" panic.err
check "an init failure names its cause and is not retried" \
  bash -c "grep -q 'insmod vcan.ko failed' initfail.err && ! grep -q 'booting again' initfail.err"
check "a panic after the command started is not retried" bash -c "! grep -q 'booting again' panic.err"
check "a guest dying before the command is booted again, 3 times in all" \
  bash -c "grep -q 'attempt 1); booting again' early.err && grep -q 'attempt 2); booting again' early.err && ! grep -q 'attempt 3)' early.err"

wait "$hang_pid"; s=$?
check "hang killed by the timeout -> 124 (got $s)" test "$s" -eq 124
check "the hung command had started" grep -qx started hang.out
check "timeout reported as such" grep -q "timeout" hang.err

echo "$passes passed, $failures failed"
((failures == 0))
