#!/usr/bin/env bash
# Fuzzes the scene loader, the OBJ loader and the mesh-file readers (PLY, STL, OFF, glTF, glb)
# for MINUTES minutes each (default 5), one core, niced, from a seed corpus of every bundled,
# valid and invalid scene and mesh file of the project (and, for the mesh readers, the small
# PLY/STL/OFF/glTF files of Debian's assimp-testmodels when installed). Crashes, leaks, timeouts and out-of-memory inputs land in build-fuzz/artifacts/;
# the growing corpora in build-fuzz/corpus/. Usage, from the repository root:
#   fuzz/run.sh [MINUTES] [scene|obj|mesh|all]
set -euo pipefail
cd "$(dirname "$0")/.."
minutes=${1:-5}
which=${2:-all}
build=build-fuzz
if [[ ! -f $build/CMakeCache.txt ]]; then
  CC=clang CXX=clang++ cmake -S . -B $build -DPHONG_BUILD_FUZZERS=ON -DPHONG_BUILD_TESTS=OFF \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
fi
cmake --build $build -j2 --target scene_loader_fuzzer obj_loader_fuzzer mesh_file_fuzzer >/dev/null

mkdir -p $build/corpus/scene $build/corpus/obj $build/corpus/mesh $build/artifacts $build/logs
cp -n scenes/*.json scenes/validation/*.json tests/scene/data/*.json tests/scene/invalid/*.json \
   tests/scene/regression/*.json $build/corpus/scene/ 2>/dev/null || true
find scenes tests/scene -name '*.obj' -size -64k -exec cp -n {} $build/corpus/obj/ \; 2>/dev/null || true
cp -n tests/scene/regression/*.obj $build/corpus/obj/ 2>/dev/null || true
# mesh_file_fuzzer's inputs are one format byte (index into PLY, STL, OFF, glTF, glb) + the file.
seed_mesh() {  # file
  local ext=${1##*.} byte
  case ${ext,,} in ply) byte=0 ;; stl) byte=1 ;; off) byte=2 ;; gltf) byte=3 ;; glb) byte=4 ;; *) return ;; esac
  local out=$build/corpus/mesh/seed-$(printf %s "$1" | md5sum | cut -c1-8)-$(basename "$1")
  [[ -e $out ]] || { printf "\\x0$byte"; cat "$1"; } >"$out"
}
while IFS= read -r f; do seed_mesh "$f"; done < <(
  find tests/scene scenes /usr/share/assimp/models/PLY /usr/share/assimp/models/STL \
    /usr/share/assimp/models/OFF /usr/share/assimp/models/glTF2 -type f -size -64k \
    \( -iname '*.ply' -o -iname '*.stl' -o -iname '*.off' -o -iname '*.gltf' -o -iname '*.glb' \) 2>/dev/null)

run() {  # target corpus dict
  local log=$build/logs/$1-$(date +%Y%m%d-%H%M%S).log
  echo "fuzzing $1 for $minutes min, log $log"
  # Fork mode with -ignore_*: a crash is saved and fuzzing goes on until the time is up.
  LSAN_OPTIONS=suppressions=$PWD/fuzz/lsan.supp nice -n 10 $build/fuzz/$1 $build/corpus/$2 -dict=fuzz/$3 -fork=1 -ignore_crashes=1 \
    -ignore_timeouts=1 -ignore_ooms=1 -timeout=10 -rss_limit_mb=2048 -max_len=16384 \
    -max_total_time=$((minutes * 60)) -artifact_prefix=$build/artifacts/$1- -print_final_stats=1 \
    >"$log" 2>&1 || true
  grep -E '^#[0-9]+: cov' "$log" | tail -1 || true
  ls $build/artifacts/ | grep "^$1-" || echo "no crashes"
}
[[ $which == scene || $which == all ]] && run scene_loader_fuzzer scene scene.dict
[[ $which == obj || $which == all ]] && run obj_loader_fuzzer obj obj.dict
[[ $which == mesh || $which == all ]] && run mesh_file_fuzzer mesh mesh.dict
exit 0
