# The paper's flyby with the small airplane in free flight (a step beyond the paper, issue
# "Free flight"): the same geometry and paths as case.yaml, but the small airplane responds to
# its loads, as a 5.5 kg model glider trimmed for its own cruise (README.md, "Free flight").
# All six degrees of freedom here; roll only, on its straight path:
#   upanel run cases/04_flyby/free_flight.yaml --set 'bodies.0.motion.free.dof=[roll]'
# The separation is the parameter, as in case.yaml:
#   upanel sweep cases/04_flyby/free_flight.yaml --set bodies.1.placement.position.2=1.13,2,3.5,5
name: flyby_free
description: "The flyby with the small airplane free in six degrees of freedom, dz/c1 = 2"
freestream: [0, 0, 0]                       # still air: both airplanes move through it
reference:
  density: 1.225                            # kg/m^3
bodies:
  - name: small                             # airplane 2: at the origin at t = 0, flying along -x
    placement: {position: [0, 0, 0], attitude_deg: [0, 0, 0]}   # pitch found by the trim
    motion:
      velocity: [-10, 0, 0]                 # m/s: U, initial
      free:
        mass: 5.494                         # kg: weight = lift at CL 0.38, 10 m/s (README)
        cg: [0.1169, 0, 0]                  # m: where the trimmed CM vanishes, 7.9 % c ahead of the neutral point
        inertia: {Ixx: 2.8, Iyy: 1.2, Izz: 3.9}   # kg m^2: a model glider of this span (README)
        thrust: {force: [-1.11, 0, 0]}      # N along body -x: the trimmed drag, so cruise is level
    trim: {target_cl: 0.38}                 # cruise (paper): the initial pitch
    # reference: area, span, chord of the main wing (first wing component); the moment point
    # defaults to the main wing's root quarter chord = the body origin (paper Fig. 6).
    components:
      - name: wing                          # AR 6.43, chord 0.6 c1: 17 x 2 chordwise, 18 spanwise, 2 caps = 646 panels
        placement: {position: [-0.15, 0, 0]}   # m: quarter chord at the body origin
        geometry:
          type: wing
          airfoil: "NACA 2412"
          span: 3.858                       # m: 6.43 x 0.6
          chord: 0.6                        # m
          chordwise_panels: 17
          spanwise_panels: 18
      - name: tail                          # AR 3.60, chord 0.38 c1: 10 x 2 chordwise, 20 spanwise, 2 caps = 420 panels
        placement: {position: [1.705, 0, 0.2]}  # m: quarter chord 1.8 c1 (3 wing chords) aft, 0.2 c1 up
        geometry:
          type: wing
          airfoil: "0012"
          span: 1.368                       # m: 3.60 x 0.38
          chord: 0.38                       # m
          chordwise_panels: 10
          spanwise_panels: 20
  - name: large                             # airplane 1: flying along +y, starting 1.36 c1 to the small one's left
    # yaw -90: body x (aft) = world -y, body y (starboard) = world +x. Position = the wing's
    # quarter chord: leading edge at y = -1.36, right tip at x = -2.75 (crossed by the small
    # airplane's wing at U t/c1 = 2.75), z = dz (the sweep parameter; 2 here, the paper's
    # Fig. 3 is 1.13: see README, "Stability").
    placement: {position: [-6.375, -1.61, 2.0], attitude_deg: [0, 0, -90]}
    motion: {velocity: [0, 10, 0]}          # m/s: the same speed U
    trim: {target_cl: 1.40}                 # landing (paper)
    components:
      - name: wing                          # AR 7.25, chord c1: 12 x 2 chordwise, 16 spanwise, 2 caps = 408 panels
        placement: {position: [-0.25, 0, 0]}
        geometry:
          type: wing
          airfoil: "NACA 4412"
          span: 7.25                        # m
          chord: 1.0                        # m
          chordwise_panels: 12
          spanwise_panels: 16
time:
  dt: 0.02                                  # s: U dt / c1 = 0.2 (paper)
  steps: 100                                # U t / c1 = 20: the response outlasts the crossing
  start: steady                             # paper: started from the steady solution
  start_rows: 20
wake:
  rollup: free
  core: cutoff                              # paper: no induced velocity within the core
  core_radius: 0.001                        # m: 0.001 c1 (paper)
output:
  snapshot_every: 5
  section_loads: false
  report: true
