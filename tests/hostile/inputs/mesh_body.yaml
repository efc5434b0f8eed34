# An imported surface (the unit cube of tests/data/meshes) as a body, for limits on its keys.
name: mesh_body
freestream: [10, 0, 0]
bodies:
  - name: box
    geometry: {type: mesh, file: ../../data/meshes/cube.off}
