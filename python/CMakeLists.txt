# The Python package `phong` (docs/python.md): the C++ extension phong._phong
# (phong_module.cpp, pybind11) and the pure-Python package around it (phong/__init__.py).
# In the build tree the package is <build>/python/phong: PYTHONPATH=<build>/python imports it.
# Installed, it is <prefix>/${PHONG_INSTALL_PYTHONDIR}/phong: PYTHONPATH=<prefix>/lib/python3/dist-packages.
pybind11_add_module(phong_python phong_module.cpp)
set_target_properties(phong_python PROPERTIES
  OUTPUT_NAME _phong
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/phong)
# Only PyInit__phong is exported: the static libraries' symbols stay inside the module.
target_link_libraries(phong_python PRIVATE phong_scene phong_renderer phong_image phong_validation phong_lint
  phong_warnings -Wl,--exclude-libs,ALL)
# A shared object holds these static libraries: their code must be position-independent
# (phong_scene and phong_image already are, for the OpenImageIO module). Nothing interposes
# their symbols (the module hides them), so -fno-semantic-interposition keeps GCC inlining and
# binding calls within them as it does in the executable's position-dependent build.
set_target_properties(phong_renderer phong_povexport phong_validation phong_lint PROPERTIES
  POSITION_INDEPENDENT_CODE ON)
foreach(library phong_renderer phong_povexport phong_validation phong_lint)
  target_compile_options(${library} PRIVATE $<$<CXX_COMPILER_ID:GNU>:-fno-semantic-interposition>)
endforeach()
configure_file(phong/__init__.py ${CMAKE_CURRENT_BINARY_DIR}/phong/__init__.py COPYONLY)

# Debian's layout for modules of every Python 3 (what python3-* packages use).
install(TARGETS phong_python LIBRARY DESTINATION ${PHONG_INSTALL_PYTHONDIR}/phong)
install(FILES phong/__init__.py DESTINATION ${PHONG_INSTALL_PYTHONDIR}/phong)

if(PHONG_BUILD_TESTS)
  # pytest, one ctest test per file; label `python` (the main CI runs every test of build/).
  # The tests read the bundled scenes from the source tree; docs_example_test runs the example
  # of docs/python.md as the user would.
  foreach(test_file render_test load_test layers_test threads_test write_read_test compare_validate_test
          warnings_test docs_example_test)
    add_test(NAME python.${test_file}
      COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests/${test_file}.py)
    set_tests_properties(python.${test_file} PROPERTIES LABELS python
      ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};PHONG_SOURCE_DIR=${PROJECT_SOURCE_DIR};PHONG_EXECUTABLE=$<TARGET_FILE:phong>;PYTHONDONTWRITEBYTECODE=1")
  endforeach()
endif()
