// What every mesh the loaders accept must be, for the fuzzers (obj_loader_fuzzer,
// mesh_file_fuzzer): one normal per position or none, finite positions and normals, indices in
// range. Traps (a libFuzzer crash) on the first violation.
#pragma once

#include <cmath>
#include <cstddef>

#include "scene/scene.h"

namespace phong::fuzz {

inline void check_mesh(const Mesh& mesh) {
  const auto count = static_cast<long long>(mesh.positions.size());
  if (!mesh.normals.empty() && mesh.normals.size() != mesh.positions.size()) __builtin_trap();
  for (const Vec3& p : mesh.positions)
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) __builtin_trap();
  for (const Vec3& n : mesh.normals)
    if (!std::isfinite(n.x) || !std::isfinite(n.y) || !std::isfinite(n.z)) __builtin_trap();
  for (const auto& t : mesh.indices)
    for (int k = 0; k < 3; ++k)
      if (t[k] < 0 || t[k] >= count) __builtin_trap();
}

}  // namespace phong::fuzz
