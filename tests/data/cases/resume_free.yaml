name: resume_free
description: "A free wing (six degrees of freedom, gravity) crossing a prescribed one: a resumed run must repeat the uninterrupted one"
freestream: [0, 0, 0]
reference: {density: 1.225}
bodies:
  - name: low
    placement: {position: [0, 0, 0], attitude_deg: [0, 4, 0]}
    motion:
      velocity: [-10, 0, 0]
      free:
        mass: 4
        cg: [0.2, 0, 0]
        inertia: {Ixx: 2.5, Iyy: 0.4, Izz: 2.8, Ixz: 0.05}
        rates_deg_s: [5, 0, -2]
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
