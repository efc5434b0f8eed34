name: resume_relative
description: "Two small wings on crossing paths: a resumed run must repeat the uninterrupted one"
freestream: [0, 0, 0]
bodies:
  - name: low
    placement: {position: [0, 0, 0], attitude_deg: [0, 4, 0]}
    motion: {velocity: [-10, 0, 0]}
    geometry: {type: wing, airfoil: "NACA 2412", span: 3.0, chord: 0.6, chordwise_panels: 5, spanwise_panels: 8}
  - name: high
    placement: {position: [-3.0, -1.5, 0.8], attitude_deg: [0, 6, -90]}
    motion: {velocity: [0, 10, 0]}
    geometry: {type: wing, airfoil: "NACA 4412", span: 4.0, chord: 1.0, chordwise_panels: 5, spanwise_panels: 8}
time:
  dt: 0.02
  steps: 40
  start: steady
  start_rows: 6
wake:
  rollup: free
  core: cutoff
  core_radius: 0.001
output:
  snapshot_every: 4
  section_loads: false
  report: false
