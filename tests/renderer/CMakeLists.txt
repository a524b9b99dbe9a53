add_executable(renderer_tests
  intersection_test.cpp
  lanes_test.cpp
  shade_lanes_test.cpp
  shading_test.cpp
  render_test.cpp
  bvh_test.cpp
  light_buffer_test.cpp
  mesh_test.cpp
  mesh_normal_test.cpp
  specialisation_test.cpp
  round_kinds_test.cpp
  large_buffer_test.cpp
  explain_test.cpp
  loader_lock_test.cpp
)
target_link_libraries(renderer_tests PRIVATE phong_renderer phong_scene GTest::gtest_main phong_warnings
  ${CMAKE_DL_LIBS} Threads::Threads)
# The module whose initialiser holds the loader lock for loader_lock_test.cpp.
add_library(loader_lock_module MODULE loader_lock_module.cpp)
add_dependencies(renderer_tests loader_lock_module)
target_compile_definitions(renderer_tests PRIVATE PHONG_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes"
  PHONG_LOADER_LOCK_MODULE="$<TARGET_FILE:loader_lock_module>")
gtest_discover_tests(renderer_tests PROPERTIES LABELS unit)
