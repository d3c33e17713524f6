#!/usr/bin/env bash
# Throughput of `bikesim simulate` as a multiple of real time, three runs back to back in one bench run:
#   --rig none             the Whipple model alone, with its CSV (the baseline of the ratios)
#   --rig virtual          the daemon's loop code on the virtual rig, with its CSV (the figure of the 1000x goal)
#   --rig virtual --no-csv the same loop without writing anything (what the CSV costs)
# Each line: the wall time (as bikesim reports it), x real time, the ratio of its wall time to that of --rig none in
# this same run, and the CPU time (user + sys, all threads: the CSV is formatted on a second thread).
# The CSV goes to /dev/null (a file on tmpfs gives the same figures within noise: bench/loop/throughput.sh ... tmpfs).
# Usage: bench/loop/throughput.sh [BUILD_DIR] [SIMULATED_SECONDS] [/dev/null|tmpfs] [REPEATS]
# With REPEATS > 1 the three runs are repeated in turn and each figure is the smallest of its repeats (the noise of a
# shared machine only ever adds time).
set -euo pipefail
build=${1:-build/release}
seconds=${2:-120}
sink=${3:-/dev/null}
repeats=${4:-1}
x0=22.72,13.15,29.94,42.86
tmp=$(mktemp -d /dev/shm/bikesim-throughput.XXXXXX)
trap 'rm -rf "$tmp"' EXIT
# Prints "WALL_S CPU_S" of one run.
run() {
  local out=(--out /dev/null)
  [[ $sink == tmpfs ]] && out=(--out "$tmp/run.csv")
  [[ " $* " == *" --no-csv "* ]] && out=()
  local timer=()
  echo "nan nan" >"$tmp/cpu"
  [[ -x /usr/bin/time ]] && timer=(/usr/bin/time -f '%U %S' -o "$tmp/cpu")  # Debian package time; else no CPU figure
  "${timer[@]}" "$build/tools/bikesim/bikesim" simulate --speed 5 --x0-deg "$x0" \
    --duration "$seconds" "${out[@]}" "$@" 2>"$tmp/log"
  local wall
  wall=$(sed -n 's/.*in \([0-9.]*\) s ([0-9]*x real time).*/\1/p' "$tmp/log")
  [[ -n $wall ]] || { cat "$tmp/log" >&2; exit 1; }
  echo "$wall $(awk '{ print $1 + $2 }' "$tmp/cpu")"
  rm -f "$tmp/run.csv"
}
labels=("rig none, CSV" "rig virtual, CSV" "rig virtual, no CSV")
args=("--rig none" "--rig virtual" "--rig virtual --no-csv")
wall=(inf inf inf)
cpu=(inf inf inf)
for ((r = 0; r < repeats; r++)); do
  for i in 0 1 2; do
    # shellcheck disable=SC2086
    read -r w c < <(run ${args[$i]})
    wall[$i]=$(awk -v a="$w" -v b="${wall[$i]}" 'BEGIN { print (b == "inf" || a < b) ? a : b }')
    cpu[$i]=$(awk -v a="$c" -v b="${cpu[$i]}" 'BEGIN { print (b == "inf" || a < b) ? a : b }')
  done
done
for i in 0 1 2; do
  awk -v l="${labels[$i]}" -v s="$seconds" -v t="${wall[$i]}" -v base="${wall[0]}" -v c="${cpu[$i]}" \
    'BEGIN { printf "%s: %s s simulated in %.3f s wall = %.0fx real time, %.2fx the wall time of rig none; CPU %.2f s\n",
             l, s, t, s / t, t / base, c }'
done
