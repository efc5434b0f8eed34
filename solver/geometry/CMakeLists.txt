# upanel::geometry: panel meshes and their parametric generators (airfoils, wings, bodies of
# revolution, rotor blades).
add_library(upanel_geometry STATIC mesh.cpp airfoil.cpp wing.cpp revolution.cpp rotor.cpp attitude.cpp reference.cpp plane_cut.cpp)
add_library(upanel::geometry ALIAS upanel_geometry)
target_link_libraries(upanel_geometry PUBLIC upanel::common PRIVATE upanel::warnings)
