# Short period: a wing and a tail of symmetric sections, in trim at zero incidence without
# gravity, free in heave and pitch (forward speed held), released with a pitch rate of 5 deg/s.
# The pitch oscillation decays with the frequency and damping the code's own steady derivatives
# (CL_alpha, CM_alpha, CM_q) predict; README.md gives both.
name: short_period
description: "Wing + tail free in heave and pitch, released at q = 5 deg/s, 10 m/s"
reference:
  density: 1.225                          # kg/m^3
  moment_point: [0.15, 0, 0]              # m: CM about the CG (the wing's quarter chord)
bodies:
  - name: glider
    motion:
      velocity: [-10, 0, 0]               # m/s: held (x is not free)
      free:
        mass: 400                         # kg: heavy, so the air's apparent mass (1.3 kg) is small
        cg: [0.15, 0, 0]                  # m: the wing's quarter chord
        inertia: {Ixx: 200, Iyy: 160, Izz: 300}   # kg m^2: a period of 7.4 s, 123 chords
        rates_deg_s: [0, 5, 0]            # released pitching nose up
        dof: [z, pitch]                   # heave and pitch
        gravity: 0                        # in trim at alpha = 0 with no lift
    components:
      - name: wing
        geometry: {type: wing, airfoil: "0012", span: 3.858, chord: 0.6, chordwise_panels: 10, spanwise_panels: 12}
      - name: tail                        # quarter chord 1.8 m aft of the wing's, 0.2 m up
        placement: {position: [1.705, 0, 0.2]}
        geometry: {type: wing, airfoil: "0012", span: 1.368, chord: 0.38, chordwise_panels: 6, spanwise_panels: 8}
time:
  dt: 0.05                                # s: U dt / c = 0.83
  steps: 264                              # 13.2 s, 1.8 periods
  start: steady
wake:
  rollup: frozen
  max_rows: 90                            # 4.5 s of wake, 75 chords behind
output:
  snapshot_every: 8
  section_loads: false
