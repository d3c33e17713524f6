#!/usr/bin/env bash
# Wake-up latency of bikesimd's 1 kHz loop against cyclictest (rt-tests) at the same SCHED_FIFO priority and period,
# back to back on this machine. Prints p50/p99/p99.9/max for both and the ratio ours/cyclictest.
# Usage: bench/loop/loop_vs_cyclictest.sh [BUILD_DIR] [SECONDS]   (run as root for SCHED_FIFO + mlockall)
set -euo pipefail
build=${1:-build/release}
seconds=${2:-30}
priority=80
here=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
loops=$((seconds * 1000))

# cyclictest: one thread, 1000 us interval, clock_nanosleep absolute (default), mlockall (-m), histogram in us.
cyclictest -q -m -p "$priority" -i 1000 -l "$loops" -h 2000 --histfile="$work/cyclictest.hist" >/dev/null

# bikesimd: the same priority and period, the virtual rig, the histogram from the ring header at the end.
cat >"$work/bench.toml" <<TOML
[loop]
require_rt = true
priority = $priority
[ipc]
ring_path = "/dev/shm/bikesim-bench-$$"
control_socket = "$work/control.sock"
[dds]
enabled = false
TOML
"$build/daemon/bikesimd" --config "$work/bench.toml" --duration "$seconds" >"$work/daemon.log" 2>&1

python3 "$here/latency_report.py" "$work/cyclictest.hist" "$work/daemon.log"
