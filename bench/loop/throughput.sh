#!/usr/bin/env bash
# Throughput of `bikesim simulate --rig virtual` (the daemon's loop code in virtual time) as a multiple of real time,
# against `--rig none` (the Whipple model alone) as the baseline, both writing the same CSV to /dev/null.
# Usage: bench/loop/throughput.sh [BUILD_DIR] [SIMULATED_SECONDS]
set -euo pipefail
build=${1:-build/release}
seconds=${2:-120}
x0=22.72,13.15,29.94,42.86
for rig in none virtual; do
  "$build/tools/bikesim/bikesim" simulate --rig "$rig" --speed 5 --x0-deg "$x0" --duration "$seconds" --out /dev/null \
    2>&1 | sed -n "s/.*in \([0-9.]*\) s (\([0-9]*\)x real time).*/rig $rig: $seconds s simulated in \1 s wall = \2x real time/p"
done
