# `cmake --install` and `cpack -G DEB` end to end (label `install`, run by .ci/run's full ctest
# run): a moved install prefix and an unpacked .deb still render; the package holds what it should.
foreach(case relocated_prefix_renders deb_package_contents)
  add_test(NAME install.${case}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${case}
                   ${CMAKE_COMMAND} ${CMAKE_CPACK_COMMAND} $<TARGET_FILE:phong>)
  # Both install from the one build folder (cmake --install writes its install_manifest.txt there).
  set_tests_properties(install.${case} PROPERTIES LABELS install SKIP_RETURN_CODE 77 RESOURCE_LOCK phong_install)
endforeach()
