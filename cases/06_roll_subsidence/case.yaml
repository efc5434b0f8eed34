# Roll subsidence: a rectangular wing on a free-to-roll rig (free only in roll about its body x
# axis, through the CG at the quarter chord), released rolling at p b / 2V = 0.05. The roll rate
# decays as exp(-t / tau) with tau = I_xx / (-L_p); README.md compares the measured tau with the
# one predicted from the code's own roll damping L_p.
name: roll_subsidence
description: "Rectangular wing (AR 6.43, NACA 0012) free in roll, released at 14.85 deg/s, 10 m/s"
reference: {density: 1.225}               # kg/m^3: a free body's loads are dimensional
bodies:
  - name: wing
    motion:
      velocity: [-10, 0, 0]               # m/s: flies along -x, held (only roll is free)
      free:
        mass: 40                          # kg (irrelevant here: the translations are held)
        cg: [0.15, 0, 0]                  # m, body frame: the quarter chord, on the centreline
        inertia: {Ixx: 87, Iyy: 20, Izz: 107}  # kg m^2: the wing and the rig's roll inertia
        rates_deg_s: [14.85, 0, 0]        # released rolling right wing up (p b / 2V = 0.05)
        dof: [roll]
    geometry: {type: wing, airfoil: "0012", span: 3.858, chord: 0.6, chordwise_panels: 10, spanwise_panels: 16}
time:
  dt: 0.03                                # s: U dt / c = 0.5
  steps: 150                              # 4.5 s, about 3 tau
  start: steady                           # step 0: the steady solution at the release rate
wake:
  rollup: frozen                          # the helical wake moves with the free stream
output:
  snapshot_every: 5
  section_loads: false
validation:                               # shown in the report: p(t) against the predicted decay
  - name: "Roll rate against the predicted subsidence"
    reference: predicted_p.csv            # p0 exp(-t / tau), tau = I_xx / (-L_p) = 1.6035 s (README.md)
    x_column: t
    y_column: p
    against: "flight:wing.p"              # flight.csv's p of the wing, rad/s
    x_min: 0.5                            # after the release transient (L/p settles within ~0.3 s)
    tolerance: 0.03                       # measured 2.41 % at t = 4.5 s: tau 0.85 % above the prediction
    x_label: "t [s]"
    y_label: "roll rate p [rad/s]"
    reference_label: "p0 exp(-t / tau), tau = I_xx / (-L_p) = 1.6035 s"
    source: "tau from the same wing's steady roll (motion.rotation at p0): L_p = -54.26 N m s; README.md"
