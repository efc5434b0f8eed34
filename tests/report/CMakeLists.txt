# Report tests: unit tests of the report module (label unit), golden text of the generated HTML
# and the report opened in headless Chromium (label golden). Included from tests/CMakeLists.txt
# (upanel_gtest is defined there). Baselines: tests/data/report/*.html; rewrite them on purpose
# with UPANEL_UPDATE_GOLDEN=1. Screenshots: <build>/tests/report/screenshots/.

# Synthetic run directories and a dependency-free PNG writer.
add_library(upanel_report_fixtures STATIC fixtures.cpp png.cpp)
target_include_directories(upanel_report_fixtures PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(upanel_report_fixtures PUBLIC upanel::snapshot PRIVATE upanel_test_support upanel::warnings)

get_filename_component(_upanel_root "${CMAKE_CURRENT_SOURCE_DIR}/../.." ABSOLUTE)
set(_report_test_definitions
    UPANEL_REPORT_TEST_DATA="${_upanel_root}/tests/data/report"
    UPANEL_REPORT_TEST_SOURCE="${CMAKE_CURRENT_SOURCE_DIR}"
    UPANEL_REPORT_TEST_OUTPUT="${CMAKE_CURRENT_BINARY_DIR}")

upanel_gtest(report_unit_test unit 60 upanel::report report_unit_test.cpp)
target_link_libraries(report_unit_test PRIVATE upanel_report_fixtures nlohmann_json::nlohmann_json)
target_compile_definitions(report_unit_test PRIVATE ${_report_test_definitions})

upanel_gtest(report_golden_test golden 120 upanel::report report_golden_test.cpp)
target_link_libraries(report_golden_test PRIVATE upanel_report_fixtures)
target_compile_definitions(report_golden_test PRIVATE ${_report_test_definitions})

# Chromium (Debian package `chromium`) opens the reports from file://; the test fails, naming
# the package, when it is missing. Real runs (solver) rendered to frames and H.264 (render).
if(EXISTS /usr/bin/chromium)
  set(_upanel_chromium_default /usr/bin/chromium)
else()
  set(_upanel_chromium_default chromium)
endif()
set(UPANEL_CHROMIUM ${_upanel_chromium_default} CACHE FILEPATH "Chromium for the report browser test (Debian: chromium)")
upanel_gtest(report_browser_test golden 300 upanel::report report_browser_test.cpp browser.cpp)
target_link_libraries(report_browser_test PRIVATE upanel_report_fixtures upanel::case_file upanel::render
                                                  nlohmann_json::nlohmann_json)
target_compile_definitions(report_browser_test PRIVATE ${_report_test_definitions} UPANEL_CHROMIUM="${UPANEL_CHROMIUM}")
