add_executable(app_tests image_writer_test.cpp)
target_link_libraries(app_tests PRIVATE phong_image_writer GTest::gtest_main phong_warnings)
gtest_discover_tests(app_tests PROPERTIES LABELS unit)
