#!/usr/bin/env bash
# Hostile and careless input, as a case file someone mailed or a wrong path typed would bring:
# upanel writes only into directories it owns, one writer at a time; every input has a bound;
# a report embeds only files of its run directory. Each attack names its exit code and the
# message fragment that says what was wrong (docs/errors.md lists them).
# Usage: hostile_test.sh UPANEL SOURCE_DIR WORK_DIR
set -u
upanel="$1"; src="$2"; work="$3"
rm -rf "$work"; mkdir -p "$work"
source "$src/tests/cases/test_lib.sh"
inputs="$src/tests/hostile/inputs"
sphere="$src/cases/01_sphere/case.yaml"
wagner="$src/cases/03_wagner/case.yaml"
fast=(--set time.steps=3 --set output.report=false)

# Nothing here may hang: every command has 60 s.
expect_timeout=60

# --- Ownership: a case file cannot make a directory upanel did not write a run directory.
home="$work/home"; mkdir -p "$home"; echo "export PATH" > "$home/.bashrc"; echo notes > "$home/notes.txt"
sed "s|HOME_DIR|$home|" "$inputs/writes_home.yaml" > "$work/writes_home.yaml"
expect 2 "check of a case writing into a foreign directory" -- "$upanel" check "$work/writes_home.yaml"
contains "check of a case writing into a foreign directory" "output.directory: '$home' is not empty (it holds .bashrc, notes.txt) and upanel did not write it"
expect 2 "run into a foreign directory" -- "$upanel" run "$work/writes_home.yaml"
contains "run into a foreign directory" "upanel never replaces files it did not write"
if [ "$(ls -A "$home" | tr '\n' ' ')" = ".bashrc notes.txt " ] && [ "$(cat "$home/.bashrc")" = "export PATH" ]; then
  ok "the foreign directory is untouched"; else bad "foreign directory changed: $(ls -A "$home" | tr '\n' ' ')"; fi
expect 2 "--force does not make a foreign directory upanel's" -- "$upanel" run "$work/writes_home.yaml" --force --out "$home"
touch "$work/a_file"
expect 2 "run directory that is a file" -- "$upanel" run "$sphere" --out "$work/a_file" -q
contains "run directory that is a file" "'$work/a_file' exists and is not a directory"

# Its own directory: the same case replaces its earlier run; another case needs --force, and
# then nothing of the earlier run is left beside the new one.
expect 0 "first run" -- "$upanel" run "$sphere" --out "$work/own" -q
expect 0 "check shows the run replaces its earlier run" -- "$upanel" check "$sphere" --set "output.directory=$work/own"
contains "check shows the run replaces its earlier run" "replaces the earlier run of this case"
expect 0 "same case again" -- "$upanel" run "$sphere" --out "$work/own" -q
echo "mine" > "$work/own/notes.txt"
expect 2 "another case onto it" -- "$upanel" run "$wagner" --out "$work/own" -q "${fast[@]}"
contains "another case onto it" "is the run directory of case 'sphere', not of 'wagner'; choose another path, or pass --force to replace it"
expect 0 "another case with --force" -- "$upanel" run "$wagner" --out "$work/own" -q --force "${fast[@]}"
if [ ! -e "$work/own/report.html" ] && [ -s "$work/own/notes.txt" ] && grep -q '"name": *"wagner"' "$work/own/manifest.json"; then
  ok "--force replaced the earlier run's files (its report.html too) and kept the user's notes.txt"
else bad "after --force: $(ls -A "$work/own" | tr '\n' ' ')"; fi

# A sweep directory is not a run directory, and a run directory is no sweep directory.
expect 2 "sweep onto a run directory" -- "$upanel" sweep "$sphere" --set "freestream=[10,0,0],[20,0,0]" --out "$work/own" -q
contains "sweep onto a run directory" "is a run directory of case 'wagner'; expected a new or empty directory, or a sweep directory"

