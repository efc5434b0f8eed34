# app: the upanel command line, the only composition root.
add_executable(upanel
  main.cpp
  cmd_run.cpp
  cmd_check.cpp
  cmd_mesh.cpp
  cmd_render.cpp
  cmd_report.cpp
  cmd_sweep.cpp
  progress.cpp
  run_info.cpp
  validation.cpp
)
target_compile_definitions(upanel PRIVATE UPANEL_VERSION="${PROJECT_VERSION}"
                                          UPANEL_GIT_REVISION="${UPANEL_GIT_REVISION}")
target_link_libraries(upanel PRIVATE upanel::solver upanel::render upanel::report CLI11::CLI11 nlohmann_json::nlohmann_json
                                     upanel::warnings)
