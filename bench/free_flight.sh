#!/bin/bash
# The cost of free flight against the same case on prescribed paths: the flyby (two bodies in
# relative motion, 1474 panels, 65 steps) with the small airplane free in six degrees of freedom
# against case.yaml, and the roll-subsidence wing free in roll against the same wing rolling at a
# constant prescribed rate. Minimum wall time of `upanel run` (manifest summary.wall_seconds,
# the solve without the report) over RUNS runs each.
# usage: bench/free_flight.sh [UPANEL_BINARY] [OUT_DIR] [RUNS]
set -euo pipefail
bin=${1:-build/release/app/upanel}
out=${2:-/tmp/upanel_free_flight_bench}
runs=${3:-3}
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
# shellcheck source=bench/run_lib.sh
source "$here/bench/run_lib.sh"
mkdir -p "$out"
# The roll case with the free block replaced by a steady roll at the release rate (and without
# its validation, which compares the free roll rate).
sed -e '/^      free:/,/^        dof:/d' -e '/^validation:/,$d' \
    -e 's/^      velocity: \[-10, 0, 0\].*/      velocity: [-10, 0, 0]\n      rotation: {rate_deg_s: 14.85, axis: [1, 0, 0], point: [0.15, 0, 0]}/' \
    "$here/cases/06_roll_subsidence/case.yaml" > "$out/roll_prescribed.yaml"

# best NAME CASE ARGS...: the minimum wall time over the runs.
best() {
  local name=$1 case_file=$2; shift 2
  local min=""
  for i in $(seq "$runs"); do
    bench_run bench/free_flight.sh "$bin" "$case_file" "$out/$name" "$@"
    local s
    s=$(wall_seconds "$out/$name")
    min=$(python3 -c "import sys; a=[float(x) for x in sys.argv[1:] if x]; print(min(a))" "$s" $min)
  done
  echo "$min"
}
flyby=$(best flyby "$here/cases/04_flyby/case.yaml")
flyby_free=$(best flyby_free "$here/cases/04_flyby/free_flight.yaml" --set time.steps=65)
roll=$(best roll_prescribed "$out/roll_prescribed.yaml")
roll_free=$(best roll_free "$here/cases/06_roll_subsidence/case.yaml")
printf "%-44s %10s %10s %7s\n" case prescribed free ratio
python3 - "$flyby" "$flyby_free" "$roll" "$roll_free" <<'PY'
import sys
a = [float(x) for x in sys.argv[1:]]
for name, p, f in (("flyby, 1474 panels, 65 steps (6 DOF)", a[0], a[1]), ("roll wing, 340 panels, 150 steps", a[2], a[3])):
    print(f"{name:44s} {p:9.2f}s {f:9.2f}s {f / p:7.3f}")
PY
