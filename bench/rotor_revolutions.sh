#!/bin/bash
# The rotor over the fuselage (cases/05_rotor_fuselage, 2938 panels) for four revolutions at 5°
# steps with its free, cored wake: the case the fast rollup is for. Runs one or two upanel
# binaries (a baseline and the build under test, alternately, so both see the same machine
# load), each RUNS times, and prints the minimum wall time (manifest summary.wall_seconds, the
# solve without report or frames) and the phase seconds of the fastest run. Extra arguments
# after `--` go to every run (e.g. `-- --set wake.summation=direct`).
# usage: bench/rotor_revolutions.sh [UPANEL] [BASELINE_UPANEL|-] [OUT_DIR] [RUNS] [-- ARGS...]
set -euo pipefail
bin=${1:-build/release/app/upanel}
base=${2:--}
out=${3:-/tmp/upanel_rotor_bench}
runs=${4:-3}
shift $(($# < 4 ? $# : 4))
[[ ${1:-} == "--" ]] && shift
extra=("$@")
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
# shellcheck source=bench/run_lib.sh
source "$here/bench/run_lib.sh"
# 4 revolutions at 5° per step (the case: 7.5°, dt 0.00059524 s): 288 steps of 0.00039683 s.
args=(--set time.dt=0.00039683 --set time.steps=288 --set wake.own_potential_rows=18
      --set 'output.cuts=[]' --set 'validation=[]')

bench_alternate bench/rotor_revolutions.sh "$here/cases/05_rotor_fuselage/case.yaml" "$out" "$runs" "$bin" "$base" \
  "${args[@]}" "${extra[@]}"
