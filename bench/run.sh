#!/bin/sh
# Builds phong (and the optional Embree and micro-benchmarks) in build-perf/ and prints the
# phong vs POV-Ray 3.7 vs Embree table (bench/run.py; docs/benchmarks.md explains it).
#   bench/run.sh [--runs N] [--only SCENE...] [--no-pov] [--json OUT.json]
set -e
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${PHONG_BENCH_BUILD:-$root/build-perf}"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" -j2 --target phong trace_bench >/dev/null
if grep -q '^PHONG_HAVE_EMBREE:INTERNAL=1' "$build/CMakeCache.txt" 2>/dev/null; then
  cmake --build "$build" -j2 --target embree_bench >/dev/null
fi
exec python3 "$root/bench/run.py" --build "$build" "$@"
