# A small sphere passing a large one 0.11 m clear of its surface, through the corner of its
# bounding box (so the vertex test runs): no overlap, the run completes (tests/hostile/overlap_test.sh).
name: near_miss
description: "small sphere passing close to a large sphere"
freestream: [5, 0, 0]
bodies:
  - name: small
    placement: {position: [-2.5, 1.0, 1.0]}
    motion: {velocity: [8, 0, 0]}
    geometry: {type: sphere, radius: 0.3, axial_panels: 8, azimuthal_panels: 12}
  - name: big
    geometry: {type: sphere, radius: 1.0, axial_panels: 12, azimuthal_panels: 16}
time: {dt: 0.02, steps: 40}
output: {report: false}
