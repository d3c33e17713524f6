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
