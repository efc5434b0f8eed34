# Parser fixture: three problems, all reported together.
name: bad case
bodies:
  - name: ball
    geometry:
      type: sphere
      raduis: 1
      azimuthal_panels: 2
