#!/usr/bin/env bash
# Throughput of `bikesim simulate` as a multiple of real time, three runs back to back in one bench run:
#   --rig none            the Whipple model alone, with its CSV (baseline 1)
#   --rig virtual         the daemon's loop code on the virtual rig, with its CSV (the figure of the 1000x goal)
#   --rig virtual --no-csv the same loop without writing anything (baseline 2: what the CSV costs)
# The CSV goes to /dev/null (a file on tmpfs gives the same figures within noise: bench/loop/throughput.sh ... tmpfs).
# Usage: bench/loop/throughput.sh [BUILD_DIR] [SIMULATED_SECONDS] [/dev/null|tmpfs]
set -euo pipefail
build=${1:-build/release}
seconds=${2:-120}
sink=${3:-/dev/null}
x0=22.72,13.15,29.94,42.86
tmp=$(mktemp -d /dev/shm/bikesim-throughput.XXXXXX)
trap 'rm -rf "$tmp"' EXIT
run() {
  local label=$1
  shift
  local out=(--out /dev/null)
  [[ $sink == tmpfs ]] && out=(--out "$tmp/$RANDOM.csv")
  [[ " $* " == *" --no-csv "* ]] && out=()
  "$build/tools/bikesim/bikesim" simulate --speed 5 --x0-deg "$x0" --duration "$seconds" "${out[@]}" "$@" 2>&1 |
    sed -n "s/.*in \([0-9.]*\) s (\([0-9]*\)x real time).*/$label: $seconds s simulated in \1 s wall = \2x real time/p"
}
run "rig none, CSV" --rig none
run "rig virtual, CSV" --rig virtual
run "rig virtual, no CSV" --rig virtual --no-csv
