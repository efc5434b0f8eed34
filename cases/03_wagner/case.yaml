# The paper's impulsive start (Fig. 2): a NACA 0015 wing of aspect ratio 50 (nearly 2-D)
# set suddenly into motion at 5 degrees; its lift grows as Wagner's function.
name: wagner
description: "Impulsively started NACA 0015 wing, AR 50, alpha 5 deg, U dt/c = 0.2 (paper Fig. 2)"
bodies:
  - name: wing
    placement: {attitude_deg: [0, 5, 0]}   # 5 deg nose up
    motion: {velocity: [-1, 0, 0]}         # m/s: flies along -x through still fluid
    geometry:
      type: wing
      airfoil: "NACA 0015"
      span: 50                             # m, chord 1 m -> AR 50
      chord: 1
      chordwise_panels: 15                 # per surface: 30 around the section, as in the paper
      spanwise_panels: 100                 # 3000 panels in all (+ tip caps)
      spanwise_spacing: cosine
time:
  dt: 0.2                                  # s: U dt / c = 0.2
  steps: 50                                # U t / c = 10, s = 2 U t / c = 20
  start: impulsive
wake:
  rollup: free                             # force-free rollup, explicit Euler (paper eq. 14)
  shed_fraction: 0.25                      # newest row: 1/4 of the trailing edge's travel
output:
  snapshot_every: 5
