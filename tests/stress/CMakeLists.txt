# The stress suite (docs/robustness.md): numerical robustness of the renderer and the loaders
# against closed forms in long double. Its own label, so `ctest -L stress` runs it alone; the
# README's test command runs it with everything else.
add_executable(stress_tests stress_test.cpp)
target_link_libraries(stress_tests PRIVATE phong_renderer phong_scene GTest::gtest_main phong_warnings)
gtest_discover_tests(stress_tests TEST_PREFIX "stress." DISCOVERY_TIMEOUT 60 PROPERTIES LABELS stress)
