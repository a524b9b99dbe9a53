# Scene loader tests: the invalid-scene catalogue (one file per error, exact expected text), the
# example scene, the OBJ loader (and its fast parser against its general one), the fuzzing
# regression inputs (regression/), the JSON Schema against the loader's tables, the JSON
# Schema check of every bundled scene, and phong import.
if(NOT TARGET GTest::gtest_main)
  find_package(GTest CONFIG REQUIRED)
endif()
include(GoogleTest)

add_executable(scene_tests
  diagnostics_test.cpp
  file_io_test.cpp
  loader_test.cpp
  invalid_scenes_test.cpp
  mesh_file_test.cpp
  obj_loader_test.cpp
  obj_fast_parser_test.cpp
  regression_test.cpp
  schema_rows_test.cpp
  text_test.cpp
)
# nlohmann-json only for schema_rows_test.cpp, which reads the JSON Schema.
target_link_libraries(scene_tests PRIVATE phong_scene GTest::gtest_main phong_warnings
  nlohmann_json::nlohmann_json)
target_compile_definitions(scene_tests PRIVATE
  PHONG_SCENE_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
  PHONG_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")
# Discovered when ctest runs, so that a new invalid/*.json needs no rebuild. Messages name files
# relative to this folder, so the tests run in it. The prefix lets `ctest -R scene` select them.
gtest_discover_tests(scene_tests
  TEST_PREFIX "scene."
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
  DISCOVERY_MODE PRE_TEST
  PROPERTIES LABELS unit)

# phong import (scene/gltf_import.h): its own executable, as it renders the imported scenes.
add_executable(gltf_import_tests gltf_import_test.cpp)
target_link_libraries(gltf_import_tests PRIVATE phong_scene phong_renderer GTest::gtest_main phong_warnings
  nlohmann_json::nlohmann_json)
gtest_discover_tests(gltf_import_tests
  TEST_PREFIX "scene."
  DISCOVERY_MODE PRE_TEST
  PROPERTIES LABELS unit)

# Not a test: rewrites invalid/*.expected from the loader's actual diagnostics after a deliberate
# message change (the test never does). Built on request only:
#   cmake --build build --target update_invalid_expected && build/tests/scene/update_invalid_expected
add_executable(update_invalid_expected EXCLUDE_FROM_ALL update_invalid_expected.cpp)
target_link_libraries(update_invalid_expected PRIVATE phong_scene phong_warnings)
target_compile_definitions(update_invalid_expected PRIVATE PHONG_SCENE_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}")

add_test(NAME scene_schema_validates_bundled_scenes
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/validate_schema.py
          --schema ${PROJECT_SOURCE_DIR}/scenes/phong-scene.schema.json
          --valid ${PROJECT_SOURCE_DIR}/scenes ${CMAKE_CURRENT_SOURCE_DIR}/data
          --invalid ${CMAKE_CURRENT_SOURCE_DIR}/invalid)
set_tests_properties(scene_schema_validates_bundled_scenes PROPERTIES LABELS unit)
