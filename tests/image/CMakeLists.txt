add_executable(image_tests image_io_test.cpp image_stream_test.cpp)
target_link_libraries(image_tests PRIVATE phong_image GTest::gtest_main phong_warnings)
gtest_discover_tests(image_tests PROPERTIES LABELS unit)
