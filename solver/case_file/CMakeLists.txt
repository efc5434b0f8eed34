# upanel::case_file: case files (YAML) -> CaseSpec, the resolved echo, --set overrides.
add_library(upanel_case_file STATIC case_parser.cpp)
add_library(upanel::case_file ALIAS upanel_case_file)
# Mesh-file bodies are read (import_surface) while parsing, so file errors point at the `file` key.
target_link_libraries(upanel_case_file PUBLIC upanel::geometry upanel::surface PRIVATE yaml-cpp upanel::warnings)
