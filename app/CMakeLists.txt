# The `phong` executable: command-line parsing, diagnostics output and exit codes only.
# build_info.cpp (version, git revision, OpenImageIO's version at build time) is generated at
# every build by cmake/git_revision.cmake, and rewritten only when a value changes.
find_package(Git QUIET)
set(PHONG_BUILD_INFO ${CMAKE_CURRENT_BINARY_DIR}/build_info.cpp)
add_custom_target(phong_build_info
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${PHONG_BUILD_INFO}
          -DVERSION=${PROJECT_VERSION} -DOIIO_VERSION=${OpenImageIO_VERSION} -DGIT=${GIT_EXECUTABLE}
          -P ${PROJECT_SOURCE_DIR}/cmake/git_revision.cmake
  BYPRODUCTS ${PHONG_BUILD_INFO}
  COMMENT "" VERBATIM)

# The batch's write-behind thread (image_writer.h), a library of its own for tests/app.
add_library(phong_image_writer STATIC image_writer.cpp)
target_link_libraries(phong_image_writer PUBLIC phong_renderer CLI11::CLI11 Threads::Threads PRIVATE phong_warnings)
target_include_directories(phong_image_writer PUBLIC ${PROJECT_SOURCE_DIR})

add_executable(phong main.cpp render_jobs.cpp explain.cpp compare.cpp import.cpp interrupts.cpp merge.cpp progress.cpp warnings.cpp cli.cpp json_text.cpp render_io.cpp version.cpp
  ${PHONG_BUILD_INFO})
add_dependencies(phong phong_build_info)
# phong_image_deferred, not phong_image: OpenImageIO is loaded from libphong-oiio.so (built
# beside this executable) on a thread while the scene is parsed and traced (image/image_library.h).
target_link_libraries(phong PRIVATE phong_scene phong_renderer phong_povexport phong_validation
  phong_image_deferred phong_lint phong_image_writer CLI11::CLI11 phong_warnings)
