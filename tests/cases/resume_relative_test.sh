#!/usr/bin/env bash
# Resuming bodies in relative motion: two wings on crossing paths (every step assembles the
# system again, and GMRES reuses the factors of an earlier step), killed with SIGKILL and resumed
# with `upanel run --resume`, must write the uninterrupted run's loads.csv byte for byte, with
# GMRES on the body blocks (solver.linear_solver: auto) and with the dense LU (dense); and the
# same with one of the wings in free flight (its state in flight.csv, byte for byte as well).
# Usage: resume_relative_test.sh UPANEL SOURCE_DIR WORK_DIR
set -u
upanel="$1"; src="$2"; work="$3"
rm -rf "$work"; mkdir -p "$work"
source "$(dirname "${BASH_SOURCE[0]}")/test_lib.sh"
case_file="$src/tests/data/cases/resume_relative.yaml"

# same_loads NAME REF_DIR DIR: loads.csv (and flight.csv, when there is one) byte-identical;
# else prints the largest difference.
same_loads() {
  if [ -f "$2/flight.csv" ]; then
    if cmp -s "$2/flight.csv" "$3/flight.csv"; then
      ok "$1: flight.csv byte-identical to the uninterrupted run"
    else
      bad "$1: flight.csv differs from the uninterrupted run"
    fi
  fi
  if cmp -s "$2/loads.csv" "$3/loads.csv"; then
    ok "$1: loads.csv byte-identical to the uninterrupted run ($(($(wc -l < "$3/loads.csv") - 1)) rows)"
    return
  fi
  bad "$1: loads.csv differs from the uninterrupted run"
  python3 - "$2/loads.csv" "$3/loads.csv" <<'PY'
import csv, sys
a = list(csv.reader(open(sys.argv[1]))); b = list(csv.reader(open(sys.argv[2])))
print(f"  {len(a) - 1} rows vs {len(b) - 1}; headers {'equal' if a[0] == b[0] else 'differ'}")
worst, where = 0.0, None
for i, (ra, rb) in enumerate(zip(a[1:], b[1:])):
    for name, x, y in zip(a[0], ra, rb):
        d = abs(float(x) - float(y))
        if d > worst:
            worst, where = d, (i, name)
print(f"  max |difference| {worst:.3e} at data row {where[0] if where else '-'}, column {where[1] if where else '-'}")
PY
}

# last_snapshot DIR: the step of the last snapshot snapshots.pvd lists.
last_snapshot() { sed -n 's/.*step_0*\([0-9][0-9]*\)\.vtp.*/\1/p' "$1/snapshots.pvd" | tail -1; }

# kill_and_resume NAME REF_DIR ROWS ARGS...: runs the case, SIGKILLs it once loads.csv has ROWS
# data rows, resumes it and compares with REF_DIR.
kill_and_resume() {
  local name="$1" ref="$2" rows="$3"; shift 3
  local dir="$work/$name"
  "$upanel" run "$case_file" --out "$dir" -q "$@" >/dev/null 2>&1 &
  local pid=$!
  for _ in $(seq 1200); do  # 60 s guard
    local n
    n=$( (wc -l < "$dir/loads.csv") 2>/dev/null || echo 0)
    [ "$n" -gt "$rows" ] && break
    sleep 0.05
  done
  kill -9 "$pid" 2>/dev/null; wait "$pid" 2>/dev/null
  if grep -q '"status": *"interrupted"' "$dir/manifest.json"; then
    ok "$name: killed after $(($(wc -l < "$dir/loads.csv") - 1)) rows, resumes after snapshot step $(last_snapshot "$dir")"
  else
    bad "$name: the run was not interrupted (it finished before the kill?)"
  fi
  if "$upanel" run --resume "$dir" -q >/dev/null 2>"$work/$name.err"; then ok "$name: resumed (exit 0)"; else bad "$name: resume failed"; cat "$work/$name.err"; fi
  same_loads "$name" "$ref" "$dir"
}

for solver in auto dense; do
  ref="$work/ref_$solver"
  if "$upanel" run "$case_file" --out "$ref" -q --set solver.linear_solver=$solver >/dev/null 2>"$work/ref_$solver.err"; then
    ok "$solver: uninterrupted run"
  else
    bad "$solver: uninterrupted run failed"; cat "$work/ref_$solver.err"; continue
  fi
  # 41 rows (steps 0-40), snapshots every 4 steps: kills early (just after the start's
  # snapshots), mid-way while the wakes cross, and late; none can reach the end between polls.
  targets=(8 18 30)
  [ "$solver" = dense ] && targets=(12 25)
  for rows in "${targets[@]}"; do
    kill_and_resume "kill_${solver}_$rows" "$ref" "$rows" --set solver.linear_solver=$solver
  done
done

# A kill right after a snapshot: the run directory as the run leaves it once step 16's snapshot
# is listed (rows of steps 0-16, status interrupted), made from the uninterrupted run so that the
# point is exact; the resume repeats no step.
ref="$work/ref_auto"
dir="$work/at_snapshot"
cp -r "$ref" "$dir"
head -n 18 "$ref/loads.csv" > "$dir/loads.csv"
for f in "$dir"/snapshots/step_*.vtp; do
  step=$(basename "$f" .vtp); step=$((10#${step#step_}))
  [ "$step" -gt 16 ] && rm "$f"
done
grep -v -E 'step_0*(1[7-9]|[2-9][0-9])\.vtp' "$ref/snapshots.pvd" > "$dir/snapshots.pvd"
sed -i 's/"status": *"completed"/"status": "interrupted"/' "$dir/manifest.json"
if [ "$(last_snapshot "$dir")" = 16 ]; then ok "at_snapshot: last snapshot is step 16"; else bad "at_snapshot: last snapshot $(last_snapshot "$dir")"; fi
if "$upanel" run --resume "$dir" -q >/dev/null 2>"$work/at_snapshot.err"; then ok "at_snapshot: resumed (exit 0)"; else bad "at_snapshot: resume failed"; cat "$work/at_snapshot.err"; fi
same_loads "at_snapshot" "$ref" "$dir"

# Free flight: the free wing's state comes back from flight.csv, and the placements the body
# system was built at from its rows.
case_file="$src/tests/data/cases/resume_free.yaml"
ref="$work/ref_free"
if "$upanel" run "$case_file" --out "$ref" -q >/dev/null 2>"$work/ref_free.err"; then
  ok "free: uninterrupted run"
  for rows in 10 27; do kill_and_resume "kill_free_$rows" "$ref" "$rows"; done
else
  bad "free: uninterrupted run failed"; cat "$work/ref_free.err"
fi
# Sub-iterated (time.coupling): each step is solved again where the corrector puts the body,
# and a resumed run repeats the passes too.
iterate=(--set time.coupling.iterations=3 --set time.coupling.tolerance=1e-9)
ref="$work/ref_free_iterated"
if "$upanel" run "$case_file" --out "$ref" -q "${iterate[@]}" >/dev/null 2>"$work/ref_free_iterated.err"; then
  ok "free, sub-iterated: uninterrupted run"
  kill_and_resume "kill_free_iterated_18" "$ref" 18 "${iterate[@]}"
else
  bad "free, sub-iterated: uninterrupted run failed"; cat "$work/ref_free_iterated.err"
fi

echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
