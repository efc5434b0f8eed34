# Remeshing to an edge of 1 nm: about 1e18 triangles; refused before any memory is spent.
name: tiny_edge
freestream: [10, 0, 0]
bodies:
  - name: ball
    geometry:
      type: sphere
      radius: 0.5
      axial_panels: 8
      azimuthal_panels: 16
      remesh: {edge: 1.0e-9}
