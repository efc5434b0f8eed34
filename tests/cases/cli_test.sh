#!/usr/bin/env bash
# The upanel CLI end to end: every shipped case checks and runs; bad input gives exit code 2
# with a message naming file, line, field and value, and writes nothing; I/O errors give 3.
# Usage: cli_test.sh UPANEL SOURCE_DIR WORK_DIR
set -u
upanel="$1"; src="$2"; work="$3"
rm -rf "$work"; mkdir -p "$work"
source "$(dirname "${BASH_SOURCE[0]}")/test_lib.sh"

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
  # Unsteady cases run a few steps here; their full runs are the 'slow' tests.
  short=()
  if grep -q '^time:' "$case_file"; then short=(--set time.steps=3); fi
  expect 0 "run $name" -- "$upanel" run "$case_file" --out "$dir" "${short[@]}"
  contains "run $name" "run directory: "
  # The sphere's Cp along its cut against the exact solution (the case's validation entry).
  if [ "$name" = 01_sphere ]; then contains "run $name" "validation: Cp along a meridian: max error 0.00"; contains "run $name" ": pass"; fi
  for f in manifest.json loads.csv snapshots.pvd; do
    if [ -s "$dir/$f" ]; then ok "$name writes $f"; else bad "$name: $f missing or empty"; fi
  done
  first_vtp="$(sed -n 's/.*file="\([^"]*\)".*/\1/p' "$dir/snapshots.pvd" | head -1)"
  if [ -n "$first_vtp" ] && [ -s "$dir/$first_vtp" ]; then ok "$name writes $first_vtp"; else bad "$name: no snapshot listed in snapshots.pvd"; fi
  if head -1 "$dir/loads.csv" | grep -q '^time,'; then ok "$name loads.csv starts with time"; else bad "$name: loads.csv header"; fi
  if grep -q '"status": *"completed"' "$dir/manifest.json"; then ok "$name manifest status completed"; else bad "$name: manifest status"; fi
  if [ -z "$(find "$dir" -name '*.tmp*')" ]; then ok "$name leaves no temporary files"; else bad "$name: temporary files left"; fi
done

# Every shipped sweep file reads and plans its members (the runs themselves: sweep tests).
for sweep_file in "$src"/cases/*/sweep*.yaml; do
  name="$(basename "$(dirname "$sweep_file")")/$(basename "$sweep_file")"
  expect 0 "sweep --dry-run $name" -- "$upanel" sweep "$sweep_file" --dry-run
  contains "sweep --dry-run $name" "dry run: nothing written, nothing run"
done

# The flyby with the small airplane free: its state goes to flight.csv, a row per step.
free="$src/cases/04_flyby/free_flight.yaml"
expect 0 "check free flyby" -- "$upanel" check "$free"
contains "check free flyby" "free flight in all six degrees of freedom: mass 5.494 kg"
expect 0 "run free flyby" -- "$upanel" run "$free" --out "$work/free_flyby" --set time.steps=3 --set output.report=false
if [ "$(head -1 "$work/free_flyby/flight.csv" | cut -d, -f1-4)" = "step,time,body,x" ] &&
   [ "$(wc -l < "$work/free_flyby/flight.csv")" -eq 5 ]; then
  ok "free flyby writes flight.csv (header and steps 0-3)"
else
  bad "free flyby: flight.csv missing or not 4 rows"
fi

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

# A time step far too large for the panels is a warning with the reason, not an error.
expect 0 "coarse time step warns" -- "$upanel" check "$src/cases/03_wagner/case.yaml" --set time.dt=3
contains "coarse time step warns" "warning: body 'wing': time.dt = 3 s moves its trailing edge 3 reference chords per step"

# Rendering through the CLI: frames of a run, and image comparison exit codes.
expect 0 "render 02_wing_steady" -- "$upanel" render "$work/02_wing_steady" --size 320x240 -q
frame="$work/02_wing_steady/frames/step_000000.png"
if [ -s "$frame" ]; then ok "render writes $frame"; else bad "render: no frame"; fi
expect 0 "render 01_sphere" -- "$upanel" render "$work/01_sphere" --size 320x240 -q
expect 0 "diff of identical images" -- "$upanel" diff "$frame" "$frame"
expect 1 "diff of different images" -- "$upanel" diff "$frame" "$work/01_sphere/frames/step_000000.png" --out "$work/diff.png"
# Numbers on the command line are finite and in range: nan, inf or a negative tolerance would
# switch a gate off (a nan compares false with every bound).
for bad_value in nan inf -1; do
  expect 2 "diff --max-rms $bad_value" -- "$upanel" diff "$frame" "$frame" --max-rms "$bad_value"
  contains "diff --max-rms $bad_value" "expected a finite number in [0, 255]"
done
expect 2 "diff --max-fraction nan" -- "$upanel" diff "$frame" "$frame" --max-fraction nan
contains "diff --max-fraction nan" "expected a finite number in [0, 1]"
expect 2 "render --fps 0" -- "$upanel" render "$work/02_wing_steady" --fps 0
contains "render --fps 0" "expected a finite number in (0, 240]"
# Output commands keep their inputs and the run's files.
other_frame="$work/01_sphere/frames/step_000000.png"
frame_sum="$(md5sum < "$other_frame")"
expect 2 "diff --out onto its input" -- "$upanel" diff "$frame" "$other_frame" --out "$other_frame"
contains "diff --out onto its input" "is one of the inputs"
if [ "$(md5sum < "$other_frame")" = "$frame_sum" ]; then ok "diff kept its input"; else bad "diff replaced its input"; fi
loads_sum="$(md5sum < "$work/01_sphere/loads.csv")"
expect 2 "report --out onto loads.csv" -- "$upanel" report "$work/01_sphere" --out "$work/01_sphere/loads.csv"
contains "report --out onto loads.csv" "does not end in .html"
if [ "$(md5sum < "$work/01_sphere/loads.csv")" = "$loads_sum" ]; then ok "report kept loads.csv"; else bad "report replaced loads.csv"; fi
echo "<html><body>somebody's page</body></html>" > "$work/foreign.html"
expect 2 "report --out onto a page upanel did not write" -- "$upanel" report "$work/01_sphere" --out "$work/foreign.html"
contains "report --out onto a page upanel did not write" "exists and upanel did not write it"
expect 0 "report --out onto its own report" -- "$upanel" report "$work/01_sphere" --out "$work/01_sphere/report.html" -q
if [ -s "$work/diff.png" ]; then ok "diff writes the difference image"; else bad "diff: no difference image"; fi
expect 2 "render with a bad camera" -- "$upanel" render "$work/02_wing_steady" --camera sideways

# `check` shows the whole set-up: time, motion (an oscillation too), wake, where each probe
# landed, and what the run will cost.
wagner_case="$src/cases/03_wagner/case.yaml"
expect 0 "check shows the set-up" -- "$upanel" check "$wagner_case" --set time.steps=3 \
  --set 'bodies.0.motion.oscillations=[{kind: heave, amplitude: 0.1, frequency_hz: 2, phase_deg: 90}]' \
  --set 'output.probes=[{name: upper, body: wing, point: [0.3, 0, 0.06]}]'
contains "check shows the set-up" "time: dt 0.2 s, 3 steps, end time 0.6 s, impulsive start"
contains "check shows the set-up" "motion: velocity (-1, 0, 0) m/s"
contains "check shows the set-up" "heave 0.1 m along (0, 0, 1), 2 Hz, phase 90 deg"
contains "check shows the set-up" "wake: free rollup, cutoff core of radius 0.001 m (0.001 x the chord of 'wing')"
contains "check shows the set-up" "probe upper on wing: asked at (0.3, 0, 0.06) m, panel "
contains "check shows the set-up" "estimate: 3030 body panels, 300 wake panels at the end"
contains "check shows the set-up" "(2.2 dense 3030 x 3030 matrices of 73.4 MB each)"
contains "check shows the set-up" "disk: about"
contains "check shows the set-up" "of solving ("

# A reference table with a bad cell is bad input at `check`, before any solving.
mkdir -p "$work/badref"
cp "$src/cases/03_wagner/case.yaml" "$work/badref/"
sed '0,/^0,/s/^0,.*/0,abc/' "$src/cases/03_wagner/wagner.csv" > "$work/badref/wagner.csv"
bad_line="$(grep -n '^0,abc' "$work/badref/wagner.csv" | cut -d: -f1)"
expect 2 "reference table with a bad cell (check)" -- "$upanel" check "$work/badref/case.yaml"
contains "reference table with a bad cell (check)" "badref/wagner.csv:$bad_line:3: validation[0].reference: column 'phi': 'abc' is not a number"
expect 2 "reference table with a bad cell (run)" -- "$upanel" run "$work/badref/case.yaml" --out "$bad_dir"

# A reference file's own name does not choose what the run writes: it is copied in as
# reference_1.csv. And a directory upanel did not write is not made a run directory at all.
mkdir -p "$work/victim" "$work/evilcase"
echo "precious" > "$work/victim/precious.csv"
cp "$src/cases/03_wagner/case.yaml" "$work/evilcase/case.yaml"
cp "$src/cases/03_wagner/wagner.csv" "$work/evilcase/precious.csv"
expect 2 "run into a directory upanel did not write" -- "$upanel" run "$work/evilcase/case.yaml" --out "$work/victim" -q \
  --set time.steps=3 --set validation.0.reference=precious.csv --set output.report=false
contains "run into a directory upanel did not write" "--out: '$work/victim' is not empty (it holds precious.csv) and upanel did not write it"
if [ "$(cat "$work/victim/precious.csv")" = "precious" ] && [ "$(ls -A "$work/victim")" = "precious.csv" ]; then
  ok "the foreign directory is untouched"
else
  bad "foreign directory changed: $(ls -A "$work/victim" | tr '\n' ' ')"
fi
expect 0 "reference copied under upanel's name" -- "$upanel" run "$work/evilcase/case.yaml" --out "$work/evilrun" -q \
  --set time.steps=3 --set validation.0.reference=precious.csv --set output.report=false
if [ ! -e "$work/evilrun/precious.csv" ] && [ -s "$work/evilrun/reference_1.csv" ]; then
  ok "the reference is reference_1.csv, whatever its own name"
else
  bad "reference copy: $(ls "$work/evilrun" | tr '\n' ' ')"
fi
if grep -q '"csv": *"reference_1.csv"' "$work/evilrun/validation.json"; then ok "validation.json names reference_1.csv"; else bad "validation.json: $(grep csv "$work/evilrun/validation.json")"; fi

# A negative speed is reported as the cause, without the still body it would make.
expect 2 "cause, not its consequence" -- "$upanel" check "$src/cases/02_wing_steady/case.yaml" --set freestream.speed=-3
contains "cause, not its consequence" "freestream.speed: got -3, expected >= 0"
if grep -q "does not move" <<<"$out"; then bad "the consequence of a bad speed is reported"; else ok "no consequence of a bad speed"; fi

# Command-line mistakes: "did you mean", what a command expects and what to run instead, in
# the one "upanel: error:" form, exit 2, nothing written.
expect 2 "synonym command" -- "$upanel" solve "$sphere"
contains "synonym command" "upanel: error:"
contains "synonym command" "unknown command 'solve' (did you mean 'run'?)"
expect 2 "misspelt command" -- "$upanel" runn "$sphere"
contains "misspelt command" "did you mean 'run'?"
expect 2 "misspelt option" -- "$upanel" run "$sphere" --out "$bad_dir" --sett x=1
contains "misspelt option" "unknown option '--sett' (did you mean '--set'?)"
contains "misspelt option" "see \`upanel run --help\`"
expect 2 "misspelt option before a missing one" -- "$upanel" sweep "$sphere" --out "$bad_dir" --stt a=1,2
contains "misspelt option before a missing one" "unknown option '--stt' (did you mean '--set'?)"
expect 2 "stray argument" -- "$upanel" check "$sphere" extra
contains "stray argument" "unexpected argument 'extra'"
expect 2 "no such case file" -- "$upanel" check "$work/nope.yaml"
contains "no such case file" "upanel: error:"
contains "no such case file" "nope.yaml': no such file; expected a case file (YAML)"
expect 2 "run directory given as a case" -- "$upanel" check "$work/01_sphere"
contains "run directory given as a case" "is a run directory, not a case file"
expect 2 "render given a case file" -- "$upanel" render "$sphere"
contains "render given a case file" "expects the run directory that \`upanel run\` writes"
contains "render given a case file" "run \`upanel run $sphere\` first"
expect 2 "report given a case file" -- "$upanel" report "$sphere"
contains "report given a case file" "expects the run directory that \`upanel run\` writes"
expect 2 "render given a plain directory" -- "$upanel" render "$work"
contains "render given a plain directory" "has no manifest.json"
expect 2 "resume given a case file" -- "$upanel" run --resume "$sphere"
contains "resume given a case file" "is a case file"
if [ ! -e "$bad_dir" ]; then ok "command-line mistakes write nothing"; else bad "$bad_dir was written"; fi

# Rendering after the run: the video's rate is chosen so a short run still plays for about 5 s
# (10 frames: 2 fps), and the run's report is written again with the frames and the video.
expect 0 "a short run without frames" -- "$upanel" run "$src/cases/03_wagner/case.yaml" --out "$work/later" \
  --set time.steps=10 --set output.snapshot_every=1 --set output.render=false -q
if grep -q "No frames rendered" "$work/later/report.html"; then ok "its report says no frames were rendered"; else bad "report before render"; fi
expect 0 "render --video afterwards" -- "$upanel" render "$work/later" --video --size 320x240
contains "render --video afterwards" "10 frames at 2 fps: 5 s;"
contains "render --video afterwards" "report: "
if ! grep -q "No frames rendered" "$work/later/report.html" && grep -q "<video" "$work/later/report.html"; then
  ok "the report now shows the frames and the video"; else bad "the report was not written again"; fi
expect 0 "render --video --fps 25" -- "$upanel" render "$work/later" --video --size 320x240 --fps 25
contains "render --video --fps 25" "10 frames at 25 fps: 0.4 s)"

# A steady run asked for a video: its one frame, no video, and a note saying why.
expect 0 "steady run with a video" -- "$upanel" run "$src/cases/02_wing_steady/case.yaml" --out "$work/steady_video" \
  --set 'output.render={video: true, size: [320, 240]}'
contains "steady run with a video" "one frame makes no video: writing the frame only"
if [ -s "$work/steady_video/frames/step_000000.png" ] && [ -z "$(find "$work/steady_video" -name '*.mp4')" ]; then
  ok "steady run with a video writes its frame and no MP4"
else
  bad "steady run with a video: $(find "$work/steady_video" -name '*.png' -o -name '*.mp4' | tr '\n' ' ')"
fi
# Numbers people read: no negative zero (the wing's CY is -1e-17 or so).
if grep -qE -- '-0\.0+( |$)' <<<"$out"; then bad "negative zero printed: $(grep -E -- '-0\.0+( |$)' <<<"$out" | head -2)"; else ok "no negative zero in the run's output"; fi

# Crash safety: a run killed with SIGKILL mid-way resumes from its last complete snapshot
# and ends with the same loads as an uninterrupted run (tolerance: round-off of the
# re-factorised system, 1e-9 on coefficients of order 0.1-1).
wagner="$src/cases/03_wagner/case.yaml"
small=(--set bodies.0.geometry.spanwise_panels=16 --set bodies.0.geometry.chordwise_panels=8
       --set time.steps=60 --set output.snapshot_every=4)
expect 0 "uninterrupted reference run" -- "$upanel" run "$wagner" --out "$work/resume_ref" -q "${small[@]}"
# Determinism: the same case with the same thread count gives the same loads.csv, byte for byte.
expect 0 "second identical run" -- "$upanel" run "$wagner" --out "$work/resume_ref2" -q "${small[@]}"
if cmp -s "$work/resume_ref/loads.csv" "$work/resume_ref2/loads.csv"; then ok "identical runs give identical loads.csv"; else bad "two identical runs differ"; fi

for attempt in 1 2; do
  rdir="$work/resume_$attempt"
  "$upanel" run "$wagner" --out "$rdir" -q "${small[@]}" >/dev/null 2>&1 &
  pid=$!
  # Kill once the run is well under way (a different point each attempt), with a 60 s guard.
  # Rows 18 and 26 of 61: far from the end, so on a fast machine the run cannot finish between
  # two polls (at 29 and 46 an idle machine could write the last rows within one 0.1 s poll).
  target=$((10 + 8 * attempt))
  for _ in $(seq 600); do
    rows=$( (wc -l < "$rdir/loads.csv") 2>/dev/null || echo 0)
    [ "$rows" -ge "$target" ] && break
    sleep 0.1
  done
  kill -9 "$pid" 2>/dev/null; wait "$pid" 2>/dev/null
  if grep -q '"status": *"interrupted"' "$rdir/manifest.json"; then ok "killed run $attempt is marked interrupted"; else bad "killed run $attempt: manifest status"; fi
  expect 0 "resume $attempt" -- "$upanel" run --resume "$rdir" -q
  if python3 - "$work/resume_ref/loads.csv" "$rdir/loads.csv" <<'PY'
import csv, sys
a = list(csv.reader(open(sys.argv[1]))); b = list(csv.reader(open(sys.argv[2])))
assert a[0] == b[0], "headers differ"
assert len(a) == len(b), f"{len(a)} rows vs {len(b)}"
worst = max(abs(float(x) - float(y)) for ra, rb in zip(a[1:], b[1:]) for x, y in zip(ra, rb))
print(f"resumed vs uninterrupted: {len(a) - 1} rows, max |difference| {worst:.2e} (tolerance 1e-9)")
sys.exit(0 if worst <= 1e-9 else 1)
PY
  then ok "resume $attempt gives the uninterrupted loads"; else bad "resume $attempt differs"; fi
done
# Ctrl-C (SIGINT) or SIGTERM: the run ends by the signal (exit 128 + n) and says how to go on.
for sig in INT TERM; do
  rdir="$work/resume_sig$sig"
  "$upanel" run "$wagner" --out "$rdir" "${small[@]}" >/dev/null 2>"$work/sig$sig.err" &
  pid=$!
  for _ in $(seq 600); do
    rows=$( (wc -l < "$rdir/loads.csv") 2>/dev/null || echo 0)
    [ "$rows" -ge 18 ] && break
    sleep 0.1
  done
  kill -"$sig" "$pid" 2>/dev/null; wait "$pid"; rc=$?
  want=$((128 + $(kill -l "$sig")))
  if [ "$rc" -eq "$want" ]; then ok "SIG$sig ends the run with exit $rc"; else bad "SIG$sig: exit $rc, expected $want"; fi
  out="$(cat "$work/sig$sig.err")"
  contains "SIG$sig hint" "upanel: interrupted; the run directory keeps every complete step"
  contains "SIG$sig hint" "upanel run --resume $(cd "$rdir" && pwd)"
  expect 0 "resume after SIG$sig" -- "$upanel" run --resume "$rdir" -q
done
# The same with far-wake merging (wake.merge_after: rows merged on even steps, no per-row state).
merged=("${small[@]}" --set wake.merge_after=6 --set output.snapshot_every=3)
expect 0 "merged-wake reference run" -- "$upanel" run "$wagner" --out "$work/merge_ref" -q "${merged[@]}"
rdir="$work/resume_merge"
"$upanel" run "$wagner" --out "$rdir" -q "${merged[@]}" >/dev/null 2>&1 &
pid=$!
for _ in $(seq 600); do
  rows=$( (wc -l < "$rdir/loads.csv") 2>/dev/null || echo 0)
  [ "$rows" -ge 20 ] && break
  sleep 0.1
done
kill -9 "$pid" 2>/dev/null; wait "$pid" 2>/dev/null
expect 0 "resume of the merged-wake run" -- "$upanel" run --resume "$rdir" -q
if python3 - "$work/merge_ref/loads.csv" "$rdir/loads.csv" <<'PY'
import csv, sys
a = list(csv.reader(open(sys.argv[1]))); b = list(csv.reader(open(sys.argv[2])))
assert len(a) == len(b), f"{len(a)} rows vs {len(b)}"
worst = max(abs(float(x) - float(y)) for ra, rb in zip(a[1:], b[1:]) for x, y in zip(ra, rb))
print(f"merged wake, resumed vs uninterrupted: max |difference| {worst:.2e} (tolerance 1e-9)")
sys.exit(0 if worst <= 1e-9 else 1)
PY
then ok "resume of a merged-wake run gives the uninterrupted loads"; else bad "resume of a merged-wake run differs"; fi
expect 2 "resume with --set" -- "$upanel" run --resume "$work/resume_1" --set time.dt=1
expect 0 "resume of a complete run" -- "$upanel" run --resume "$work/resume_1"
contains "resume of a complete run" "already complete"


# ---- Robustness: more of the bad-input catalogue (docs/errors.md) ----

# A stream yaml-cpp 0.7's LoadAll loops on for ever (found by fuzzing): bad input, promptly.
printf ',\n' > "$work/comma.yaml"
expect 2 "lone comma YAML" -- timeout 20 "$upanel" check "$work/comma.yaml"

# Bodies overlapping at t = 0: exit 2 naming both bodies and a point, nothing written.
cat > "$work/overlap.yaml" <<'YAML'
name: overlap
freestream: [10, 0, 0]
bodies:
  - name: first
    geometry: {type: sphere, radius: 1.0, axial_panels: 12, azimuthal_panels: 16}
  - name: second
    placement: {position: [1.2, 0, 0]}
    geometry: {type: sphere, radius: 0.5, axial_panels: 12, azimuthal_panels: 16}
YAML
expect 2 "overlapping bodies (check)" -- "$upanel" check "$work/overlap.yaml"
contains "overlapping bodies (check)" "overlap.yaml: bodies: bodies 'first' and 'second' overlap at t = 0: vertex"
contains "overlapping bodies (check)" "is inside 'second'"
expect 2 "overlapping bodies (run)" -- "$upanel" run "$work/overlap.yaml" --out "$work/overlap_run"
contains "overlapping bodies (run)" "overlap at t = 0"
if [ -e "$work/overlap_run" ]; then bad "overlapping bodies wrote a run directory"; else ok "overlapping bodies wrote nothing"; fi
expect 0 "bodies apart" -- "$upanel" check "$work/overlap.yaml" --set bodies.1.placement.position=[1.6,0,0]
# A body attached to another (parent) may overlap it by design (a hub on a fuselage).
expect 0 "attached bodies may overlap" -- "$upanel" check "$work/overlap.yaml" --set bodies.1.parent=first

# Airfoil files: malformed and not closed (one surface only), through the CLI.
airfoils="$src/tests/data/airfoils"
for bad_af in bad_non_numeric bad_one_surface; do
  sed "s|airfoil: \"NACA 0012\"|airfoil: $airfoils/$bad_af.dat|; s|airfoil: NACA 0012|airfoil: $airfoils/$bad_af.dat|" \
      "$src/cases/02_wing_steady/case.yaml" > "$work/af_$bad_af.yaml"
  if grep -q "$bad_af.dat" "$work/af_$bad_af.yaml"; then
    expect 2 "airfoil file $bad_af" -- "$upanel" run "$work/af_$bad_af.yaml" --out "$bad_dir"
    contains "airfoil file $bad_af" "$bad_af.dat:"
  else
    bad "airfoil file $bad_af: could not point cases/02_wing_steady at it"
  fi
done
if [ -e "$bad_dir" ]; then bad "bad airfoil files wrote $bad_dir"; else ok "bad airfoil files wrote nothing"; fi

# Full disk: writes fail part-way through a run. Exit 3 with the OS reason, and every file
# that is present is complete: manifest.json parses, every snapshot the .pvd lists reads,
# every loads.csv row is whole, no temporary files. Simulated with a file-size limit (EFBIG;
# SIGXFSZ ignored so the write fails instead of killing the process), and, as root where
# mounting works, with a small tmpfs (ENOSPC).
check_complete() {  # NAME DIR
  if python3 - "$2" <<'PY'
import csv, json, os, sys, xml.etree.ElementTree as ET
d = sys.argv[1]
json.load(open(os.path.join(d, "manifest.json")))
rows = list(csv.reader(open(os.path.join(d, "loads.csv"))))
assert rows and rows[0][0] == "time", "loads.csv header"
for i, r in enumerate(rows[1:], 2):
    assert len(r) == len(rows[0]), f"loads.csv line {i}: {len(r)} fields, header has {len(rows[0])}"
    [float(x) for x in r]
if os.path.exists(os.path.join(d, "snapshots.pvd")):
    for ds in ET.parse(os.path.join(d, "snapshots.pvd")).getroot().iter("DataSet"):
        ET.parse(os.path.join(d, ds.get("file")))
for root, _, files in os.walk(d):
    for f in files:
        assert ".tmp" not in f, f"temporary file {f}"
        if f.endswith(".vtp"): ET.parse(os.path.join(root, f))
        if f.endswith(".json"): json.load(open(os.path.join(root, f)))
print(f"{len(rows) - 1} loads rows, all files complete")
PY
  then ok "$1: every file present is complete"; else bad "$1: incomplete files left"; fi
}
disk_run=(run "$wagner" -q "${small[@]}")
out="$( (trap '' XFSZ; ulimit -f 64; exec "$upanel" "${disk_run[@]}" --out "$work/full_disk") 2>&1)"; rc=$?
if [ "$rc" -eq 3 ]; then ok "full disk (file-size limit) (exit 3)"; else bad "full disk (file-size limit): exit $rc, expected 3"; echo "$out" | head; fi
contains "full disk (file-size limit)" "File too large"
check_complete "full disk (file-size limit)" "$work/full_disk"
if [ "$(id -u)" -eq 0 ] && mkdir -p "$work/tiny_fs" && mount -t tmpfs -o size=160k tmpfs "$work/tiny_fs" 2>/dev/null; then
  out="$("$upanel" "${disk_run[@]}" --out "$work/tiny_fs/run" 2>&1)"; rc=$?
  if [ "$rc" -eq 3 ]; then ok "full disk (tmpfs) (exit 3)"; else bad "full disk (tmpfs): exit $rc, expected 3"; echo "$out" | head; fi
  contains "full disk (tmpfs)" "No space left on device"
  check_complete "full disk (tmpfs)" "$work/tiny_fs/run"
  umount "$work/tiny_fs"
else
  echo "SKIP: full disk (tmpfs): needs root and permission to mount a tmpfs"
fi

echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
