# Benchmarks, outside ctest: Google Benchmark micro-benchmarks (BVH build, traversal, shading
# paths against their generic baseline in the same run) and, if Embree 3 is installed, the
# Embree reference tracer bench/run.py compares the mesh scenes with.
find_package(embree 3 CONFIG QUIET)
if(embree_FOUND)
  add_executable(embree_bench embree_bench.cpp)
  target_link_libraries(embree_bench PRIVATE phong_renderer phong_scene embree Threads::Threads)
  set(PHONG_HAVE_EMBREE 1 CACHE INTERNAL "embree_bench is built")
else()
  set(PHONG_HAVE_EMBREE 0 CACHE INTERNAL "embree_bench is built")
endif()

if(benchmark_FOUND)
  add_executable(micro_bench micro_bench.cpp)
  target_link_libraries(micro_bench PRIVATE phong_renderer benchmark::benchmark phong_warnings)
endif()

# phong's own trace of a scene, in-process and without image writing (bench/run.py).
add_executable(trace_bench trace_bench.cpp)
target_link_libraries(trace_bench PRIVATE phong_renderer phong_scene phong_warnings)

# Load time and peak memory of one mesh file (docs/benchmarks.md, "Mesh formats").
add_executable(mesh_load_bench mesh_load_bench.cpp)
target_link_libraries(mesh_load_bench PRIVATE phong_scene phong_warnings)
