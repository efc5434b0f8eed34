# Rectangular NACA 0012 wing of aspect ratio 6 at 5 degrees: steady lift, induced drag and
# the Trefftz-plane cross-check.
name: wing_steady
description: "Rectangular NACA 0012 wing, AR 6, alpha 5 deg, 30 m/s"
freestream: {speed: 30, alpha_deg: 5}   # m/s, deg
reference:
  density: 1.225                          # kg/m^3
bodies:
  - name: wing
    reference:
      moment_point: [0.25, 0, 0]          # m: quarter chord of the root
    geometry:
      type: wing
      airfoil: "NACA 0012"
      span: 6.0                           # m, tip to tip
      chord: 1.0                          # m
      chordwise_panels: 24                # per surface, cosine-spaced
      spanwise_panels: 30                 # whole span
      spanwise_spacing: cosine            # clustered at the tips
