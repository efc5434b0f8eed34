#!/usr/bin/env python3
"""Summarise flyby sweep members: extremes of the small and large airplanes' loads vs U t/c1.

usage: summarize.py SWEEP_DIR [U_over_c1=10]   (reads SWEEP_DIR/member_*/loads.csv and the
prints one block per member). Stops at the first non-finite or runaway row
(|CL| > 5), reporting where, so a member that ended in a numerical failure is summarised
over its valid part.
"""
import csv, glob, json, math, os, sys

d = sys.argv[1]
scale = float(sys.argv[2]) if len(sys.argv) > 2 else 10.0
for m in sorted([p for p in glob.glob(os.path.join(d, "member_*")) if os.path.isdir(p)], key=lambda p: int(p.rsplit("_", 1)[1])):
    rows = list(csv.DictReader(open(os.path.join(m, "loads.csv"))))
    valid = []
    for r in rows:
        v = float(r["small.CL"])
        if not math.isfinite(v) or abs(v) > 5:
            break
        valid.append(r)
    end = float(valid[-1]["time"]) * scale
    print(f"{os.path.basename(m)}: {len(rows)} rows, valid to U t/c1 = {end:.1f}"
          + ("" if len(valid) == len(rows) else "  (runaway after this)"))
    for key in ["small.CL", "small.CM", "small.Croll", "large.CL", "large.CM", "large.Croll"]:
        t = [float(r["time"]) * scale for r in valid]
        v = [float(r[key]) for r in valid]
        lo, hi = min(v), max(v)
        print(f"  {key:12s} t=0 {v[0]:8.4f}  min {lo:8.4f} at {t[v.index(lo)]:4.1f}  max {hi:8.4f} at {t[v.index(hi)]:4.1f}"
              f"  ptp {hi - lo:.4f}")
