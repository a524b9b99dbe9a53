# The `phong` executable: command-line parsing, diagnostics output and exit codes only.
add_executable(phong main.cpp render_jobs.cpp explain.cpp compare.cpp import.cpp warnings.cpp)
# phong_image_deferred, not phong_image: OpenImageIO is loaded from libphong-oiio.so (built
# beside this executable) on a thread while the scene is parsed and traced (image/image_library.h).
target_link_libraries(phong PRIVATE phong_scene phong_renderer phong_povexport phong_validation
  phong_image_deferred phong_lint CLI11::CLI11 phong_warnings)
