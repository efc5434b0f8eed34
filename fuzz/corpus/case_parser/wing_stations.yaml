# Parser fixture: a wing from stations with an airfoil file relative to this file.
name: wing_stations
freestream: {speed: 20, alpha_deg: 4}
bodies:
  - name: wing
    geometry:
      type: wing
      airfoil: test_section.dat
      mirror: true
      stations:
        - {y: 0, chord: 1.2}
        - {y: 2, chord: 0.8, x_le: 0.2, twist_deg: -2}
        - {y: 3, chord: 0.4, x_le: 0.5, z_le: 0.1, airfoil: "NACA 0009"}
