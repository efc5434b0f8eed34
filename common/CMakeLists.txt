# upanel::common, the ground floor: the project's vocabulary (errors with their exit codes,
# whole-file reading, numbers as text) that every other module uses. Namespace upanel.
add_library(upanel_common STATIC errors.cpp file_io.cpp text.cpp csv.cpp base64.cpp limits.cpp colour_range.cpp curve_names.cpp)
add_library(upanel::common ALIAS upanel_common)
target_include_directories(upanel_common PUBLIC ${PROJECT_SOURCE_DIR})
# fmt is the project's formatting library: any .cpp may use it (never a public header).
target_link_libraries(upanel_common PUBLIC Eigen3::Eigen fmt::fmt PRIVATE upanel::warnings)
