# A small sphere passing a large one at rest in the stream, for the sweep tests
# (tests/sweep/): a sweep over the lateral offset bodies.0.placement.position.1 gives members
# that complete in a second or two, and an offset of 0 puts the small sphere on a path through
# the large one, a member that fails by itself (status collision at step 8).
name: pass
description: "small sphere passing a large sphere at a swept lateral offset"
freestream: [5, 0, 0]
bodies:
  - name: small
    placement: {position: [-2.5, 2, 0]}
    motion: {velocity: [8, 0, 0]}
    geometry: {type: sphere, radius: 0.3, axial_panels: 8, azimuthal_panels: 12}
  - name: big
    geometry: {type: sphere, radius: 1.0, axial_panels: 12, azimuthal_panels: 16}
time: {dt: 0.02, steps: 30}
output: {render: false, report: false}
