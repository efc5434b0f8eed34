# 40 000 panels: ten dense 40 000 x 40 000 matrices, about 128 GB, refused before they are
# allocated (the test lowers the budget to 2 GB, so the refusal holds on any machine).
name: huge_wing
freestream: {speed: 10, alpha_deg: 4}
bodies:
  - name: wing
    geometry: {type: wing, airfoil: "0012", span: 40, chord: 1, chordwise_panels: 50, spanwise_panels: 400}
