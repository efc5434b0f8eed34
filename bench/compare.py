#!/usr/bin/env python3
"""Before/after timing of two release builds on the same machine, for "no slower" claims.

Runs a fixed set of Google Benchmark cases and three shipped cases end to end (`upanel run`)
with each build, alternating before and after within every repetition so that a noisy
neighbour on the shared machine hits both alike, and prints the minimum of the repetitions
and the ratio after/before.

  bench/compare.py BEFORE_BUILD AFTER_BUILD [--reps 3] [--quick]

BEFORE_BUILD and AFTER_BUILD are release build directories (build/release of two checkouts:
bench/bench_* and app/upanel inside). --quick keeps one benchmark and the smallest case, to
check the script itself. OMP_NUM_THREADS=2 for everything.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BENCHES = [
    ("bench_wagner", "BM_WagnerFast"),
    ("bench_influence", "BM_assemble_sphere/3000/|BM_induced_velocity/3000|BM_dense_solve/3000"),
    ("bench_treecode", "BM_TreecodeVelocity/30000/0/0|BM_DirectVelocity/10000/0/0"),
    ("bench_render", "BM_RenderFrame/4/0/"),
    ("bench_mesh_import", "BM_WholeImport/faces:100000/format:0"),
]
CASES = ["03_wagner", "04_flyby", "05_rotor_fuselage"]
UNIT_SECONDS = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}


def run_benchmark(build, name, pattern, env):
    exe = os.path.join(build, "bench", name)
    out = subprocess.run([exe, f"--benchmark_filter={pattern}", "--benchmark_format=json"],
                         capture_output=True, text=True, env=env)
    if out.returncode != 0:
        sys.exit(f"{exe} failed (exit {out.returncode}):\n{out.stderr}")
    return {b["name"]: b["real_time"] * UNIT_SECONDS[b["time_unit"]] for b in json.loads(out.stdout)["benchmarks"]}


def run_case(build, case, out_dir, env):
    exe = os.path.join(build, "app", "upanel")
    start = time.monotonic()
    out = subprocess.run([exe, "run", os.path.join(ROOT, "cases", case, "case.yaml"), "--out", out_dir],
                         capture_output=True, text=True, env=env)
    if out.returncode != 0:
        sys.exit(f"{exe} run {case} failed (exit {out.returncode}):\n{out.stderr[-2000:]}")
    return time.monotonic() - start


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("before")
    parser.add_argument("after")
    parser.add_argument("--reps", type=int, default=3)
    parser.add_argument("--quick", action="store_true")
    args = parser.parse_args()
    builds = {"before": os.path.abspath(args.before), "after": os.path.abspath(args.after)}
    benches = BENCHES[1:2] if args.quick else BENCHES
    cases = CASES[:1] if args.quick else CASES
    env = dict(os.environ, OMP_NUM_THREADS="2")
    times = {}
    with tempfile.TemporaryDirectory(prefix="upanel_compare_") as scratch:
        for rep in range(args.reps):
            for name, pattern in benches:
                for label, build in builds.items():
                    for key, seconds in run_benchmark(build, name, pattern, env).items():
                        times.setdefault(key, {}).setdefault(label, []).append(seconds)
            for case in cases:
                for label, build in builds.items():
                    seconds = run_case(build, case, os.path.join(scratch, label, case), env)
                    times.setdefault(f"upanel run {case}", {}).setdefault(label, []).append(seconds)
            print(f"repetition {rep + 1}/{args.reps} done", file=sys.stderr, flush=True)
    print(f"{'benchmark':56s} {'before [s]':>11s} {'after [s]':>11s} {'after/before':>13s}")
    for key, t in times.items():
        before, after = min(t["before"]), min(t["after"])
        print(f"{key:56s} {before:11.4g} {after:11.4g} {after / before:13.3f}")


if __name__ == "__main__":
    main()
