# Shared by the shell-script tests: `check WHAT CMD...` runs CMD and prints "ok   - WHAT" or "FAIL - WHAT";
# `failures` counts the failed checks. Source it: . "$(dirname "$0")/../support/checks.sh"
failures=0
ok() { echo "ok   - $*"; }
bad() { echo "FAIL - $*"; failures=$((failures + 1)); }
check() {
  local what=$1
  shift
  if "$@"; then ok "$what"; else bad "$what"; fi
}
# `fresh_dir DIR`: DIR empty (a test's work folder, left by the previous run).
fresh_dir() { rm -rf "$1" && mkdir -p "$1"; }
# `wait_for_log FILE PATTERN TRIES`: true once FILE (a child's log) has a line matching PATTERN, checked every
# 0.1 s, at most TRIES times.
wait_for_log() {
  for _ in $(seq "$3"); do
    grep -q "$2" "$1" 2> /dev/null && return 0
    sleep 0.1
  done
  return 1
}
