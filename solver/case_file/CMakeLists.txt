# upanel::case_file, the layer above the solver: case files (YAML) -> CaseFile (the simulation input, output and validation
# settings) and the resolved echo; --set overrides. yaml-cpp stays inside this module.
add_library(upanel_case_file STATIC
  yaml_reader.cpp
  read_geometry.cpp
  read_motion.cpp
  case_checks.cpp
  overrides.cpp
  case_parser.cpp
  sweep_file.cpp
)
add_library(upanel::case_file ALIAS upanel_case_file)
target_link_libraries(upanel_case_file PUBLIC upanel::solver PRIVATE upanel::flight yaml-cpp upanel::warnings)
