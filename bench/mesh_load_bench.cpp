// Load time and peak memory of one mesh file through load_mesh_file (scene/mesh_file.h), in a
// process of its own so that the peak is the load's: docs/benchmarks.md, "Mesh formats".
// Usage: mesh_load_bench FILE [REPEATS]  → "FILE: T triangles, V vertices, best S s, peak R MiB"
#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "scene/mesh_file.h"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: mesh_load_bench FILE [REPEATS]\n");
    return 2;
  }
  const std::filesystem::path path = argv[1];
  const int repeats = argc > 2 ? std::atoi(argv[2]) : 3;
  const auto format = phong::mesh_format_of(path);
  if (!format) return std::fprintf(stderr, "%s: unknown extension\n", argv[1]), 2;
  double best = 1e30;
  std::size_t triangles = 0, vertices = 0;
  for (int k = 0; k < repeats; ++k) {
    const auto start = std::chrono::steady_clock::now();
    const phong::MeshLoadResult r = phong::load_mesh_file(path, *format);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (!r.ok()) return std::fprintf(stderr, "%s", phong::format(r.errors).c_str()), 1;
    best = s < best ? s : best;
    triangles = r.mesh.indices.size();
    vertices = r.mesh.positions.size();
  }
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  std::printf("%s: %zu triangles, %zu vertices, best %.3f s of %d, peak %.0f MiB\n", argv[1], triangles, vertices,
              best, repeats, static_cast<double>(usage.ru_maxrss) / 1024.0);
  return 0;
}
