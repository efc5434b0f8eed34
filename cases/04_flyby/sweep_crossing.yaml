# The flyby's crossing timing: where the large airplane starts along the small one's path
# (x of its right tip at t = 0: -2.75 c1 shipped, up to 0, the small airplane's nose) against
# the vertical separation: 4 x 3 = 12 members (README.md, "Crossing-geometry study").
#   upanel sweep cases/04_flyby/sweep_crossing.yaml --dry-run
#   upanel sweep cases/04_flyby/sweep_crossing.yaml --jobs 2
sweep:
  case: case.yaml
  parameters:
    # m: the large airplane's quarter-chord x at t = 0; its right tip is 3.625 m further along +x
    # (x_tip = -2.75, -1.36, -0.5, 0 c1)
    bodies.1.placement.position.0: [-6.375, -4.985, -4.125, -3.625]
    bodies.1.placement.position.2: [1.13, 2, 3.5]   # m: dz/c1 (c1 = 1 m)
  set:
    output.render: false
  slurm:
    time: "00:30:00"
    cpus_per_task: 2
    memory: 2G
