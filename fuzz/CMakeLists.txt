# libFuzzer targets for the loaders (docs/robustness.md, "Fuzzing"). Clang only: configure a
# separate build with
#   CC=clang CXX=clang++ cmake -S . -B build-fuzz -DPHONG_BUILD_FUZZERS=ON -DPHONG_BUILD_TESTS=OFF
#   cmake --build build-fuzz -j2 --target scene_loader_fuzzer obj_loader_fuzzer mesh_file_fuzzer
# The loader sources are compiled again here, instrumented for coverage (-fsanitize=fuzzer-no-link)
# and checked by AddressSanitizer and UndefinedBehaviorSanitizer, so that the project's own
# libraries stay uninstrumented.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "PHONG_BUILD_FUZZERS needs clang (libFuzzer): CXX=clang++ cmake ...")
endif()

set(PHONG_FUZZ_FLAGS -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
    -fno-omit-frame-pointer -g -O1)

# The same sources as phong_scene (scene/CMakeLists.txt), so that a file split off there is
# fuzzed too without being listed here again.
get_target_property(phong_scene_sources phong_scene SOURCES)
list(TRANSFORM phong_scene_sources PREPEND ${PROJECT_SOURCE_DIR}/scene/)
add_library(phong_scene_fuzz STATIC ${phong_scene_sources})
target_include_directories(phong_scene_fuzz PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_features(phong_scene_fuzz PUBLIC cxx_std_20)
target_compile_options(phong_scene_fuzz PUBLIC ${PHONG_FUZZ_FLAGS})
target_link_libraries(phong_scene_fuzz
  PUBLIC glm::glm
  PRIVATE nlohmann_json::nlohmann_json tinyobjloader::tinyobjloader_double assimp::assimp)
# As in scene/CMakeLists.txt: tinygltf header-only, without image decoding. assimp itself is
# Debian's uninstrumented library: the fuzzer finds faults in phong's code around it (and heap
# misuse anywhere, through ASan's allocator), not inside assimp.
target_compile_definitions(phong_scene_fuzz PRIVATE
  TINYGLTF_NO_STB_IMAGE TINYGLTF_NO_STB_IMAGE_WRITE TINYGLTF_NO_EXTERNAL_IMAGE)

foreach(target scene_loader_fuzzer obj_loader_fuzzer mesh_file_fuzzer)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE phong_scene_fuzz)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
target_compile_definitions(scene_loader_fuzzer PRIVATE
  PHONG_FUZZ_SCENE_DIR="${PROJECT_SOURCE_DIR}/tests/scene/invalid")
