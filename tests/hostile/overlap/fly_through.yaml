# A small sphere flying along x straight through a large one at rest in the stream: the run
# must end with status collision at the first step where they overlap (tests/hostile/overlap_test.sh).
name: fly_through
description: "small sphere on a path through a large sphere"
freestream: [5, 0, 0]
bodies:
  - name: small
    placement: {position: [-2.5, 0, 0]}
    motion: {velocity: [8, 0, 0]}
    geometry: {type: sphere, radius: 0.3, axial_panels: 8, azimuthal_panels: 12}
  - name: big
    geometry: {type: sphere, radius: 1.0, axial_panels: 12, azimuthal_panels: 16}
time: {dt: 0.02, steps: 40}
