// smooth_normals and repair_normals (mesh_normals.h).
#include "scene/mesh_normals.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <unordered_map>
#include <vector>

#include <glm/geometric.hpp>

#include "scene/vector_math.h"

namespace phong {
namespace {

// The vertices grouped by position: group[v] is the index of the first vertex with v's
// coordinates (-0 and +0 alike).
std::vector<int> position_groups(const std::vector<Vec3>& positions) {
  struct Key {
    std::uint64_t x, y, z;
    bool operator==(const Key&) const = default;
  };
  struct Hash {
    std::size_t operator()(const Key& k) const {
      std::uint64_t h = k.x * 0x9E3779B97F4A7C15ull;
      h ^= k.y + 0x9E3779B97F4A7C15ull + (h << 6) + (h >> 2);
      h ^= k.z + 0x9E3779B97F4A7C15ull + (h << 6) + (h >> 2);
      return static_cast<std::size_t>(h);
    }
  };
  auto bits = [](double d) {
    if (d == 0) d = 0;  // -0 → +0
    std::uint64_t b;
    std::memcpy(&b, &d, sizeof b);
    return b;
  };
  std::unordered_map<Key, int, Hash> first;
  first.reserve(positions.size());
  std::vector<int> group(positions.size());
  for (std::size_t v = 0; v < positions.size(); ++v) {
    const Vec3& p = positions[v];
    group[v] = first.try_emplace(Key{bits(p.x), bits(p.y), bits(p.z)}, static_cast<int>(v))
                   .first->second;
  }
  return group;
}

}  // namespace

void smooth_normals(Mesh& mesh) {
  const std::vector<int> group = position_groups(mesh.positions);
  std::vector<Vec3> sum(mesh.positions.size(), Vec3{0, 0, 0});
  std::vector<Vec3> fallback(mesh.positions.size(), Vec3{0, 0, 0});
  for (const glm::ivec3& t : mesh.indices) {
    const Vec3 p[3] = {mesh.positions[static_cast<std::size_t>(t.x)],
                       mesh.positions[static_cast<std::size_t>(t.y)],
                       mesh.positions[static_cast<std::size_t>(t.z)]};
    const std::optional<Vec3> n = unit(glm::cross(p[1] - p[0], p[2] - p[0]));
    if (!n) continue;
    for (int c = 0; c < 3; ++c) {
      const Vec3 e1 = p[(c + 1) % 3] - p[c];
      const Vec3 e2 = p[(c + 2) % 3] - p[c];
      const double angle = std::atan2(glm::length(glm::cross(e1, e2)), glm::dot(e1, e2));
      const auto v = static_cast<std::size_t>(t[c]);
      const auto g = static_cast<std::size_t>(group[v]);
      sum[g] += angle * *n;
      if (fallback[v] == Vec3{0, 0, 0}) fallback[v] = *n;
    }
  }
  mesh.normals.resize(mesh.positions.size());
  for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
    const std::optional<Vec3> n = unit(sum[static_cast<std::size_t>(group[v])]);
    mesh.normals[v] = n ? *n : (fallback[v] == Vec3{0, 0, 0} ? Vec3{0, 0, 1} : fallback[v]);
  }
}

void repair_normals(Mesh& mesh) {
  if (mesh.normals.empty()) return;
  std::vector<bool> replace(mesh.normals.size(), false);
  bool any = false;
  for (std::size_t k = 0; k < mesh.normals.size(); ++k) {
    const Vec3& n = mesh.normals[k];
    std::optional<Vec3> u;
    if (std::isfinite(n.x) && std::isfinite(n.y) && std::isfinite(n.z)) u = unit(n);
    if (u) {
      mesh.normals[k] = *u;
    } else {
      replace[k] = any = true;
      mesh.normals[k] = Vec3{0, 0, 0};
    }
  }
  if (!any) return;
  for (const glm::ivec3& t : mesh.indices) {
    const Vec3& a = mesh.positions[static_cast<std::size_t>(t.x)];
    const Vec3 area_normal = glm::cross(mesh.positions[static_cast<std::size_t>(t.y)] - a,
                                        mesh.positions[static_cast<std::size_t>(t.z)] - a);
    for (int c = 0; c < 3; ++c) {
      const auto v = static_cast<std::size_t>(t[c]);
      if (replace[v]) mesh.normals[v] += area_normal;
    }
  }
  for (std::size_t k = 0; k < mesh.normals.size(); ++k)
    if (replace[k]) mesh.normals[k] = unit(mesh.normals[k]).value_or(Vec3{0, 0, 1});
}

}  // namespace phong
