# upanel::surface: surface import (STL/OBJ/OFF/PLY), isotropic remeshing, mesh quality and the
# AABB-tree SurfaceLocator, behind surface.hpp; CGAL only in remesh_cgal.cpp. CGAL is header-only
# here; linking CGAL::CGAL privately keeps its flags (e.g. -frounding-math) and include paths on
# this one target. CGAL's imported target is used, never UseCGAL.cmake, so CGAL does not touch
# CMAKE_BUILD_TYPE or CMAKE_CXX_FLAGS.
set(CGAL_DO_NOT_WARN_ABOUT_CMAKE_BUILD_TYPE TRUE)
find_package(CGAL REQUIRED)
add_library(upanel_surface STATIC remesh_cgal.cpp mesh_file_check.cpp)
add_library(upanel::surface ALIAS upanel_surface)
target_link_libraries(upanel_surface PUBLIC upanel::geometry PRIVATE CGAL::CGAL upanel::warnings)
