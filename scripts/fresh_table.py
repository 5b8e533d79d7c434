#!/usr/bin/env python3
"""One markdown row per rock from scripts/fresh_check.sh's fresh_check.json: per property the fresh
mean's relative error from the target, its standard error (% of the mean) and the number of
specimens, and the verdict (within 3 % for UCS and TS, 2 % for E and nu); plus the calibration's
status and wall time from calibration.json beside it.
Usage: scripts/fresh_table.py OUT_DIR...   (each holding calibration.json and fresh_check.json)"""
import json, os, sys

keys = ("UCS", "TS", "E", "nu")
print("| rock | calibration: status, wall | " + " | ".join(f"fresh {k}: error (s.e., n)" for k in keys) + " | all within |")
print("|---|---|" + "---|" * len(keys) + "---|")
for d in sys.argv[1:]:
    c = json.load(open(os.path.join(d, "calibration.json")))
    f = os.path.join(d, "fresh_check.json")
    if not os.path.exists(f):
        print(f"| {c['rock']} | {c['status']}, {c['wall_seconds']:.0f} s |" + " not run |" * len(keys) + " |")
        continue
    p = json.load(open(f))["properties"]
    cells = []
    for k in keys:
        if k not in p:
            cells.append("-")
            continue
        v = p[k]
        cells.append(f"{100 * v['relative_error']:+.2f} % ({100 * v['standard_error'] / v['mean']:.2f} %, {v['n']})")
    within = all(p[k]["within"] for k in keys if k in p)
    print(f"| {c['rock']} | {c['status']}, {c['wall_seconds']:.0f} s | " + " | ".join(cells) + f" | {'yes' if within else 'no'} |")
