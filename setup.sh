#!/usr/bin/env bash
# Installs what phong needs on Debian 12 (as root, or with sudo) and builds it in build/.
# Usage: ./setup.sh            (Release build; PHONG_BUILD_DIR and extra cmake args may be set)
set -euo pipefail
cd "$(dirname "$0")"

packages=(
  build-essential cmake pkg-config git
  libopenimageio-dev openimageio-tools   # image I/O and comparison
  nlohmann-json3-dev                     # scene loader
  libtinyobjloader-dev                   # OBJ meshes
  libassimp-dev                          # PLY, STL and OFF meshes
  libtinygltf-dev                        # glTF 2.0 meshes (header only here)
  libglm-dev libcli11-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  povray                                 # the reference renderer for validation
  assimp-testmodels                      # real OBJ, PLY, STL, OFF and glTF models for the mesh tests and validation scenes
  libcgal-demo                           # the Stanford bunny (validation scene 18)
  python3-jsonschema                     # the JSON Schema check of the bundled scenes
  pybind11-dev python3-numpy python3-pytest  # the Python module phong (python/) and its tests
  fonts-dejavu-core                      # the labels of the heatmap's legend (OIIO render_text)
  chromium                               # the check that the validation index.html shows every image
  help2man                               # the man page (build/phong.1, installed by cmake --install)
  slurm-wlm munge parallel               # the cluster recipes' tests: a private single-node Slurm cluster, GNU parallel
)
if ! dpkg -s "${packages[@]}" >/dev/null 2>&1; then
  sudo_cmd=""
  [ "$(id -u)" -eq 0 ] || sudo_cmd="sudo"
  $sudo_cmd apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq --no-install-recommends "${packages[@]}"
fi

# Real models that need a step before use: the bunny gets its vertex normals.
[ -f scenes/models/cgal-bunny.obj ] || python3 scenes/models/make_cgal_bunny.py >/dev/null

build_dir="${PHONG_BUILD_DIR:-build}"
cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
cmake --build "$build_dir" -j "$(nproc)"
