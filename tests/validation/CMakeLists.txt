# The harness's own tests, and the validation suite: every scene of scenes/validation/ through
# phong and the real POV-Ray, one ctest per scene (label "validation"), into one report folder.
add_executable(validation_tests harness_test.cpp compare_test.cpp)
target_link_libraries(validation_tests PRIVATE phong_validation phong_image GTest::gtest_main phong_warnings)
target_compile_definitions(validation_tests PRIVATE PHONG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(validation_tests PROPERTIES LABELS validation)

# The pixel classes on scenes built at each band's edge: no POV-Ray needed (label unit).
add_executable(pixel_classes_tests pixel_classes_test.cpp)
target_link_libraries(pixel_classes_tests PRIVATE phong_validation phong_renderer phong_scene GTest::gtest_main
                                                  phong_warnings)
target_include_directories(pixel_classes_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests)
gtest_discover_tests(pixel_classes_tests PROPERTIES LABELS unit)

# diagnose() on images from deliberately wrong renderers written in the test (label unit).
add_executable(diagnose_tests diagnose_test.cpp)
target_link_libraries(diagnose_tests PRIVATE phong_validation phong_renderer phong_scene GTest::gtest_main phong_warnings)
target_include_directories(diagnose_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests)
gtest_discover_tests(diagnose_tests PROPERTIES LABELS unit)

# phong compare's core (compare_image.h): phong's own images in each format compared back, one
# pixel changed inside or on an edge, encodings, sizes and unreadable files; no POV-Ray (unit).
add_executable(compare_image_tests compare_image_test.cpp)
target_link_libraries(compare_image_tests PRIVATE phong_validation phong_image phong_renderer phong_scene
                      nlohmann_json::nlohmann_json GTest::gtest_main phong_warnings)
gtest_discover_tests(compare_image_tests PROPERTIES LABELS unit)

file(GLOB validation_scenes CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/scenes/validation/*.json)
foreach(scene ${validation_scenes})
  get_filename_component(name ${scene} NAME_WE)
  add_test(NAME validation.${name}
           COMMAND phong validate ${scene} --report ${CMAKE_BINARY_DIR}/validation-report --threads 1)
  set_tests_properties(validation.${name} PROPERTIES LABELS validation PASS_REGULAR_EXPRESSION "1 passed, 0 failed")
endforeach()
# The bundled showcase (a smooth torus that shadows itself near its terminator) and the scene
# that shows the cylinder, cone and disc are validated too.
foreach(bundled showcase 08-cylinder-cone-disc)
  add_test(NAME validation.${bundled}
           COMMAND phong validate ${PROJECT_SOURCE_DIR}/scenes/${bundled}.json --report ${CMAKE_BINARY_DIR}/validation-report
                   --threads 1)
  set_tests_properties(validation.${bundled} PROPERTIES LABELS validation PASS_REGULAR_EXPRESSION "1 passed, 0 failed")
endforeach()

# The reports people read (report.md, index.md, index.html) and report.json, and the heatmap's
# legend, on a synthetic report folder written without POV-Ray (report_fixture.h); then that
# folder's index.html opened in headless Chromium: every image loads, every link resolves
# inside the folder, and the check fails once an image is deleted (html_check.py).
add_executable(report_tests report_test.cpp)
target_link_libraries(report_tests PRIVATE phong_validation phong_image nlohmann_json::nlohmann_json GTest::gtest_main
                      phong_warnings)
gtest_discover_tests(report_tests TEST_PREFIX "report." PROPERTIES LABELS unit)
add_executable(report_fixture report_fixture_main.cpp)
target_link_libraries(report_fixture PRIVATE phong_validation phong_image phong_warnings)
add_test(NAME report.index_html_in_chromium
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/html_check.py $<TARGET_FILE:report_fixture>
                 ${CMAKE_CURRENT_BINARY_DIR}/report-html-check)
set_tests_properties(report.index_html_in_chromium PROPERTIES LABELS unit SKIP_RETURN_CODE 77 TIMEOUT 180)

# Randomized cross-validation (validation/random_scene.py, docs/random-scenes.md): fixed seeds,
# each generated into the build tree and validated into the same report folder. Together they
# hold every feature token of `random_scene.py --coverage` at least twice (printed by the test:
# `random_scene.py --seed N --features`):
#   2    48x36, 1 sample, perspective; sphere, smooth mesh (rotate), triangle (translate, rotate,
#        non-uniform scale), flat mesh; directional + pov_fade light, both shadowed; ks 0 and > 0;
#        tinted ambient, coloured background
#   7    80x60, 1 sample, perspective; plane, triangles, flat mesh (translate); directional
#        (no shadows), none (shadows), windowed (no shadows): shadows mixed; ks 0 and > 0;
#        tinted ambient, coloured background
#   45   80x60, 2 samples, perspective; plane, triangles (rotate, matrix, non-uniform scale),
#        smooth mesh (uniform scale, rotate), sphere; none + inverse_square (shadows), directional
#        (no shadows); ks > 0 with n = 0 and n ≥ 200; zero ambient, coloured background
#   93   96x72, 3 samples, perspective; planes (one rotated), flat mesh (non-uniform scale,
#        rotate), triangles, box (uniform scale, rotate), smooth mesh; directional, windowed,
#        none, all shadowed; ks 0, ks > 0, n = 0; tinted ambient, coloured background
#   155  80x60, 2 samples, orthographic; plane, sphere (matrix, rotate), box (non-uniform scale),
#        flat meshes (uniform and non-uniform scale, matrix), triangle (matrix); windowed (shadows)
#        + pov_fade (no shadows); ks 0, ks > 0, n ≥ 200; zero ambient
#   161  64x48, 3 samples, orthographic; plane (rotate), triangle (matrix), spheres (matrix,
#        rotate; non-uniform scale), box (non-uniform scale); inverse_square (shadows) + pov_fade
#        (no shadows); ks > 0, n ≥ 200; tinted ambient
# They pass with phong before and after the object-space mesh normals and the per-sample range
# (52a9599 and 1104970), with no pixel left to a tolerance class.
foreach(seed 2 7 45 93 155 161)
  add_test(NAME validation.random.seed${seed}
           COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/validation/random_scene.py --seed ${seed}
                   --out ${CMAKE_BINARY_DIR}/validation-random/random-seed${seed}.json
                   --validate $<TARGET_FILE:phong> --report ${CMAKE_BINARY_DIR}/validation-report)
  set_tests_properties(validation.random.seed${seed} PROPERTIES LABELS validation
                       PASS_REGULAR_EXPRESSION "1 passed, 0 failed")
endforeach()
