# Exporter tests: unit tests of the POV model, the SDL writer and the API, and end-to-end tests
# that render exported scenes with the real POV-Ray and combine them with oiiotool (found at run
# time; skipped if absent, a failure under CI=true).
add_executable(povexport_tests
  pov_model_test.cpp
  kinds_test.cpp
  kinds_render_test.cpp
  sdl_writer_test.cpp
  exporter_test.cpp
  povray_render_test.cpp
  standalone_export_test.cpp
  povray_runner.cpp
)
target_link_libraries(povexport_tests PRIVATE
  phong_povexport phong_validation phong_image phong_warnings GTest::gtest_main Threads::Threads)
gtest_discover_tests(povexport_tests TEST_PREFIX "povexport." PROPERTIES LABELS povexport)
