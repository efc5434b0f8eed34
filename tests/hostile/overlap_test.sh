#!/usr/bin/env bash
# Bodies that overlap part-way through a run (their prescribed motions bring them together):
# the run ends at the first overlapping step with exit 1, status `collision` and a message
# naming both bodies, the step and the time; the steps before it stay written and readable,
# the overlapping one is not. Bodies passing close without touching complete.
# Usage: overlap_test.sh UPANEL SOURCE_DIR WORK_DIR
set -u
upanel="$1"; src="$2"; work="$3"
rm -rf "$work"; mkdir -p "$work"
source "$src/tests/cases/test_lib.sh"
cases="$src/tests/hostile/overlap"

# run NAME CODE: runs case NAME into $work/NAME, checks the exit code; stderr in $err.
run() {
  local name="$1" code="$2"
  "$upanel" run "$cases/$name.yaml" --out "$work/$name" -q >"$work/$name.out" 2>"$work/$name.err"
  local rc=$?
  err="$(cat "$work/$name.err")"
  if [ "$rc" -eq "$code" ]; then ok "$name: exit $rc"; else bad "$name: exit $rc, expected $code"; head -20 "$work/$name.err"; fi
}
# says NAME TEXT: the last run's stderr contains TEXT.
says() {
  if grep -qF -- "$2" <<<"$err"; then ok "$1: stderr has '$2'"; else bad "$1: stderr lacks '$2'"; echo "$err" | head -10; fi
}
# status NAME STATUS: the manifest records it.
status() {
  if grep -q "\"status\": *\"$2\"" "$work/$1/manifest.json"; then ok "$1: manifest status $2"; else bad "$1: manifest status is not $2"; grep '"status"' "$work/$1/manifest.json"; fi
}
# rows NAME N LAST_TIME: loads.csv has N data rows, the last at LAST_TIME.
rows() {
  local n last
  n=$(($(wc -l <"$work/$1/loads.csv") - 1))
  last="$(tail -1 "$work/$1/loads.csv" | cut -d, -f1)"
  if [ "$n" -eq "$2" ]; then ok "$1: $n loads rows"; else bad "$1: $n loads rows, expected $2"; fi
  if awk -v a="$last" -v b="$3" 'BEGIN { exit !(a + 0 == b + 0) }'; then ok "$1: last row at t = $last"; else bad "$1: last row at t = $last, expected $3"; fi
}

# (a) A small sphere flying through a large one: its nose, 2.2 m from the large sphere's centre
# at t = 0 and closing at 8 m/s, is 1.08 m from it at t = 0.14 s and 0.92 m at 0.16 s, so the
# first overlap is at step 8; steps 1-7 are written, step 8 is not.
run fly_through 1
says fly_through "upanel: run ended abnormally: bodies 'small' and 'big' overlap at t = 0.16 s (step 8): vertex "
says fly_through "of 'small' at ("
says fly_through ") m is inside 'big'"
status fly_through collision
if grep -q '"message": *"bodies .small. and .big. overlap at t = 0.16 s (step 8)' "$work/fly_through/manifest.json"; then
  ok "fly_through: manifest message names the bodies, time and step"
else bad "fly_through: manifest message"; grep '"message"' "$work/fly_through/manifest.json"; fi
if grep -q '"steps_completed": *7,' "$work/fly_through/manifest.json"; then ok "fly_through: 7 steps completed"; else bad "fly_through: steps_completed"; fi
rows fly_through 7 0.14
if [ -s "$work/fly_through/snapshots/step_000007.vtp" ] && [ ! -e "$work/fly_through/snapshots/step_000008.vtp" ]; then
  ok "fly_through: snapshots up to step 7, none of step 8"
else bad "fly_through: snapshots"; ls "$work/fly_through/snapshots" | tail -3; fi
if grep -q 'timestep="0.16"' "$work/fly_through/snapshots.pvd"; then bad "fly_through: snapshots.pvd lists t = 0.16"; else ok "fly_through: snapshots.pvd ends before the collision"; fi
# The run directory stays readable: the report (written by the run, and again on demand).
if grep -q 'status-fail">collision<' "$work/fly_through/report.html"; then ok "fly_through: report says collision"; else bad "fly_through: report.html lacks the collision status"; fi
if "$upanel" report "$work/fly_through" -q >/dev/null 2>&1; then ok "fly_through: upanel report reads it"; else bad "fly_through: upanel report failed"; fi
# Resuming continues after step 7 and meets the same collision.
"$upanel" run --resume "$work/fly_through" -q >/dev/null 2>"$work/resume.err"; rc=$?
if [ "$rc" -eq 1 ] && grep -qF "overlap at t = 0.16 s (step 8)" "$work/resume.err"; then ok "fly_through: resume meets the collision again"; else bad "fly_through: resume: exit $rc"; head -5 "$work/resume.err"; fi
rows fly_through 7 0.14

# (b) Head on: two wings whose leading edges close at 20 m/s from 3 m apart touch at
# t = 0.15 s (touching is no overlap) and overlap at 0.16 s (step 16). The run ends there:
# the steps after it would be solved for interpenetrating wings, until the linear solve or
# the wake rollup gives way.
run head_on 1
says head_on "upanel: run ended abnormally: bodies 'left' and 'right' overlap at t = 0.16 s (step 16): vertex "
if grep -qE "residual|rollup|non-finite" <<<"$err"; then bad "head_on: a numerical failure instead of the collision"; else ok "head_on: no numerical failure"; fi
status head_on collision
rows head_on 15 0.15

# (c) Passing 0.11 m clear: completes.
run near_miss 0
status near_miss completed
rows near_miss 40 0.8

echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
