#include "renderer/kinds/disc.h"

#include <glm/geometric.hpp>

namespace phong {

bool intersect(const DiscPrim& d, const Ray& ray, double t_min, Hit& hit) {
  const Vec3 o = d.frame.to_local * (ray.origin - d.frame.origin);
  const Vec3 dir = d.frame.to_local * ray.direction;
  if (dir.z == 0) return false;  // in the disc's plane, or parallel to it
  const double t = -o.z / dir.z;
  if (!accept(t, t_min, hit)) return false;
  const double x = o.x + t * dir.x, y = o.y + t * dir.y;
  const double r2 = x * x + y * y;
  if (r2 < d.hole_radius2 || r2 > d.radius2) return false;
  hit.t = t;
  hit.face = kLateral;
  return true;
}

DiscPrim compile_disc(const Disc& s, const Object& object, int id) {
  const Vec3 n = glm::normalize(s.normal);
  const RoundPlacement place = place_round(object.transform, s.center, n);
  DiscPrim d;
  d.material = object.material;
  d.object = id;
  d.frame = place.frame;
  d.radius2 = s.radius * s.radius;
  d.hole_radius2 = s.hole_radius * s.hole_radius;
  d.normal = place.axis_normal;
  d.bounds = padded(rim_bounds(place.base_world, place.U, place.V, s.radius));
  return d;
}

}  // namespace phong