# --- Locking: a second writer is refused with the holder's pid and command.
"$upanel" run "$wagner" --out "$work/locked" -q --set time.steps=60 --set output.report=false >/dev/null 2>&1 &
holder=$!
for _ in $(seq 300); do [ -s "$work/locked/.upanel.lock" ] && break; sleep 0.05; done
expect 3 "second run into a locked directory" -- "$upanel" run "$wagner" --out "$work/locked" -q "${fast[@]}"
contains "second run into a locked directory" "is in use by another upanel (pid $holder: upanel run $wagner --out $work/locked"
expect 3 "render of a directory being written" -- "$upanel" render "$work/locked" -q
contains "render of a directory being written" "pid $holder"
wait "$holder"; rc=$?
if [ "$rc" -eq 0 ] && grep -q '"status": *"completed"' "$work/locked/manifest.json"; then
  ok "the lock holder finished undisturbed"; else bad "lock holder: exit $rc"; fi
if python3 - "$work/locked/loads.csv" <<'PY'
import csv, sys
t = [float(r["time"]) for r in csv.DictReader(open(sys.argv[1]))]
sys.exit(0 if len(t) == 60 and all(b > a for a, b in zip(t, t[1:])) else 1)
PY
then ok "its loads.csv holds one run: 60 rows, time increasing"; else bad "loads.csv of the locked run is mixed"; fi
expect 0 "after the holder ends, the directory is free" -- "$upanel" report "$work/locked" -q

# --- Bounded inputs: devices, pipes and directories are named as what they are.
expect 2 "case file /dev/zero" -- "$upanel" check /dev/zero
contains "case file /dev/zero" "'/dev/zero' is a device, not a regular file"
mkfifo "$work/pipe.yaml"
expect 2 "case file that is a FIFO (no hang)" -- "$upanel" check "$work/pipe.yaml"
contains "case file that is a FIFO (no hang)" "is a FIFO (named pipe), not a regular file"
mkfifo "$work/pipe_path.csv"
expect 2 "path_file that is a FIFO (no hang)" -- "$upanel" check "$wagner" --set "bodies.0.motion.path_file=$work/pipe_path.csv"
contains "path_file that is a FIFO (no hang)" "is a FIFO (named pipe), not a regular file"
mkdir -p "$work/mesh_dir.stl"
expect 3 "mesh path that is a directory" -- "$upanel" mesh "$work/mesh_dir.stl" "$work/o.obj"
contains "mesh path that is a directory" "is a directory, expected a file"
mkfifo "$work/mesh_pipe.stl"
expect 3 "mesh path that is a FIFO (no hang)" -- "$upanel" mesh "$work/mesh_pipe.stl" "$work/o.obj"
contains "mesh path that is a FIFO (no hang)" "is a FIFO (named pipe)"
head -c 2000 /dev/zero > "$work/big.yaml"
expect 2 "case file above UPANEL_MAX_INPUT_MB" -- env UPANEL_MAX_INPUT_MB=0.001 "$upanel" check "$work/big.yaml"
contains "case file above UPANEL_MAX_INPUT_MB" "above the limit of 0.0 MB for input files (raise it with the environment variable UPANEL_MAX_INPUT_MB)"

