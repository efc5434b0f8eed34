#!/usr/bin/env bash
# The upanel CLI end to end: every shipped case checks and runs; bad input gives exit code 2
# with a message naming file, line, field and value, and writes nothing; I/O errors give 3.
# Usage: cli_test.sh UPANEL SOURCE_DIR WORK_DIR
set -u
upanel="$1"; src="$2"; work="$3"
rm -rf "$work"; mkdir -p "$work"
pass=0; fail=0
ok()   { pass=$((pass + 1)); echo "PASS: $*"; }
bad()  { fail=$((fail + 1)); echo "FAIL: $*"; }

# expect CODE NAME -- command...: runs it, checks the exit code, keeps output in $out.
expect() {
  local code="$1" name="$2"; shift 3
  out="$("$@" 2>&1)"; local rc=$?
  if [ "$rc" -eq "$code" ]; then ok "$name (exit $rc)"; else bad "$name: exit $rc, expected $code"; echo "$out" | head -20; fi
}
# contains NAME TEXT: the last output contains TEXT.
contains() {
  if grep -qF -- "$2" <<<"$out"; then ok "$1: message has '$2'"; else bad "$1: message lacks '$2'"; echo "$out" | head -20; fi
}

expect 0 "version" -- "$upanel" --version
contains "version" "upanel "
expect 0 "help" -- "$upanel" --help
contains "help" "Exit codes"
expect 2 "no subcommand" -- "$upanel"

# Every shipped case validates and runs, and its run directory is complete.
for case_file in "$src"/cases/*/case.yaml; do
  name="$(basename "$(dirname "$case_file")")"
  expect 0 "check $name" -- "$upanel" check "$case_file"
  contains "check $name" "panels"
  dir="$work/$name"
  expect 0 "run $name" -- "$upanel" run "$case_file" --out "$dir"
  contains "run $name" "run directory: "
  for f in manifest.json loads.csv snapshots.pvd snapshots/step_000000.vtp; do
    if [ -s "$dir/$f" ]; then ok "$name writes $f"; else bad "$name: $f missing or empty"; fi
  done
  if head -1 "$dir/loads.csv" | grep -q '^time,'; then ok "$name loads.csv starts with time"; else bad "$name: loads.csv header"; fi
  if grep -q '"status": *"completed"' "$dir/manifest.json"; then ok "$name manifest status completed"; else bad "$name: manifest status"; fi
  if [ -z "$(find "$dir" -name '*.tmp*')" ]; then ok "$name leaves no temporary files"; else bad "$name: temporary files left"; fi
done

# Bad input: exit 2, a precise message, and nothing written.
bad_dir="$work/must_not_exist"
sphere="$src/cases/01_sphere/case.yaml"
expect 2 "missing case file" -- "$upanel" run "$work/nope.yaml" --out "$bad_dir"
contains "missing case file" "nope.yaml"

printf 'name: broken\nbodies: [\n  - name: x\n' > "$work/malformed.yaml"
expect 2 "malformed YAML" -- "$upanel" run "$work/malformed.yaml" --out "$bad_dir"
contains "malformed YAML" "malformed.yaml:"

sed 's/radius: 1.0/raduis: 1.0/' "$sphere" > "$work/typo.yaml"
expect 2 "unknown key" -- "$upanel" run "$work/typo.yaml" --out "$bad_dir"
contains "unknown key" "did you mean 'radius'"
contains "unknown key" "typo.yaml:10:7:"

expect 2 "negative radius via --set" -- "$upanel" run "$sphere" --out "$bad_dir" --set bodies.0.geometry.radius=-1
contains "negative radius via --set" "bodies[0].geometry.radius"
contains "negative radius via --set" "-1"

expect 2 "--set without =" -- "$upanel" check "$sphere" --set bodies.0.geometry.radius
contains "--set without =" "expected path=value"

expect 2 "--set unknown path" -- "$upanel" check "$sphere" --set bodies.0.geometry.colour=red
contains "--set unknown path" "colour"

if [ -e "$bad_dir" ]; then bad "bad input wrote $bad_dir"; else ok "bad input wrote nothing"; fi

# I/O error: the run directory cannot be created (a regular file is in the way).
touch "$work/a_file"
expect 3 "unwritable run directory" -- "$upanel" run "$sphere" --out "$work/a_file/run"
contains "unwritable run directory" "a_file/run"

echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
