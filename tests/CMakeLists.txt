# GoogleTest suites, one folder per module, all run through ctest.
find_package(GTest CONFIG REQUIRED)
include(GoogleTest)
add_subdirectory(renderer)
add_subdirectory(image)
add_subdirectory(scene)
add_subdirectory(povexport)
add_subdirectory(validation)
add_subdirectory(stress)
