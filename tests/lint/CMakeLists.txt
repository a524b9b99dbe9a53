# The scene warnings (lint/scene_warnings.h): each warning, its absence where the mistake is
# not made, its claims checked by rendering, and the bundled scenes (label unit).
add_executable(lint_tests scene_warnings_test.cpp)
target_link_libraries(lint_tests PRIVATE phong_lint phong_renderer phong_scene GTest::gtest_main phong_warnings)
target_include_directories(lint_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_definitions(lint_tests PRIVATE PHONG_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")
gtest_discover_tests(lint_tests PROPERTIES LABELS unit)
