# render: Snapshot -> pixels. OSMesa (GL core profile on llvmpipe) draws; OpenCV encodes
# images and video; libavformat moves an MP4's index to the front. All stay private: the
# public headers show std, Eigen and project types.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio)
pkg_check_modules(LIBAV REQUIRED IMPORTED_TARGET libavformat libavcodec libavutil)

add_library(upanel_render STATIC
  colour_map.cpp
  camera.cpp
  scene.cpp
  overlay.cpp
  renderer.cpp
  gl_osmesa.cpp
  image_io.cpp
  image_diff.cpp
  video_writer.cpp
  mp4_faststart.cpp
  run_render.cpp
)
add_library(upanel::render ALIAS upanel_render)
target_link_libraries(upanel_render
  PUBLIC upanel::snapshot
  PRIVATE PkgConfig::OSMESA PkgConfig::LIBAV ${OpenCV_LIBS} upanel::warnings)
target_include_directories(upanel_render SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
