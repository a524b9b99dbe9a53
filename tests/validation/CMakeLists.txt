# The harness's own tests, and the validation suite: every scene of scenes/validation/ through
# phong and the real POV-Ray, one ctest per scene (label "validation"), into one report folder.
add_executable(validation_tests harness_test.cpp compare_test.cpp)
target_link_libraries(validation_tests PRIVATE phong_validation phong_image GTest::gtest_main phong_warnings)
target_compile_definitions(validation_tests PRIVATE PHONG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(validation_tests PROPERTIES LABELS validation)

file(GLOB validation_scenes CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/scenes/validation/*.json)
foreach(scene ${validation_scenes})
  get_filename_component(name ${scene} NAME_WE)
  add_test(NAME validation.${name}
           COMMAND phong validate ${scene} --report ${CMAKE_BINARY_DIR}/validation-report --threads 1)
  set_tests_properties(validation.${name} PROPERTIES LABELS validation PASS_REGULAR_EXPRESSION "1 passed, 0 failed")
endforeach()
