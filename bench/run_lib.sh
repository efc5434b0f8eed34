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
