# The paper's flyby (Figs. 3-7): a large airplane (one rectangular wing) crossing above the
# path of a small airplane (wing + horizontal tail as one body) at 90 deg. Lengths in units of
# the large wing's chord c1 = 1 m; both fly at U = 10 m/s through still air. Geometry, timing
# and the choices the paper does not give: README.md. The separation is the parameter:
#   upanel sweep cases/04_flyby/case.yaml --set bodies.1.placement.position.2=1.13,2,3.5,5
name: flyby
description: "Two airplanes on paths crossing at 90 deg (paper Figs. 3-7), dz/c1 = 2"
freestream: [0, 0, 0]                       # still air: both airplanes move through it
reference:
  density: 1.225                            # kg/m^3
bodies:
  - name: small                             # airplane 2: at the origin at t = 0, flying along -x
    placement: {position: [0, 0, 0], attitude_deg: [0, 0, 0]}   # pitch found by the trim
    motion: {velocity: [-10, 0, 0]}         # m/s: U
    trim: {target_cl: 0.38}                 # cruise (paper)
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
  steps: 65                                 # U t / c1 = 13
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
  render:                                   # the encounter, both wakes in view
    views: [{camera: top}, {camera: iso}]   # frames/top/, frames/iso/, animation_top.mp4, animation_iso.mp4
    field: cp
    size: [1280, 720]
    fps: 6                                  # one frame per 5 steps: about 2.3 s of video
    wake_extent: 0.4                        # frame the crossing, not the steady wakes' far ends
validation:                                 # the paper's aileron limits over the small airplane's roll moment
  - name: "Small airplane's roll moment and the aileron limits"
    reference: aileron_limits.csv
    x_column: Ut_c1
    y_column: upper
    against: small.Croll
    x_scale: 10                             # U t / c1 = 10 t (U = 10 m/s, c1 = 1 m)
    x_label: "U t / c1"
    y_label: "Croll of the small airplane"
    reference_label: "aileron limit +0.03 (paper)"
    source: "the paper, flyby: aileron control limits estimated at C_roll = +/-0.03"
  - name: "Small airplane's roll moment and the aileron limits"
    reference: aileron_limits.csv
    x_column: Ut_c1
    y_column: lower
    against: small.Croll
    x_scale: 10
    x_label: "U t / c1"
    y_label: "Croll of the small airplane"
    reference_label: "aileron limit -0.03 (paper)"
    source: "the paper, flyby: aileron control limits estimated at C_roll = +/-0.03"
