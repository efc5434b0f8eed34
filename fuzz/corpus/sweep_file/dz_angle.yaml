# The flyby over the vertical separation and the crossing angle: 4 x 2 = 8 members (docs/sweeps.md).
#   upanel sweep cases/04_flyby/sweep_dz_angle.yaml --dry-run          # the members and their cost
#   upanel sweep cases/04_flyby/sweep_dz_angle.yaml                    # on this machine
#   upanel sweep cases/04_flyby/sweep_dz_angle.yaml --engine slurm     # as a Slurm job array
sweep:
  case: case.yaml
  parameters:
    bodies.1.placement.position.2: [1.13, 2, 3.5, 5]   # m: dz/c1 of the paper's Figs. 4-7 (c1 = 1 m)
    # The large airplane's path at a crossing angle to the small one's (90 deg: the paper's), its
    # heading turned with it and its start moved so it passes the same point, (-6.375, 0) m, at
    # the same time, t = 0.161 s: velocity 10 (-cos a, sin a, 0) m/s, yaw -a.
    crossing_deg:
      labels: [90, 60]
      zip:
        bodies.1.motion.velocity: [[0, 10, 0], [-5, 8.660254, 0]]
        bodies.1.placement.attitude_deg: [[0, 0, -90], [0, 0, -60]]
        bodies.1.placement.position.0: [-6.375, -5.57]
        bodies.1.placement.position.1: [-1.61, -1.3943]
  set:
    output.render: false          # the comparison report is the product; frames per member on demand
  slurm:                          # the cluster's settings for --engine slurm
    time: "00:30:00"
    cpus_per_task: 2
    memory: 2G
