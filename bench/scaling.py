#!/usr/bin/env python3
"""Scaling of the wake treecode against direct summation.

Runs bench_treecode (Google Benchmark, JSON output) or reads a JSON file it wrote, keeps the
minimum over repetitions (the machine is shared), fits the exponents, and writes
  scaling.csv  one row per benchmark and N (seconds, error),
  scaling.png  time per evaluation against wake panels (matplotlib, if importable), else
  scaling.svg  the same plot written by hand (no dependencies).

Usage:
  bench/scaling.py [--bench build/release/bench/bench_treecode] [--json run.json] [--out DIR]
"""

import argparse
import csv
import json
import math
import os
import subprocess
import sys

SERIES = {
    "BM_DirectVelocity": "direct velocity (at wake nodes)",
    "BM_TreecodeVelocity": "treecode velocity (at wake nodes)",
    "BM_DirectPotential": "direct potential (3000 body points)",
    "BM_TreecodePotential": "treecode potential (3000 body points)",
}


def run_bench(bench, out_json, repetitions):
    cmd = [bench, "--benchmark_filter=BM_(Direct|Treecode)(Velocity|Potential)/",
           f"--benchmark_repetitions={repetitions}", f"--benchmark_out={out_json}",
           "--benchmark_out_format=json"]
    env = dict(os.environ)
    env.setdefault("OMP_NUM_THREADS", "2")
    print("running:", " ".join(cmd), file=sys.stderr)
    subprocess.run(cmd, check=True, env=env, stdout=subprocess.DEVNULL)


def load(path):
    """{series: {N: {"seconds": min real time, "err_max": .., "err_rms": ..}}}"""
    with open(path) as f:
        data = json.load(f)
    out = {}
    for b in data["benchmarks"]:
        if b.get("run_type") == "aggregate":
            continue
        name = b["name"].split("/")
        series, n = name[0], int(name[1])
        if series not in SERIES or (len(name) > 2 and name[2] != "0"):
            continue  # the options sweep (BM_TreecodeVelocityOptions) is not part of the plot
        unit = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}[b.get("time_unit", "ns")]
        seconds = b["real_time"] * unit
        row = out.setdefault(series, {}).setdefault(n, {"seconds": math.inf})
        row["seconds"] = min(row["seconds"], seconds)
        for key in ("err_max", "err_rms"):
            if key in b:
                row[key] = b[key]
    return out


def fit_power(points):
    """Least-squares fit of log t = a + p log N; returns (p, a)."""
    xs = [math.log(n) for n, _ in points]
    ys = [math.log(t) for _, t in points]
    mx = sum(xs) / len(xs)
    my = sum(ys) / len(ys)
    sxx = sum((x - mx) ** 2 for x in xs)
    p = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sxx
    return p, my - p * mx


def fit_nlogn(points):
    """Least-squares c in t = c N log N (relative residuals); returns (c, max relative deviation)."""
    c = sum(t / (n * math.log(n)) for n, t in points) / len(points)
    dev = max(abs(t / (c * n * math.log(n)) - 1.0) for n, t in points)
    return c, dev


