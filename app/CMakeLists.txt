# The `phong` executable: command-line parsing, diagnostics output and exit codes only.
add_executable(phong main.cpp render_jobs.cpp)
target_link_libraries(phong PRIVATE phong_scene phong_renderer phong_image phong_povexport phong_validation
  CLI11::CLI11 phong_warnings)
