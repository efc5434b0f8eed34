# A case that tries to make a directory it did not create (HOME_DIR, substituted by the test)
# its run directory.
name: sphere
freestream: [10, 0, 0]
bodies:
  - name: ball
    geometry: {type: sphere, radius: 0.5, axial_panels: 8, azimuthal_panels: 16}
output:
  directory: HOME_DIR
  report: false
