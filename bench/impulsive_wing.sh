#!/bin/bash
# The AR-50 wing started impulsively (cases/03_wagner: NACA 0015, 15 x 2 chordwise and 100
# spanwise panels, 3030 in all) for 80 free-wake steps at U dt / c = 0.125: the case of the
# comparison with the peer code Vortexje (issue 19). Runs one or two upanel binaries (a baseline
# and the build under test, alternately), each RUNS times, and prints the minimum wall time
# (manifest summary.wall_seconds: the solve, without report or frames) with the phase seconds of
# the fastest run. The validation's steady normalisation is left out (Vortexje has none).
# usage: bench/impulsive_wing.sh [UPANEL] [BASELINE_UPANEL|-] [OUT_DIR] [RUNS] [-- ARGS...]
set -euo pipefail
bin=${1:-build/release/app/upanel}
base=${2:--}
out=${3:-/tmp/upanel_impulsive_bench}
runs=${4:-3}
shift $(($# < 4 ? $# : 4))
[[ ${1:-} == "--" ]] && shift
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
# shellcheck source=bench/run_lib.sh
source "$here/bench/run_lib.sh"
bench_alternate bench/impulsive_wing.sh "$here/cases/03_wagner/case.yaml" "$out" "$runs" "$bin" "$base" \
  --set time.dt=0.125 --set time.steps=80 --set 'validation=[]' "$@"
