#!/usr/bin/env bash
# Behaviour check for refactors: run every shipped case and keep its tables, then compare two
# such collections byte for byte.
#
#   scripts/shipped_loads.sh run UPANEL OUTDIR     # OUTDIR/<case>/{loads,sections,probes}.csv
#   scripts/shipped_loads.sh compare DIR_A DIR_B   # exit 0 when every table is identical
#
# The cases are cases/*/case.yaml and cases/05_rotor_fuselage/fuselage_alone.yaml at their
# shipped settings (about 3 minutes on 2 cores, most of it the rotor).
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
tables=(loads.csv sections.csv probes.csv)

case "${1:-}" in
  run)
    [ $# -eq 3 ] || { echo "usage: $0 run UPANEL OUTDIR" >&2; exit 2; }
    upanel="$(realpath "$2")"
    out="$3"
    mkdir -p "$out"
    cases=("$root"/cases/*/case.yaml "$root"/cases/05_rotor_fuselage/fuselage_alone.yaml)
    for c in "${cases[@]}"; do
      name="$(basename "$(dirname "$c")")"
      [ "$(basename "$c")" = case.yaml ] || name="${name}_$(basename "$c" .yaml)"
      run_dir="$out/runs/$name"
      start=$SECONDS
      "$upanel" run "$c" --out "$run_dir" >"$out/$name.log" 2>&1 || {
        echo "$name: upanel run failed (exit $?), see $out/$name.log" >&2
        exit 1
      }
      mkdir -p "$out/$name"
      for t in "${tables[@]}"; do
        [ -f "$run_dir/$t" ] && cp "$run_dir/$t" "$out/$name/$t"
      done
      echo "$name: $((SECONDS - start)) s"
    done
    ;;
  compare)
    [ $# -eq 3 ] || { echo "usage: $0 compare DIR_A DIR_B" >&2; exit 2; }
    a="$2" b="$3" status=0 count=0
    for dir in "$a"/*/; do
      name="$(basename "$dir")"
      [ "$name" = runs ] && continue
      for t in "${tables[@]}"; do
        [ -f "$a/$name/$t" ] || [ -f "$b/$name/$t" ] || continue
        count=$((count + 1))
        if ! cmp -s "$a/$name/$t" "$b/$name/$t"; then
          echo "DIFFERENT: $name/$t" >&2
          status=1
        fi
      done
    done
    [ "$count" -gt 0 ] || { echo "no tables found in $a" >&2; exit 2; }
    [ "$status" -eq 0 ] && echo "all $count tables identical"
    exit "$status"
    ;;
  *)
    echo "usage: $0 run UPANEL OUTDIR | compare DIR_A DIR_B" >&2
    exit 2
    ;;
esac
