#!/usr/bin/env python3
"""Compares cyclictest's histogram (--histfile, 1 us bins) with bikesimd's own latency line at exit."""
import re
import sys


def cyclictest_percentiles(path):
    bins, overflow, maximum = {}, 0, None
    for line in open(path):
        if line.startswith("#"):
            m = re.match(r"# Max Latencies:\s+(\d+)", line)
            if m:
                maximum = int(m.group(1))
            m = re.match(r"# Histogram Overflows:\s+(\d+)", line)
            if m:
                overflow = int(m.group(1))
            continue
        parts = line.split()
        if len(parts) >= 2:
            bins[int(parts[0])] = int(parts[1])
    total = sum(bins.values()) + overflow
    out = {}
    for name, q in (("p50", 0.5), ("p99", 0.99), ("p99.9", 0.999)):
        acc = 0
        out[name] = float("inf")
        for us in sorted(bins):
            acc += bins[us]
            if acc >= q * total:
                out[name] = us + 1  # upper edge of the bin, as bikesimd reports it
                break
    out["max"] = float(maximum) if maximum is not None else float("nan")
    return out


def bikesimd_percentiles(path):
    for line in open(path):
        m = re.search(r"latency_us p50=(\S+) p99=(\S+) p99\.9=(\S+) max=(\S+)", line)
        if m:
            return dict(zip(("p50", "p99", "p99.9", "max"), map(float, m.groups())))
    sys.exit(f"no latency line in {path}")


ct = cyclictest_percentiles(sys.argv[1])
ours = bikesimd_percentiles(sys.argv[2])
print(f"{'wake-up latency [us]':22} {'p50':>8} {'p99':>8} {'p99.9':>8} {'max':>9}")
print(f"{'cyclictest':22} " + " ".join(f"{ct[k]:8.0f}" if k != "max" else f"{ct[k]:9.0f}" for k in ("p50", "p99", "p99.9", "max")))
print(f"{'bikesimd':22} " + " ".join(f"{ours[k]:8.0f}" if k != "max" else f"{ours[k]:9.1f}" for k in ("p50", "p99", "p99.9", "max")))
print(f"{'ratio bikesimd/cyclictest':22} " + " ".join(f"{ours[k] / ct[k]:8.2f}" if k != "max" else f"{ours[k] / ct[k]:9.2f}" for k in ("p50", "p99", "p99.9", "max")))
