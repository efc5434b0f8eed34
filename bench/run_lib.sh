# shellcheck shell=bash
# Shared by the bench scripts (sourced): one `upanel run` without report or frames, and its time.

# bench_run SCRIPT EXE CASE DIR ARGS...: runs CASE into DIR (log in DIR.log); on failure prints
# the log and exits.
bench_run() {
  local script=$1 exe=$2 case_file=$3 dir=$4
  shift 4
  rm -rf "${dir:?}"
  if ! "$exe" run "$case_file" --out "$dir" -q --set output.report=false --set output.render=false "$@" \
    >"$dir.log" 2>&1; then
    echo "$script: $(basename "$dir") failed:" >&2
    cat "$dir.log" >&2
    exit 1
  fi
}

# wall_seconds DIR: the run's manifest summary.wall_seconds (the solve, without the report).
wall_seconds() {
  python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['summary']['wall_seconds'])" "$1/manifest.json"
}

# bench_alternate SCRIPT CASE OUT RUNS EXE BASELINE|- ARGS...: runs CASE RUNS times with EXE and,
# unless BASELINE is -, with BASELINE, alternately (both see the same machine load); prints the
# machine, each binary's minimum wall time with the phase seconds of its fastest run, and their
# ratio.
bench_alternate() {
  local script=$1 case_file=$2 out=$3 runs=$4 exe=$5 base=$6
  shift 6
  local -A best=() fastest=()
  local i name bin dir s
  mkdir -p "$out"
  for i in $(seq "$runs"); do
    for name in baseline build; do
      bin=$exe
      if [[ $name == baseline ]]; then
        [[ $base == "-" ]] && continue
        bin=$base
      fi
      dir="$out/$name.$i"
      bench_run "$script" "$bin" "$case_file" "$dir" "$@"
      s=$(wall_seconds "$dir")
      echo "$name run $i: $s s" >&2
      if [[ -z ${best[$name]:-} ]] || python3 -c "import sys; sys.exit(0 if float(sys.argv[1]) < float(sys.argv[2]) else 1)" "$s" "${best[$name]}"; then
        best[$name]=$s
        fastest[$name]=$dir
      fi
    done
  done
  lscpu | grep -E "^Model name|^CPU\(s\)" | sed 's/  */ /g'
  for name in baseline build; do
    [[ -z ${best[$name]:-} ]] && continue
    python3 - "$name" "${best[$name]}" "${fastest[$name]}/manifest.json" <<'PY'
import json, sys
name, wall, manifest = sys.argv[1], float(sys.argv[2]), sys.argv[3]
m = json.load(open(manifest))
ph = m["summary"].get("phase_seconds", {})
print(f"{name}: minimum {wall:.2f} s;  " + ", ".join(f"{k} {v:.2f}" for k, v in sorted(ph.items(), key=lambda kv: -kv[1])))
PY
  done
  if [[ -n ${best[baseline]:-} ]]; then
    python3 -c "import sys; print(f'build / baseline: {float(sys.argv[1]) / float(sys.argv[2]):.3f}')" "${best[build]}" "${best[baseline]}"
  fi
}
