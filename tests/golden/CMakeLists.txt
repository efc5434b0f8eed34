# Render tests: GL-free unit tests (label unit) and OSMesa golden images, video and run-directory
# rendering (label golden). Included from tests/CMakeLists.txt (upanel_gtest is defined there).
# Baselines: tests/data/golden/*.png; rewrite them on purpose with UPANEL_UPDATE_GOLDEN=1.

# Programmatic snapshot fixtures (also compiled into bench_render).
add_library(upanel_render_fixtures STATIC fixtures.cpp)
target_include_directories(upanel_render_fixtures PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(upanel_render_fixtures PUBLIC upanel::snapshot PRIVATE upanel::warnings)

upanel_gtest(render_unit_test unit 60 upanel::render ${PROJECT_SOURCE_DIR}/tests/unit/render/render_unit_test.cpp
             ${PROJECT_SOURCE_DIR}/tests/unit/render/video_test.cpp
             ${PROJECT_SOURCE_DIR}/tests/unit/render/text_test.cpp)
target_link_libraries(render_unit_test PRIVATE upanel_render_fixtures)

upanel_gtest(render_golden_test golden 120 upanel::render render_golden_test.cpp)
target_link_libraries(render_golden_test PRIVATE upanel_render_fixtures)
