# The sweep of the tests (tests/sweep/): tests/sweep/pass.yaml over the small sphere's lateral
# offset. Each member runs in a second or two on one core.
sweep:
  case: pass.yaml
  parameters:
    bodies.0.placement.position.1: [3, 2.5, 2, 1.5]