# --- Budgets: remeshing and runs say what they would cost before they allocate.
cube="$src/tests/data/meshes/cube.off"
expect 2 "mesh --edge 1e-9" -- "$upanel" mesh "$cube" "$work/o.obj" --edge 1e-9
contains "mesh --edge 1e-9" "would make about 1.39e+19 triangles (surface area 6 m^2), above the limit of 2000000 panels"
expect 2 "mesh --target-panels 1e8" -- "$upanel" mesh "$cube" "$work/o.obj" --target-panels 100000000
contains "mesh --target-panels 1e8" "above the limit of 2000000 panels"
expect 2 "case remesh edge 1e-9 (check)" -- "$upanel" check "$inputs/tiny_edge.yaml"
contains "case remesh edge 1e-9 (check)" "tiny_edge.yaml:11:15: bodies[0].geometry.remesh: remeshing component 'ball': remeshing to edge 1e-09 m would make about 6.89e+18 triangles"
expect 2 "imported mesh above the panel limit" -- env UPANEL_MAX_PANELS=10 "$upanel" mesh "$src/tests/data/meshes/cube.off" "$work/o.obj"
contains "imported mesh above the panel limit" "cube.off: 12 faces, above the limit of 10 panels"
expect 2 "mesh scale of 1e300" -- "$upanel" check "$inputs/mesh_body.yaml" --set bodies.0.geometry.scale=1e300
contains "mesh scale of 1e300" "bodies[0].geometry.scale: got 1e300, expected <= 1e+06 (a factor to metres beyond 1e6 is a mistake)"
expect 2 "refine factor of 1e300" -- "$upanel" check "$inputs/mesh_body.yaml" --set "bodies.0.geometry.remesh={edge: 0.5, refine: [{box: [0,0,0,1,1,1], factor: 1e300}]}"
contains "refine factor of 1e300" "factor: got 1e300, expected <= 1000 (a refinement beyond 1000x is a mistake)"
expect 2 "wing of 2e10 panels" -- "$upanel" check "$inputs/huge_wing.yaml" --set bodies.0.geometry.spanwise_panels=100000000
contains "wing of 2e10 panels" "bodies[0].geometry.spanwise_panels: these panel counts make about 2e+10 panels, above the limit of 2000000"
expect 2 "40 000 panels over the memory budget (check)" -- env UPANEL_MAX_MEMORY_MB=2000 "$upanel" check "$inputs/huge_wing.yaml"
contains "40 000 panels over the memory budget (check)" "of memory (2 dense 40100 x 40100 matrices of 12.9 GB each), above the limit of 2.0 GB (set by UPANEL_MAX_MEMORY_MB)"
expect 2 "40 000 panels over the memory budget (run)" -- env UPANEL_MAX_MEMORY_MB=2000 "$upanel" run "$inputs/huge_wing.yaml" --out "$work/huge" -q
if [ ! -e "$work/huge" ]; then ok "the refused run wrote nothing"; else bad "the refused run wrote $work/huge"; fi
# An allocation that fails anyway (less memory than the estimate said) ends the run with a status.
# (The Wagner wing at twice its spanwise panels: 6060 panels, two 294 MB matrices.)
expect 1 "out of memory during a run" -- bash -c "ulimit -v 700000; exec \"$upanel\" run \"$wagner\" --out \"$work/oom\" -q --set output.report=false --set bodies.0.geometry.spanwise_panels=200"
contains "out of memory during a run" "out of memory: $work/oom keeps every complete step (manifest status out_of_memory)"
if grep -q '"status": *"out_of_memory"' "$work/oom/manifest.json" 2>/dev/null; then ok "manifest says out_of_memory"; else bad "manifest after out of memory: $(grep '"status"' "$work/oom/manifest.json" 2>&1)"; fi

# An image whose header promises 20000 x 20000 pixels is refused before it is decoded.
python3 - "$work/huge.png" <<'PY'
import struct, sys, zlib
def chunk(kind, data):
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xffffffff)
png = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", 20000, 20000, 8, 2, 0, 0, 0))
png += chunk(b"IDAT", zlib.compress(b"\0" * 1000)) + chunk(b"IEND", b"")
open(sys.argv[1], "wb").write(png)
PY
expect 3 "diff of a 20000 x 20000 PNG" -- "$upanel" diff "$work/huge.png" "$work/huge.png"
contains "diff of a 20000 x 20000 PNG" "20000 x 20000 pixels, above the limit of 67108864 pixels (raise it with the environment variable UPANEL_MAX_IMAGE_PIXELS)"

