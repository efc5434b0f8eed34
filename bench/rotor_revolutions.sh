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
mkdir -p "$out"
# 4 revolutions at 5° per step (the case: 7.5°, dt 0.00059524 s): 288 steps of 0.00039683 s.
args=(--set time.dt=0.00039683 --set time.steps=288 --set wake.own_potential_rows=18
      --set 'output.cuts=[]' --set 'validation=[]')

declare -A best
declare -A phases
run_one() {
  local name=$1 exe=$2 i=$3
  local dir="$out/$name.$i"
  bench_run bench/rotor_revolutions.sh "$exe" "$here/cases/05_rotor_fuselage/case.yaml" "$dir" "${args[@]}" "${extra[@]}"
  local s
  s=$(wall_seconds "$dir")
  echo "$name run $i: $s s" >&2
  if [[ -z ${best[$name]:-} ]] || python3 -c "import sys; sys.exit(0 if float(sys.argv[1]) < float(sys.argv[2]) else 1)" "$s" "${best[$name]}"; then
    best[$name]=$s
    phases[$name]=$dir
  fi
}
for i in $(seq "$runs"); do
  [[ $base != "-" ]] && run_one baseline "$base" "$i"
  run_one build "$bin" "$i"
done
lscpu | grep -E "^Model name|^CPU\(s\)" | sed 's/  */ /g'
for name in baseline build; do
  [[ -z ${best[$name]:-} ]] && continue
  python3 - "$name" "${best[$name]}" "${phases[$name]}/manifest.json" <<'PY'
import json, sys
name, wall, manifest = sys.argv[1], float(sys.argv[2]), sys.argv[3]
m = json.load(open(manifest))
ph = m["summary"].get("phase_seconds", {})
print(f"{name}: minimum {wall:.1f} s;  " + ", ".join(f"{k} {v:.1f}" for k, v in sorted(ph.items(), key=lambda kv: -kv[1])))
PY
done
if [[ -n ${best[baseline]:-} ]]; then
  python3 -c "import sys; print(f'build / baseline: {float(sys.argv[1]) / float(sys.argv[2]):.3f}')" "${best[build]}" "${best[baseline]}"
fi
