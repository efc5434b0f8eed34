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
validation:                                # shown in the report: the paper's Fig. 2 comparison
  - name: "Lift growth after the impulsive start"
    reference: wagner.csv                  # exact Wagner function (Garrick, NACA Report 629)
    x_column: s
    y_column: phi
    against: wing.CL
    x_scale: 2.0                           # s = 2 U t / c (U = 1 m/s, c = 1 m)
    normalise: steady                      # CL(t) / CL(inf), CL(inf) from a steady solve
    x_min: 2                               # the first half-chord is the added-mass spike
    x_max: 20
    tolerance: 0.03                        # 3 % at U dt/c = 0.2
    x_label: "s = 2 U t / c [half-chords]"
    y_label: "CL(t) / CL(inf)"
    reference_label: "Wagner phi(s), exact 2-D"
    source: "H. Wagner (1925); exact values: Garrick, NACA Report 629 (1938)"