# --- The report embeds files of its run directory only.
expect 0 "a run to tamper with" -- "$upanel" run "$wagner" --out "$work/tampered" -q "${fast[@]}"
ln -s /etc/passwd "$work/tampered/animation.mp4"
python3 - "$work/tampered/manifest.json" animation.mp4 <<'PY'
import json, sys
m = json.load(open(sys.argv[1])); m["files"]["animation"] = sys.argv[2]; json.dump(m, open(sys.argv[1], "w"))
PY
expect 3 "report of a symlink out of the run directory" -- "$upanel" report "$work/tampered"
contains "report of a symlink out of the run directory" "files.animation: 'animation.mp4' is a symbolic link to /etc/passwd, outside the run directory"
python3 - "$work/tampered/manifest.json" ../../../etc/passwd <<'PY'
import json, sys
m = json.load(open(sys.argv[1])); m["files"]["animation"] = sys.argv[2]; json.dump(m, open(sys.argv[1], "w"))
PY
expect 3 "report of a path out of the run directory" -- "$upanel" report "$work/tampered"
contains "report of a path out of the run directory" "files.animation: '../../../etc/passwd' leads outside the run directory"
if ! grep -rqs "root:x:0" "$work/tampered"; then ok "no system file's text reached the run directory"; else bad "/etc/passwd leaked into the run directory"; fi

# --- Numbers: every physical input has a finite range with its reason; nonsense resolution warns.
wing="$src/cases/02_wing_steady/case.yaml"
expect 2 "chord of 1e200" -- "$upanel" check "$wing" --set bodies.0.geometry.chord=1e200
contains "chord of 1e200" "bodies[0].geometry.chord: got 1e200, expected <= 1e+06 [m] (lengths are metres: beyond 1000 km is a unit mistake"
expect 2 "span of 1e200" -- "$upanel" check "$wing" --set bodies.0.geometry.span=1e200
contains "span of 1e200" "bodies[0].geometry.span: got 1e200, expected <= 1e+06 [m]"
expect 2 "speed of 1e308" -- "$upanel" check "$wing" --set freestream.speed=1e308
contains "speed of 1e308" "freestream.speed: got 1e308, expected <= 10000 [m/s] (speeds are m/s"
expect 2 "dt of 1e308" -- "$upanel" check "$wagner" --set time.dt=1e308
contains "dt of 1e308" "time.dt: got 1e308, expected <= 1e+06 [s] (times are seconds"
expect 2 "core radius of 1e308" -- "$upanel" check "$wagner" --set wake.core_radius=1e308
contains "core radius of 1e308" "wake.core_radius: got 1e308, expected <= 1e+06 [m]"
expect 2 "a 309-digit speed" -- "$upanel" check "$wing" --set "freestream.speed=1$(printf '0%.0s' $(seq 308))"
contains "a 309-digit speed" "freestream.speed: got 1e+308, expected <= 10000"
expect 0 "two chordwise panels" -- "$upanel" check "$wing" --set bodies.0.geometry.chordwise_panels=2
contains "two chordwise panels" "warning: body 'wing', component 'wing': chordwise_panels 2 per surface is too coarse for loads"

# --- YAML that yaml-cpp refuses, with the reason a user can act on.
python3 -c "print('name: deep\nbodies: ' + '[' * 5000 + ']' * 5000)" > "$work/deep.yaml"
expect 2 "YAML nested 5000 deep" -- "$upanel" check "$work/deep.yaml"
contains "YAML nested 5000 deep" "malformed YAML: nested deeper than"
printf 'name: tabs\nbodies:\n\t- name: a\n' > "$work/tabs.yaml"
expect 2 "YAML indented with a tab" -- "$upanel" check "$work/tabs.yaml"
contains "YAML indented with a tab" "tabs.yaml:3:2: malformed YAML: illegal block entry (this line is indented with a tab: YAML indents with spaces only)"

echo "hostile input: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
