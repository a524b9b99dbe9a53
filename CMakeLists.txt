# phong: an exact Phong ray caster, a JSON scene compiler and a POV-Ray validation harness.
# The folders below are the architecture (see README.md): scene description and its loader,
# the renderer, image I/O, the POV-Ray exporter, the validation harness and the command line.
cmake_minimum_required(VERSION 3.25)
project(phong VERSION 0.1.0 LANGUAGES CXX)

option(PHONG_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(PHONG_BUILD_TESTS "Build the GoogleTest suite" ON)
find_package(benchmark CONFIG QUIET)
option(PHONG_BUILD_BENCH "Build the benchmarks in bench/ (never part of ctest)" ${benchmark_FOUND})
option(PHONG_BUILD_FUZZERS "Build the libFuzzer targets in fuzz/ (clang only)" OFF)
# The Python module (python/, docs/python.md), on by default where pybind11 is installed (not
# with the sanitizers: an instrumented module does not load into an uninstrumented python3).
# setup.sh installs Debian's pybind11-dev, python3-numpy and python3-pytest, which only
# Debian's interpreter sees: it is preferred to another python3 earlier on PATH (pyenv, a
# virtualenv) when it has numpy, unless -DPython3_EXECUTABLE names one.
if(NOT DEFINED CACHE{Python3_EXECUTABLE} AND EXISTS /usr/bin/python3)
  execute_process(COMMAND /usr/bin/python3 -c "import numpy" RESULT_VARIABLE _phong_no_numpy OUTPUT_QUIET ERROR_QUIET)
  if(_phong_no_numpy EQUAL 0)
    set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "the Python interpreter of the phong module")
  endif()
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module QUIET)
if(Python3_FOUND)
  find_package(pybind11 2.6 CONFIG QUIET)
endif()
if(pybind11_FOUND AND NOT PHONG_SANITIZE)
  set(_phong_python_default ON)
else()
  set(_phong_python_default OFF)
endif()
option(PHONG_PYTHON "Build the Python module phong (python/; needs pybind11)" ${_phong_python_default})

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_EXTENSIONS OFF)

find_package(PkgConfig REQUIRED)
# OpenImageIO's own CMake package does not generate on Debian 12; pkg-config does.
pkg_check_modules(OpenImageIO REQUIRED IMPORTED_TARGET OpenImageIO)
find_package(nlohmann_json 3.11 CONFIG REQUIRED)
find_package(glm CONFIG REQUIRED)
find_package(tinyobjloader CONFIG REQUIRED)
find_package(assimp CONFIG REQUIRED)    # PLY, STL and OFF meshes (scene/mesh_file.h)
find_package(CLI11 CONFIG REQUIRED)
find_package(Threads REQUIRED)

# Install layout (cmake/package.cmake installs; image/ needs the module's folder now, as the
# executable finds the module relative to itself).
include(GNUInstallDirs)
set(PHONG_INSTALL_MODULEDIR lib/phong CACHE STRING
    "Folder (under the prefix) of the image module libphong-oiio.so, a private plugin of the executable")
# ---- Python package hook: the Python package (python/, when present) installs with
# install(... DESTINATION ${PHONG_INSTALL_PYTHONDIR}); `cmake --install` and the .deb then carry
# it. Debian's python3 finds /usr/lib/python3/dist-packages (the .deb's prefix is /usr).
set(PHONG_INSTALL_PYTHONDIR lib/python3/dist-packages CACHE STRING
    "Folder (under the prefix) where the phong Python package installs")

# Warnings and language level shared by every target of the project.
add_library(phong_warnings INTERFACE)
target_compile_features(phong_warnings INTERFACE cxx_std_20)
target_compile_options(phong_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Werror=switch)
# Never a fused multiply-add: the code compiled for AVX2 beside the SSE2 path (renderer/simd.h)
# must round as it does, and so must any build with -march flags.
# -Wno-psabi: GCC notes that SSE2 code passes 32-byte vectors (renderer/lanes.h) unlike AVX
# code; no call passes them (all code on lanes is inline), so the note never applies.
target_compile_options(phong_warnings INTERFACE -ffp-contract=off -Wno-psabi)
if(PHONG_SANITIZE)
  target_compile_options(phong_warnings INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                         -fno-sanitize-recover=undefined)
  target_link_options(phong_warnings INTERFACE -fsanitize=address,undefined)
endif()

add_subdirectory(scene)
add_subdirectory(renderer)
add_subdirectory(image)
add_subdirectory(povexport)
add_subdirectory(validation)
add_subdirectory(lint)
add_subdirectory(app)

if(PHONG_BUILD_BENCH)
  add_subdirectory(bench)
endif()

if(PHONG_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(PHONG_PYTHON)
  add_subdirectory(python)
endif()

if(PHONG_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()

# `cmake --install`, the man page, bash completion and CPack's .deb.
include(cmake/package.cmake)
