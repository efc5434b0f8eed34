# render: Snapshot -> pixels. OSMesa (GL core profile on llvmpipe) draws; OpenCV encodes
# images and video and sets text through its FreeType module; libavformat moves an MP4's
# index to the front. All stay private: the public headers show std, Eigen and project types.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
# freetype is in libopencv-contrib-dev.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio freetype)
pkg_check_modules(LIBAV REQUIRED IMPORTED_TARGET libavformat libavcodec libavutil)
# Frame text is set in DejaVu Sans (Debian package fonts-dejavu-core), read at run time.
find_path(UPANEL_FONT_DIR NAMES DejaVuSans.ttf DejaVuSans-Bold.ttf
          PATHS /usr/share/fonts/truetype/dejavu NO_DEFAULT_PATH
          DOC "directory holding DejaVuSans.ttf and DejaVuSans-Bold.ttf (Debian: fonts-dejavu-core)")
if(NOT EXISTS "${UPANEL_FONT_DIR}/DejaVuSans.ttf" OR NOT EXISTS "${UPANEL_FONT_DIR}/DejaVuSans-Bold.ttf")
  message(FATAL_ERROR "DejaVu Sans (DejaVuSans.ttf, DejaVuSans-Bold.ttf) not found (UPANEL_FONT_DIR: ${UPANEL_FONT_DIR}): "
                      "install the Debian package fonts-dejavu-core, or set UPANEL_FONT_DIR to their directory")
endif()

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
target_compile_definitions(upanel_render PRIVATE UPANEL_FONT_DIR="${UPANEL_FONT_DIR}")
