# The paper's rotor/fuselage case (Figs. 8-11): a four-bladed rotor turning over an
# axisymmetric generic body in forward flight at advance ratio J = U/(Omega R) = 0.075, the whole
# configuration pitched 12 deg nose down. Dimensions after the generic rotor/body experiments
# the paper compares with (its Ref. 11); see README.md for what is the paper's and what is ours.
name: rotor_fuselage
description: "Four-bladed rotor over a generic body, J = 0.075, pitched 12 deg nose down (paper Figs. 8-11)"
freestream: [7.5398, 0, 0]            # m/s: U = J Omega R = 0.075 x 100.53 m/s, from the nose
reference:
  density: 1.225                       # kg/m^3
bodies:
  - name: fuselage
    placement: {attitude_deg: [0, -12, 0]}   # the whole configuration pitched 12 deg nose down
    reference:
      velocity: 100.53                 # m/s: tip speed Omega R, so 100 Cp is Ref. 11's Cp (README)
    geometry:
      type: fuselage                   # nose at x = 0, tail at x = 2 m (x aft)
      length: 2.0
      max_radius: 0.0667               # m: 0.146 R
      nose_fraction: 0.1
      tail_fraction: 0.35
      axial_panels: 60                 # the generated body the remesher starts from
      azimuthal_panels: 24
      remesh: {target_panels: 480}     # 490 panels come out (the paper: 490), through the CGAL remesher
  - name: rotor
    parent: fuselage                   # placement and spin in the fuselage frame
    placement: {position: [0.6, 0, 0.1371]}   # hub 0.3 R above the body axis (no shaft tilt)
    motion:
      rotation: {rpm: 2100, axis: [0, 0, 1], point: [0, 0, 0]}   # ccw seen from above: advancing side to starboard
    reference:
      velocity: 100.53                 # m/s: tip speed Omega R = 2 pi 35 x 0.4572
      velocity_mode: local             # blade Cp from each section's own speed (Fig. 11)
    geometry:
      type: rotor
      blades: 4
      radius: 0.4572                   # m (18 in)
      root_cutout: 0.2
      chord: 0.0864                    # m (3.4 in), aspect ratio R/c = 5.3
      twist_deg: 13                    # the paper: 13 deg from tip to root, larger at the root
      collective_deg: 8                # pitch at 0.75 R (our choice, see README)
      airfoil: "0015"
      direction: ccw
      chordwise_panels: 17             # 17 x 2 chordwise x 17 spanwise + 2 caps = 612 per blade (the paper)
      spanwise_panels: 17
time:
  dt: 0.00059524                       # s: 7.5 deg of rotor turn per step (48 steps per revolution)
  steps: 96                            # two revolutions
wake:
  rollup: free
  core: smooth
  core_radius: 0.0173                  # m: 0.2 blade chords (README)
  own_potential_rows: 12               # a quarter revolution: older rows act on their own blade in velocity form (README)
output:
  snapshot_every: 4
  section_loads: true
  chordwise: {stations: [0.7]}        # Fig. 11: at the last step blade1 is at psi = 90 deg, blade3 at 270 deg
  cuts:                                # Fig. 9: Cp along the upper centreline, s = x - x_hub (body frame)
    - {name: upper_centreline, body: fuselage, point: [0.6, 0, 0], normal: [0, 1, 0], side: [0, 0, 1],
       times: [0.0535716]}             # step 90: the blades at psi = 45 deg (mod 90), revolution 2
  render:                              # two revolutions, 12 frames each
    views: [{camera: iso}, {camera: side}]   # frames/iso/, frames/side/, animation_iso.mp4, animation_side.mp4
    field: cp
    size: [1280, 720]
    fps: 8                             # about 1.5 s per revolution
  probes:                              # body frame of the fuselage: x aft, z up; body top at z = 0.0667
    - {name: transducer1, body: fuselage, point: [0.737, 0, 0.0667]}   # 0.3 R aft of the hub, under the disk
    - {name: under_hub, body: fuselage, point: [0.6, 0, 0.0667]}
    - {name: ahead_of_disk, body: fuselage, point: [0.1, 0, 0.0667]}
    - {name: behind_disk, body: fuselage, point: [1.2, 0, 0.0667]}
validation:                            # the paper's one measured load, drawn over the CT history
  - name: "Rotor thrust against the measured C_T"
    reference: measured_ct.csv
    x_column: time
    y_column: CT
    against: rotor.CT
    tolerance: 0                       # a value to compare with, not a check: C_T is still developing in revolution 2
    x_label: "time [s]"
    y_label: "C_T = T / (rho pi Omega^2 R^4)"
    reference_label: "measured C_T = 0.0086 (Ref. 11)"
    source: "the paper, rotor/body case: 'a measured thrust coefficient of C_T = 0.86' (100 C_T)"
