#!/usr/bin/env bash
# Fuzzes the scene loader and the OBJ loader for MINUTES minutes each (default 5), one core,
# niced, from a seed corpus of every bundled, valid and invalid scene and OBJ file of the
# project. Crashes, leaks, timeouts and out-of-memory inputs land in build-fuzz/artifacts/;
# the growing corpora in build-fuzz/corpus/. Usage, from the repository root:
#   fuzz/run.sh [MINUTES] [scene|obj|both]
set -euo pipefail
cd "$(dirname "$0")/.."
minutes=${1:-5}
which=${2:-both}
build=build-fuzz
if [[ ! -x $build/fuzz/scene_loader_fuzzer || ! -x $build/fuzz/obj_loader_fuzzer ]]; then
  CC=clang CXX=clang++ cmake -S . -B $build -DPHONG_BUILD_FUZZERS=ON -DPHONG_BUILD_TESTS=OFF \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
fi
cmake --build $build -j2 --target scene_loader_fuzzer obj_loader_fuzzer >/dev/null

mkdir -p $build/corpus/scene $build/corpus/obj $build/artifacts $build/logs
cp -n scenes/*.json scenes/validation/*.json tests/scene/data/*.json tests/scene/invalid/*.json \
   tests/scene/regression/*.json $build/corpus/scene/ 2>/dev/null || true
find scenes tests/scene -name '*.obj' -size -64k -exec cp -n {} $build/corpus/obj/ \; 2>/dev/null || true
cp -n tests/scene/regression/*.obj $build/corpus/obj/ 2>/dev/null || true

run() {  # target corpus dict
  local log=$build/logs/$1-$(date +%Y%m%d-%H%M%S).log
  echo "fuzzing $1 for $minutes min, log $log"
  # Fork mode with -ignore_*: a crash is saved and fuzzing goes on until the time is up.
  nice -n 10 $build/fuzz/$1 $build/corpus/$2 -dict=fuzz/$3 -fork=1 -ignore_crashes=1 \
    -ignore_timeouts=1 -ignore_ooms=1 -timeout=10 -rss_limit_mb=2048 -max_len=16384 \
    -max_total_time=$((minutes * 60)) -artifact_prefix=$build/artifacts/$1- -print_final_stats=1 \
    >"$log" 2>&1 || true
  grep -E '^#[0-9]+: cov' "$log" | tail -1 || true
  ls $build/artifacts/ | grep "^$1-" || echo "no crashes"
}
[[ $which == scene || $which == both ]] && run scene_loader_fuzzer scene scene.dict
[[ $which == obj || $which == both ]] && run obj_loader_fuzzer obj obj.dict
exit 0
