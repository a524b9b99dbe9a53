// MeshBuilder::finish (obj_mesh_builder.h).
#include "scene/obj_mesh_builder.h"

#include <glm/geometric.hpp>

#include "scene/vector_math.h"

namespace phong::obj_detail {

void MeshBuilder::finish() {
  Mesh& mesh = mesh_;
  if (mesh.normals.empty()) return;
  std::vector<bool> replace(mesh.normals.size(), false);
  bool any = false;
  for (std::size_t k = 0; k < mesh.normals.size(); ++k) {
    if (auto u = unit(mesh.normals[k])) {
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
  for (std::size_t k = 0; k < mesh.normals.size(); ++k) {
    if (replace[k]) mesh.normals[k] = unit(mesh.normals[k]).value_or(Vec3{0, 0, 1});
  }
}

}  // namespace phong::obj_detail