def write_svg(path, curves, title, xlabel="wake panels N", ylabel="seconds per evaluation"):
    width, height, ml, mr, mt, mb = 760, 520, 80, 260, 40, 60
    xs = [n for c in curves for n, _ in c["points"]]
    ys = [t for c in curves for _, t in c["points"]]
    x0, x1 = math.log10(min(xs)) - 0.1, math.log10(max(xs)) + 0.1
    y0, y1 = math.floor(math.log10(min(ys))), math.ceil(math.log10(max(ys)))

    def px(n):
        return ml + (math.log10(n) - x0) / (x1 - x0) * (width - ml - mr)

    def py(t):
        return height - mb - (math.log10(t) - y0) / (y1 - y0) * (height - mt - mb)

    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" font-family="sans-serif" font-size="12">',
           f'<rect width="{width}" height="{height}" fill="white"/>',
           f'<text x="{ml}" y="24" font-size="14">{title}</text>']
    for e in range(int(y0), int(y1) + 1):
        y = py(10.0 ** e)
        out.append(f'<line x1="{ml}" y1="{y:.1f}" x2="{width - mr}" y2="{y:.1f}" stroke="#ddd"/>')
        out.append(f'<text x="{ml - 8}" y="{y + 4:.1f}" text-anchor="end">1e{e}</text>')
    for e in range(math.ceil(x0), math.floor(x1) + 1):
        x = px(10.0 ** e)
        out.append(f'<line x1="{x:.1f}" y1="{mt}" x2="{x:.1f}" y2="{height - mb}" stroke="#ddd"/>')
        out.append(f'<text x="{x:.1f}" y="{height - mb + 18}" text-anchor="middle">1e{e}</text>')
    out.append(f'<rect x="{ml}" y="{mt}" width="{width - ml - mr}" height="{height - mt - mb}" fill="none" stroke="black"/>')
    out.append(f'<text x="{(ml + width - mr) / 2}" y="{height - 15}" text-anchor="middle">{xlabel}</text>')
    out.append(f'<text x="18" y="{(mt + height - mb) / 2}" transform="rotate(-90 18 {(mt + height - mb) / 2})" '
               f'text-anchor="middle">{ylabel}</text>')
    for i, c in enumerate(curves):
        pts = " ".join(f"{px(n):.1f},{py(t):.1f}" for n, t in c["points"])
        dash = ' stroke-dasharray="6,4"' if c.get("dashed") else ""
        out.append(f'<polyline points="{pts}" fill="none" stroke="{c["color"]}" stroke-width="2"{dash}/>')
        for n, t in c["points"]:
            out.append(f'<circle cx="{px(n):.1f}" cy="{py(t):.1f}" r="3" fill="{c["color"]}"/>')
        ly = mt + 16 + 20 * i
        out.append(f'<line x1="{width - mr + 10}" y1="{ly}" x2="{width - mr + 34}" y2="{ly}" stroke="{c["color"]}" stroke-width="2"{dash}/>')
        out.append(f'<text x="{width - mr + 40}" y="{ly + 4}">{c["label"]}</text>')
    out.append("</svg>")
    with open(path, "w") as f:
        f.write("\n".join(out) + "\n")


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--bench", default=os.path.join(here, "..", "build", "release", "bench", "bench_treecode"))
    ap.add_argument("--json", help="read this bench_treecode JSON output instead of running the benchmark")
    ap.add_argument("--out", default=".", help="output directory")
    ap.add_argument("--repetitions", type=int, default=3)
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    json_path = args.json
    if json_path is None:
        json_path = os.path.join(args.out, "bench_treecode.json")
        run_bench(args.bench, json_path, args.repetitions)
    data = load(json_path)

    with open(os.path.join(args.out, "scaling.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["benchmark", "wake_panels", "seconds", "err_max", "err_rms"])
        for series in SERIES:
            for n, row in sorted(data.get(series, {}).items()):
                w.writerow([series, n, f"{row['seconds']:.6g}", row.get("err_max", ""), row.get("err_rms", "")])

    curves = []
    colors = {"BM_DirectVelocity": "#d62728", "BM_TreecodeVelocity": "#1f77b4",
              "BM_DirectPotential": "#ff9896", "BM_TreecodePotential": "#aec7e8"}
    summary = []
    for series, label in SERIES.items():
        rows = data.get(series)
        if not rows:
            continue
        pts = sorted((n, r["seconds"]) for n, r in rows.items())
        curves.append({"points": pts, "label": label, "color": colors[series]})
        if len(pts) >= 2:
            p, a = fit_power(pts)
            summary.append(f"{series}: t ~ N^{p:.2f} over N = {pts[0][0]}..{pts[-1][0]}")
            if series.startswith("BM_Treecode"):
                c, dev = fit_nlogn(pts[1:])  # N >= 3000: the smallest case is dominated by overheads
                summary.append(f"  t = {c:.3g} N ln N within {100 * dev:.0f} % for N >= {pts[1][0]}")
            if series.startswith("BM_Direct"):
                tseries = "BM_Treecode" + series[len("BM_Direct"):]
                tree = data.get(tseries, {})
                nmax = max(tree) if tree else None
                if nmax and nmax not in rows:
                    # Quadratic extrapolation from the largest measured N (direct is O(N^2) there).
                    n0, t0 = pts[-1]
                    t_ext = t0 * (nmax / n0) ** 2
                    curves.append({"points": [(n0, t0), (nmax, t_ext)], "label": label + ", extrapolated N^2",
                                   "color": colors[series], "dashed": True})
                    summary.append(f"  extrapolated to N = {nmax}: {t_ext:.3g} s "
                                   f"(speedup {t_ext / tree[nmax]['seconds']:.0f}x)")
                for n in sorted(rows):
                    if n in tree:
                        summary.append(f"  N = {n}: speedup {rows[n]['seconds'] / tree[n]['seconds']:.1f}x")
    print("\n".join(summary))

    title = "upanel wake treecode vs direct summation (2 threads, min of repetitions)"
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, ax = plt.subplots(figsize=(8, 5.5))
        for c in curves:
            xs, ys = zip(*c["points"])
            ax.loglog(xs, ys, "o--" if c.get("dashed") else "o-", color=c["color"], label=c["label"])
        ax.set_xlabel("wake panels N")
        ax.set_ylabel("seconds per evaluation")
        ax.set_title(title, fontsize=10)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(os.path.join(args.out, "scaling.png"), dpi=120)
        print("wrote", os.path.join(args.out, "scaling.png"))
    except ImportError:
        write_svg(os.path.join(args.out, "scaling.svg"), curves, title)
        print("matplotlib not available: wrote", os.path.join(args.out, "scaling.svg"))
    print("wrote", os.path.join(args.out, "scaling.csv"))


if __name__ == "__main__":
    main()
