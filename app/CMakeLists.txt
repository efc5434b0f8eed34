# app: the upanel command line, the only composition root.
# The git revision is taken at build time (cmake/git_revision.cmake), not at configure time.
set(UPANEL_GIT_REVISION_SOURCE ${CMAKE_CURRENT_BINARY_DIR}/git_revision.cpp)
add_custom_target(upanel_git_revision
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${UPANEL_GIT_REVISION_SOURCE}
          -P ${PROJECT_SOURCE_DIR}/cmake/git_revision.cmake
  BYPRODUCTS ${UPANEL_GIT_REVISION_SOURCE}
  COMMENT "Checking the git revision"
  VERBATIM)
add_executable(upanel
  ${UPANEL_GIT_REVISION_SOURCE}
  main.cpp
  arguments.cpp
  messages.cpp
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
add_dependencies(upanel upanel_git_revision)
target_compile_definitions(upanel PRIVATE UPANEL_VERSION="${PROJECT_VERSION}")
target_link_libraries(upanel PRIVATE upanel::case_file upanel::solver upanel::render upanel::report upanel::sweep CLI11::CLI11 nlohmann_json::nlohmann_json
                                     upanel::warnings)
