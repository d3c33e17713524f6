#!/usr/bin/env python3
"""Reads a bikesimctl record CSV on stdin and checks it independently of bikesimctl: every cycle exactly once, in
order (gaps and repeats counted), and which loop states occurred. Prints one JSON line."""
import csv
import json
import sys

rows = gaps = missing = repeats = 0
states = {}
first = last = None
reader = csv.reader(sys.stdin)
header = next(reader, None)
if header is None:
    print(json.dumps({"rows": 0, "error": "no header"}))
    sys.exit(1)
i_cycle, i_state = header.index("cycle"), header.index("state")
for row in reader:
    cycle = int(row[i_cycle])
    if last is not None:
        if cycle <= last:
            repeats += 1
        elif cycle != last + 1:
            gaps += 1
            missing += cycle - last - 1
    else:
        first = cycle
    last = cycle
    rows += 1
    states[row[i_state]] = states.get(row[i_state], 0) + 1
print(json.dumps({"rows": rows, "first_cycle": first, "last_cycle": last, "gaps": gaps, "missing": missing,
                  "repeats": repeats, "states": states}))
