#!/usr/bin/env bash
# `upanel mesh` end to end: good files import, remesh and write; bad files and flags give exit
# code 2 (input) or 3 (I/O) with a message naming the file or flag and what was expected.
# Usage: mesh_cli_test.sh UPANEL SOURCE_DIR WORK_DIR
set -u
upanel="$1"; src="$2"; work="$3"
data="$src/tests/data/meshes"
rm -rf "$work"; mkdir -p "$work"
source "$(dirname "${BASH_SOURCE[0]}")/test_lib.sh"

# Good: every format converts; remeshing prints before/after statistics and writes the file.
for f in cube_ascii.stl cube_binary.stl cube.obj cube.off cube.ply; do
  expect 0 "convert $f" -- "$upanel" mesh "$data/$f" "$work/${f%.*}.vtp"
  contains "convert $f" "input: 12 panels"
  if [ -s "$work/${f%.*}.vtp" ]; then ok "$f written"; else bad "$f: no output"; fi
done
expect 0 "remesh cube" -- "$upanel" mesh "$data/cube.obj" "$work/cube_remeshed.obj" --target-panels 400 \
  --refine "0.5,-0.1,-0.1,1.1,1.1,1.1:2" --scale 2
contains "remesh cube" "output: "
contains "remesh cube" "min angle"
contains "remesh cube" "volume 8 m^3"
expect 0 "re-import remeshed" -- "$upanel" mesh "$work/cube_remeshed.obj" "$work/again.vtp"
expect 0 "inverted is flipped" -- "$upanel" mesh "$data/inverted_cube.obj" "$work/flipped.obj"
contains "inverted is flipped" "inside out"
if [ -z "$(find "$work" -name '*.tmp')" ]; then ok "no temporary files left"; else bad "temporary files left"; fi

# Bad files: exit 2 naming the file and the problem; missing file: exit 3.
expect 2 "open mesh" -- "$upanel" mesh "$data/open_cube.obj" "$work/x.obj"
contains "open mesh" "open_cube.obj"
contains "open mesh" "not closed"
expect 2 "non-manifold" -- "$upanel" mesh "$data/nonmanifold_edge.obj" "$work/x.obj"
contains "non-manifold" "non-manifold edge"
expect 2 "self-intersecting" -- "$upanel" mesh "$data/self_intersecting.obj" "$work/x.obj"
contains "self-intersecting" "intersects itself"
expect 2 "inverted, no fix" -- "$upanel" mesh "$data/inverted_cube.obj" "$work/x.obj" --no-fix-orientation
contains "inverted, no fix" "inside out"
expect 2 "garbled" -- "$upanel" mesh "$data/garbled.off" "$work/x.obj"
contains "garbled" "garbled.off"
expect 2 "empty" -- "$upanel" mesh "$data/empty.stl" "$work/x.obj"
contains "empty" "empty"
expect 2 "unknown input format" -- "$upanel" mesh "$data/cube.xyz" "$work/x.obj"
contains "unknown input format" "unknown surface format"
expect 3 "missing file" -- "$upanel" mesh "$data/no_such.stl" "$work/x.obj"
contains "missing file" "no_such.stl"
if [ ! -e "$work/x.obj" ]; then ok "bad input writes nothing"; else bad "bad input wrote x.obj"; fi

# Bad flags: exit 2 naming the flag and what was expected.
expect 2 "output format" -- "$upanel" mesh "$data/cube.obj" "$work/x.stl"
contains "output format" "expected a .obj or .vtp"
expect 2 "both targets" -- "$upanel" mesh "$data/cube.obj" "$work/x.obj" --target-panels 100 --edge 0.1
expect 2 "negative panels" -- "$upanel" mesh "$data/cube.obj" "$work/x.obj" --target-panels -5
contains "negative panels" "--target-panels"
expect 2 "bad refine" -- "$upanel" mesh "$data/cube.obj" "$work/x.obj" --edge 0.2 --refine "0,0,0,1,1:2"
contains "bad refine" "--refine"
contains "bad refine" "XMIN,YMIN,ZMIN,XMAX,YMAX,ZMAX:FACTOR"
expect 2 "refine factor" -- "$upanel" mesh "$data/cube.obj" "$work/x.obj" --edge 0.2 --refine "0,0,0,1,1,1:abc"
contains "refine factor" "factor 'abc'"
expect 2 "refine without remesh" -- "$upanel" mesh "$data/cube.obj" "$work/x.obj" --refine "0,0,0,1,1,1:2"
expect 2 "bad scale" -- "$upanel" mesh "$data/cube.obj" "$work/x.obj" --scale 0
contains "bad scale" "--scale"
expect 2 "bad feature angle" -- "$upanel" mesh "$data/cube.obj" "$work/x.obj" --edge 0.2 --feature-angle 200
contains "bad feature angle" "--feature-angle"
expect 2 "non-numeric panels" -- "$upanel" mesh "$data/cube.obj" "$work/x.obj" --target-panels many
expect 3 "unwritable output" -- "$upanel" mesh "$data/cube.obj" "$work/no_dir/x.obj"
contains "unwritable output" "no_dir/x.obj"

echo "mesh CLI: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
