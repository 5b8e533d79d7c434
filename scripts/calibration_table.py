#!/usr/bin/env python3
"""One markdown row per calibration: status, batches, tests, wall time, each property's population
estimate (relative error and 95 % interval) and, where scripts/fresh_check.sh has run, the fresh
mean's error and whether it is within 3 % (UCS, TS) or 2 % (E, nu).
Usage: scripts/calibration_table.py OUT_DIR...   (each holding calibration.json)"""
import json, os, sys

print("| rock | status | batches, UCS + tension tests, wall | UCS | TS | E | nu | fresh UCS / TS / E / nu (within?) |")
print("|---|---|---|---|---|---|---|---|")
for d in sys.argv[1:]:
    j = json.load(open(os.path.join(d, "calibration.json")))
    v = j["verification"]
    cells = []
    for k in ("UCS", "TS", "E", "nu"):
        t = v["target"][k]
        lo, hi = v["ci95"][k]
        cells.append(f"{100 * v['relative_error'][k]:+.2f} [{100 * (lo / t - 1):+.1f}, {100 * (hi / t - 1):+.1f}]")
    fresh = "not run"
    f = os.path.join(d, "fresh_check.json")
    if os.path.exists(f):
        fj = json.load(open(f))
        p = fj["properties"]
        fresh = " / ".join(f"{100 * p[k]['relative_error']:+.2f}" for k in ("UCS", "TS", "E", "nu") if k in p)
        fresh += " (" + ("yes" if fj["all_within"] else "no: " + ", ".join(
            k for k in ("UCS", "TS", "E", "nu") if k in p and not p[k]["within"])) + ")"
    print(f"| {j['rock']} | {j['status']} | {len(j['history'])}, {j['tests']['ucs']} + {j['tests']['tension']}, "
          f"{j['wall_seconds']:.0f} s | " + " | ".join(cells) + f" | {fresh} |")
