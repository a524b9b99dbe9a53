#include "renderer/kinds/common.h"

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

namespace phong {

bool is_similarity(const glm::dmat3& a, double& s) {
  const glm::dmat3 g = glm::transpose(a) * a;
  const double s2 = g[0][0];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (std::abs(g[i][j] - (i == j ? s2 : 0.0)) > 1e-14 * s2) return false;
  s = std::sqrt(s2);
  return true;
}

bool is_diagonal(const glm::dmat3& a) {
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (i != j && a[i][j] != 0) return false;
  return true;
}

Ray to_object(const Mat4& world_to_object, const Ray& ray, double& scale) {
  Ray r;
  r.origin = Vec3(world_to_object * glm::dvec4(ray.origin, 1.0));
  const Vec3 d = Vec3(world_to_object * glm::dvec4(ray.direction, 0.0));
  const double len = glm::length(d);
  r.direction = d / len;
  scale = 1.0 / len;
  return r;
}

Aabb transformed_bounds(const Mat4& to_world, const Vec3& lo, const Vec3& hi) {
  Aabb b;
  for (int i = 0; i < 8; ++i) {
    const Vec3 corner((i & 1) ? hi.x : lo.x, (i & 2) ? hi.y : lo.y, (i & 4) ? hi.z : lo.z);
    b.grow(Vec3(to_world * glm::dvec4(corner, 1.0)));
  }
  return b;
}

}  // namespace phong
