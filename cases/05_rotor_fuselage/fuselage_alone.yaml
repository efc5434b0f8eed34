# Rotor off (paper Fig. 9, steady): the fuselage of case.yaml alone, same remeshed surface, pitch,
# freestream and Cp reference (v_ref = Omega R, so 100 Cp is Ref. 11's Cp). A steady solve.
# With the rotor-disk downwash of the measured thrust (C_T = 0.86/100) instead of rotor panels:
#   upanel run cases/05_rotor_fuselage/fuselage_alone.yaml -o runs/fuselage_downwash \
#     --set 'bodies.0.downwash={hub: [0.6, 0, 0.1371], axis: [0, 0, 1], radius: 0.4572, tip_speed: 100.53, thrust_coefficient: 0.0086}'
name: fuselage_alone
description: "The generic body of 05_rotor_fuselage without the rotor, steady (paper Fig. 9, rotor off)"
freestream: [7.5398, 0, 0]            # m/s, as case.yaml
reference:
  density: 1.225
bodies:
  - name: fuselage
    placement: {attitude_deg: [0, -12, 0]}
    reference:
      velocity: 100.53                 # m/s: Omega R, as case.yaml
    geometry:
      type: fuselage
      length: 2.0
      max_radius: 0.0667
      nose_fraction: 0.1
      tail_fraction: 0.35
      axial_panels: 60
      azimuthal_panels: 24
      remesh: {target_panels: 480}     # the same 490 triangles as case.yaml
output:
  report: false
  cuts:                                # Fig. 9, rotor off: as case.yaml's
    - {name: upper_centreline, body: fuselage, point: [0.6, 0, 0], normal: [0, 1, 0], side: [0, 0, 1]}
  probes:
    - {name: transducer1, body: fuselage, point: [0.737, 0, 0.0667]}
    - {name: under_hub, body: fuselage, point: [0.6, 0, 0.0667]}
    - {name: ahead_of_disk, body: fuselage, point: [0.1, 0, 0.0667]}
    - {name: behind_disk, body: fuselage, point: [1.2, 0, 0.0667]}
