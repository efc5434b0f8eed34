#!/bin/bash
# Peak resident memory of the shipped cases (the whole run without report or frames, its
# validation's steady solve included) against `upanel check`'s estimate, for one or two upanel
# binaries run alternately in the same session. MB are 10^6 bytes (GNU time's %M is in KiB).
# The peak is deterministic to about 1 MB, so one run per case and binary is enough.
# usage: bench/peak_memory.sh [UPANEL] [BASELINE_UPANEL|-] [OUT_DIR]
set -euo pipefail
bin=${1:-build/release/app/upanel}
base=${2:--}
out=${3:-/tmp/upanel_memory_bench}
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
mkdir -p "$out"
cases=(01_sphere/case.yaml 02_wing_steady/case.yaml 03_wagner/case.yaml 04_flyby/case.yaml
       05_rotor_fuselage/case.yaml 05_rotor_fuselage/fuselage_alone.yaml)

# peak EXE CASE DIR: prints the run's peak resident memory [MB].
peak() {
  local exe=$1 case_file=$2 dir=$3
  rm -rf "${dir:?}"
  if ! /usr/bin/time -f "%M" -o "$dir.rss" "$exe" run "$case_file" --out "$dir" -q \
    --set output.report=false --set output.render=false >"$dir.log" 2>&1; then
    echo "bench/peak_memory.sh: $case_file failed:" >&2
    cat "$dir.log" >&2
    exit 1
  fi
  awk '{printf "%.1f", $1 * 1.024 / 1000}' "$dir.rss"
}

printf '| case | panels | %s | estimate |\n' "$([[ $base == - ]] && echo "peak" || echo "baseline peak | peak")"
printf '| --- | --- | %s | --- |\n' "$([[ $base == - ]] && echo "---" || echo "--- | ---")"
for c in "${cases[@]}"; do
  name=${c%/case.yaml}
  name=${name%.yaml}
  case_file="$here/cases/$c"
  check=$("$bin" check "$case_file" 2>&1)
  panels=$(sed -n 's/^  total: \([0-9]*\) panels.*/\1/p' <<<"$check")
  estimate=$(sed -n 's/^    memory: about \([^(]*\) (.*/\1/p' <<<"$check")
  measured=$(peak "$bin" "$case_file" "$out/${name//\//_}")
  if [[ $base == - ]]; then
    printf '| %s | %s | %s MB | %s |\n' "$name" "$panels" "$measured" "${estimate% }"
  else
    before=$(peak "$base" "$case_file" "$out/${name//\//_}.base")
    printf '| %s | %s | %s MB | %s MB | %s |\n' "$name" "$panels" "$before" "$measured" "${estimate% }"
  fi
done
