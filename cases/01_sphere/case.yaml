# Sphere in a uniform stream: the first check of any panel method against an exact solution.
name: sphere
description: "Unit sphere in a 10 m/s stream; exact potential flow Cp = 1 - 9/4 sin^2(theta)"
freestream: [10, 0, 0]          # m/s, flows along +x (from the -x pole to the +x pole)
bodies:
  - name: sphere
    placement: {position: [0, 0, 0]}   # m: centre of the sphere
    geometry:
      type: sphere
      radius: 1.0               # m
      axial_panels: 32          # pole to pole
      azimuthal_panels: 64      # around the x axis -> 2048 panels
output:
  cuts:                         # Cp along the meridian y > 0 of the plane z = 0, against x
    - {name: meridian, body: sphere, normal: [0, 0, 1], side: [0, 1, 0], along: [1, 0, 0]}
validation:                     # the cut against the exact solution, in the report
  - name: "Cp along a meridian"
    reference: sphere_cp_exact.csv
    x_column: x
    y_column: Cp
    against: "cut:meridian"     # s along the cut = x, from the centre
    error: absolute             # Cp crosses zero: |Cp - Cp_exact|, not a ratio
    tolerance: 0.01             # 2048 panels: about 0.007
    x_label: "x [m]"
    y_label: "Cp"
    reference_label: "exact, 1 - 9/4 sin^2(theta)"
    source: "potential flow past a sphere (Katz & Plotkin, Low-Speed Aerodynamics)"
