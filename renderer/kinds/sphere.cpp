#include "renderer/kinds/sphere.h"

namespace phong {

bool intersect(const EllipsoidPrim& e, const Ray& ray, double t_min, Hit& hit) {
  double scale;
  const Ray r = to_object(e.world_to_object, ray, scale);
  double t0, t1;
  if (!sphere_roots(r.origin, r.direction, e.center, e.radius, t0, t1)) return false;
  if (accept(t0 * scale, t_min, hit)) {
    hit.t = t0 * scale;
    return true;
  }
  if (accept(t1 * scale, t_min, hit)) {
    hit.t = t1 * scale;
    return true;
  }
  return false;
}

Vec3 normal_at(const SpherePrim& s, const Vec3& p) { return (p - s.center) / s.radius; }

Vec3 normal_at(const EllipsoidPrim& e, const Vec3& p) {
  const Vec3 q = Vec3(e.world_to_object * glm::dvec4(p, 1.0));
  return glm::normalize(e.normal_to_world * (q - e.center));
}

Aabb bounds_of(const SpherePrim& s) {
  Aabb b;
  b.grow(s.center - Vec3(s.radius));
  b.grow(s.center + Vec3(s.radius));
  return b;
}

}  // namespace phong
