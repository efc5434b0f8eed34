# Two wings flying head on into each other through still air, leading edges 3 m apart at
# t = 0: the run must end at the first step where they overlap, before the singular system of
# interpenetrating bodies fails the linear solve's residual check (tests/hostile/overlap_test.sh).
name: head_on
description: "two wings on a collision course"
freestream: [0, 0, 0]
bodies:
  - name: left
    placement: {position: [-1.5, 0, 0], attitude_deg: [0, 0, 180]}   # yaw 180: flies along +x
    motion: {velocity: [10, 0, 0]}
    geometry: {type: wing, airfoil: "0012", span: 2.0, chord: 0.5, chordwise_panels: 8, spanwise_panels: 6}
  - name: right
    placement: {position: [1.5, 0, 0]}
    motion: {velocity: [-10, 0, 0]}
    geometry: {type: wing, airfoil: "0012", span: 2.0, chord: 0.5, chordwise_panels: 8, spanwise_panels: 6}
time: {dt: 0.01, steps: 30}
output: {report: false, section_loads: false}
