# report: run directories -> one self-contained HTML report (docs/report.md). Reads run
# directories through solver/snapshot only (architecture R2); the Mustache engine (Debian
# libkainjow-mustache-dev, header only) is included in html.cpp alone (R4).
find_path(KAINJOW_MUSTACHE_INCLUDE_DIR kainjow/mustache.hpp REQUIRED
          DOC "kainjow Mustache header (Debian: libkainjow-mustache-dev)")

add_library(upanel_report STATIC
  format.cpp
  plot_range.cpp
  encode.cpp
  run_data.cpp
  view3d.cpp
  spectrum.cpp
  build_view.cpp
  html.cpp
  report.cpp
)
add_library(upanel::report ALIAS upanel_report)
target_link_libraries(upanel_report
  PUBLIC upanel::snapshot
  PRIVATE nlohmann_json::nlohmann_json upanel::warnings)
target_include_directories(upanel_report SYSTEM PRIVATE ${KAINJOW_MUSTACHE_INCLUDE_DIR})
# nettle (Debian nettle-dev) hashes the inlined scripts for the page's Content-Security-Policy.
find_package(PkgConfig REQUIRED)
pkg_check_modules(NETTLE REQUIRED IMPORTED_TARGET nettle)
target_link_libraries(upanel_report PRIVATE PkgConfig::NETTLE)
# Templates are read at report time, so `--templates DIR` can replace them; this is the default.
target_compile_definitions(upanel_report PRIVATE UPANEL_TEMPLATES_DIR="${PROJECT_SOURCE_DIR}/templates")
