#!/usr/bin/env python3
"""The soak's report (bench/soak/run): reads the work folder, prints the figures, exits 0 only when nothing was
lost, nothing grew, no fault occurred, no command failed and the daemon stopped cleanly.
Usage: report.py WORK SECONDS COMMIT DAEMON_EXIT_CODE STOPS"""
import json
import re
import sys
from pathlib import Path

work, secs, commit, daemon_rc, stops = Path(sys.argv[1]), int(sys.argv[2]), sys.argv[3], int(sys.argv[4]), int(sys.argv[5])
problems = []
text = lambda name: (work / name).read_text(errors="replace") if (work / name).exists() else ""
lost_re = re.compile(r"wrote (\d+) samples \(cycles (\d+)\.\.(\d+)\) to \S+; lost (\d+) to laps")

print(f"soak of {secs} s on commit {commit}")
# Daemon: exit code, cycles, overruns from its final log line.
dlog = text("daemon.log")
m = re.findall(r"stopped.*?: (\d+) cycles, (\d+) overruns, max wake-up latency ([\d.]+) us, final state (\w+)", dlog)
if m:
    cycles, overruns, max_wake, final = m[-1]
    print(f"daemon       exit {daemon_rc}; {cycles} cycles, {overruns} overruns, max wake-up latency {max_wake} us, "
          f"final state {final}")
else:
    problems.append("no final 'stopped' line in daemon.log")
    print(f"daemon       exit {daemon_rc}; no final statistics line")
if daemon_rc != 0:
    problems.append(f"daemon exit code {daemon_rc}")
errors = [l for l in dlog.splitlines() if "[error]" in l or "[critical]" in l]
print(f"daemon log   {len(dlog.splitlines())} lines, {len(errors)} error lines")

# Reader 1: the whole run, checked independently.
try:
    rec = json.loads(text("record.check").strip().splitlines()[-1])
except (IndexError, ValueError):
    rec = {"rows": 0}
    problems.append("record checker produced no result")
rl = lost_re.findall(text("record.err"))
rec_lost = int(rl[-1][3]) if rl else None
states = rec.get("states", {})
faults = sum(n for s, n in states.items() if s in ("5", "6"))
print(f"record       {rec.get('rows', 0)} rows (cycles {rec.get('first_cycle')}..{rec.get('last_cycle')}); "
      f"lost to laps {rec_lost}; independent check: {rec.get('gaps')} gaps ({rec.get('missing')} missing), "
      f"{rec.get('repeats')} repeats; states {states}")
if rec_lost != 0: problems.append(f"record lost {rec_lost}")
if rec.get("gaps") != 0 or rec.get("repeats") != 0: problems.append("record has gaps or repeats")
if faults: problems.append(f"{faults} cycles in FALLEN/FAULT")
if rec.get("rows", 0) < (secs - 10) * 1000: problems.append("record has fewer rows than its duration")

# Reader 3: stopped; reader 4: killed and restarted.
st = lost_re.findall(text("stopped.out"))
st_lost = int(st[-1][3]) if st else None
print(f"stopped      {stops} stops of 5 s; {st[-1][0] if st else '?'} samples read, lost {st_lost}")
if st_lost != 0: problems.append(f"stopped reader lost {st_lost}")
killed = text("killed.out")
kills = killed.count("killed")
kl = lost_re.findall(killed)
print(f"killed       {kills} SIGKILLs and restarts; last segment {kl[-1][0] if kl else '?'} samples, "
      f"lost {kl[-1][3] if kl else '?'}")
if not kl or int(kl[-1][3]) != 0: problems.append("the restarted reader's last segment lost samples or did not end cleanly")
watch_err = text("watch.err").strip()
print(f"watch        {'no error' if not watch_err else watch_err.splitlines()[-1]}")

# DDS subscriber.
summary = None
for line in text("pose.jsonl").splitlines():
    if '"type":"summary"' in line:
        summary = json.loads(line)
# DDS is BEST_EFFORT at 120 Hz: a publisher deadline missed on a loaded machine is a cycle gap the subscriber counts
# as lost. Reported as figures (subscriber and publisher side), not part of the pass criteria (the ring is).
pub = re.findall(r"dds: (\d+) poses and (\d+) statuses written, (\d+) missed deadlines, (\d+) write failures", dlog)
pub_text = (f"; publisher: {pub[-1][0]} poses written, {pub[-1][2]} missed deadlines, {pub[-1][3]} write failures"
            if pub else "; no publisher statistics")
if summary:
    keys = ("received", "lost", "loss_ratio", "stale")
    print("dds pose     subscriber: " + ", ".join(f"{k} {summary.get(k)}" for k in keys if k in summary) + pub_text)
else:
    problems.append("no DDS summary")
    print(f"dds pose     no summary ({text('pose.err').strip()[-200:]}){pub_text}")
if pub and pub[-1][3] != "0": problems.append(f"{pub[-1][3]} DDS write failures")

# Control traffic.
ctl = [l.split("\t") for l in text("control.tsv").splitlines() if "\t" in l]
failed = [c for c in ctl if c[1] != "0"]
by_cmd = {}
for c, rc in ctl:
    by_cmd.setdefault(c, [0, 0])
    by_cmd[c][0] += 1
    by_cmd[c][1] += rc != "0"
print(f"control      {len(ctl)} commands, {len(failed)} failed: " +
      ", ".join(f"{c} {n} ({f} failed)" for c, (n, f) in sorted(by_cmd.items())))
if failed: problems.append(f"{len(failed)} control commands failed")

# RSS and fds: the first sample after 30 s of warm-up vs the last.
samples = [list(map(int, l.split("\t"))) for l in text("samples.tsv").splitlines() if l.count("\t") == 3]
samples = [s for s in samples if s[1] > 0]
if len(samples) >= 2:
    t0 = samples[0][0]
    warm = next((s for s in samples if s[0] - t0 >= 30), samples[0])
    last = samples[-1]
    rss_max = max(s[1] for s in samples)
    print(f"rss          {warm[1]} kB after warm-up, {last[1]} kB at the end (growth {last[1] - warm[1]} kB), max {rss_max} kB")
    print(f"fds          {warm[2]} after warm-up, {last[2]} at the end (growth {last[2] - warm[2]}); threads {warm[3]} -> {last[3]}")
    if last[1] > warm[1]: problems.append(f"RSS grew by {last[1] - warm[1]} kB")
    if last[2] > warm[2]: problems.append(f"fds grew by {last[2] - warm[2]}")
else:
    problems.append("too few RSS/fd samples")

print("result       " + ("PASS: 0 ring samples lost, 0 growth, 0 faults, 0 failed commands" if not problems else "FAIL: " + "; ".join(problems)))
sys.exit(1 if problems else 0)
