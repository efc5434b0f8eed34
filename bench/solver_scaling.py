#!/usr/bin/env python3
"""Time per step of the unsteady solver against body panels and wake panels.

Runs bench_solver_scaling (or reads the CSV it wrote), fits power laws, prints the figures that
bench/RESULTS.md quotes and writes two plots (SVG, no dependencies; bench/scaling.py's writer):
  solver_body.svg  seconds per step against body panels (mean of steps 3..8, small wake),
  solver_wake.svg  seconds per step against wake panels (the Wagner case, every step).

Usage:
  bench/solver_scaling.py [--bench build/release/bench/bench_solver_scaling] [--csv run.csv] [--out DIR]
"""

import argparse
import csv
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from scaling import fit_power, write_svg  # noqa: E402

COLORS = {"fast": "#1f77b4", "direct": "#d62728"}
LABELS = {"fast": "default (reuse, GMRES, treecode)", "direct": "direct (rebuild, dense LU, all pairs)"}


def read(path):
    rows = []
    with open(path) as f:
        for r in csv.DictReader(f):
            rows.append({"sweep": r["sweep"], "method": r["method"], "body": int(r["body_panels"]),
                         "wake": int(r["wake_panels"]), "step": int(r["step"]), "seconds": float(r["seconds"])})
    return rows


def body_curves(rows):
    curves, lines = [], []
    for method in ("fast", "direct"):
        per_body = {}
        for r in rows:
            if r["sweep"] == "body" and r["method"] == method and r["step"] >= 2:
                per_body.setdefault(r["body"], []).append(r["seconds"])
        pts = sorted((n, sum(v) / len(v)) for n, v in per_body.items())
        if not pts:
            continue
        curves.append({"points": pts, "label": LABELS[method], "color": COLORS[method]})
        p, _ = fit_power(pts[1:] if len(pts) > 2 else pts)
        lines.append(f"body sweep, {method}: " + ", ".join(f"{n}: {t:.3g} s" for n, t in pts) +
                     f"; t ~ N^{p:.2f} from N = {pts[1 if len(pts) > 2 else 0][0]}")
    return curves, lines


def wake_curves(rows):
    curves, lines = [], []
    for method in ("fast", "direct"):
        pts = sorted((r["wake"], r["seconds"]) for r in rows
                     if r["sweep"] == "wake" and r["method"] == method and r["step"] >= 2)
        if not pts:
            continue
        # Steps 0 and 1 hold the first factorisations. Average the steps into bins of ~10 steps so the plot shows the trend, not the noise.
        binned = []
        for i in range(0, len(pts), 10):
            chunk = pts[i:i + 10]
            binned.append((sum(n for n, _ in chunk) / len(chunk), sum(t for _, t in chunk) / len(chunk)))
        curves.append({"points": binned, "label": LABELS[method], "color": COLORS[method]})
        big = [pt for pt in binned if pt[0] >= 2000]
        fit = ""
        if len(big) >= 2:
            p, _ = fit_power(big)
            fit = f"; t ~ N^{p:.2f} for N >= 2000"
        total = sum(t for _, t in pts)
        lines.append(f"wake sweep, {method}: {len(pts)} steps, {total:.1f} s in all; per step "
                     + ", ".join(f"{n:.0f}: {t:.3g} s" for n, t in binned[::max(1, len(binned) // 6)]) + fit)
    return curves, lines


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--bench", default=os.path.join(here, "..", "build", "release", "bench", "bench_solver_scaling"))
    ap.add_argument("--csv", help="read this bench_solver_scaling CSV instead of running it")
    ap.add_argument("--out", default=".", help="output directory")
    ap.add_argument("--quick", action="store_true", help="smaller sweeps (a check of the script)")
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    path = args.csv
    if path is None:
        path = os.path.join(args.out, "solver_scaling.csv")
        env = dict(os.environ)
        env.setdefault("OMP_NUM_THREADS", "2")
        subprocess.run([args.bench, path] + (["--quick"] if args.quick else []), check=True, env=env)
    rows = read(path)
    bc, bl = body_curves(rows)
    wc, wl = wake_curves(rows)
    print("\n".join(bl + wl))
    if bc:
        write_svg(os.path.join(args.out, "solver_body.svg"), bc,
                  "upanel time per step against body panels (small wake, 2 threads)", "body panels", "seconds per step")
    if wc:
        write_svg(os.path.join(args.out, "solver_wake.svg"), wc,
                  "upanel time per step against wake panels (Wagner case, 3030 body panels, 2 threads)", "wake panels",
                  "seconds per step")
    print("wrote", os.path.join(args.out, "solver_body.svg"), "and", os.path.join(args.out, "solver_wake.svg"))


if __name__ == "__main__":
    main()
