#include "renderer/kinds/cone.h"

#include <cmath>

#include <glm/geometric.hpp>

namespace phong {

bool intersect(const ConePrim& c, const Ray& ray, double t_min, Hit& hit) {
  const LocalRay r = local_ray(c.frame, ray, Vec3(0, 0, 0.5 * c.shape.height));
  double t0 = 0, t1 = 0;
  const bool roots = cone_roots(r, c.shape.base_radius, c.slope, t0, t1);
  return intersect_round(c.shape, r, roots, t0, t1, t_min, hit);
}

Vec3 outward(const ConePrim& c, const Vec3& point, const Hit& hit) {
  if (hit.face == kTopCap) return c.axis_normal;
  if (hit.face == kBaseCap) return -c.axis_normal;
  const Vec3 p = c.frame.to_local * (point - c.frame.origin);
  const double r = std::hypot(p.x, p.y);
  // At the apex: −slope·z points away from the cone (slope < 0: the apex is the top end).
  const Vec3 n = r > 0 ? Vec3(p.x / r, p.y / r, -c.slope) : Vec3(0, 0, -c.slope);
  return glm::normalize(c.frame.normal_to_world * n);
}

ConePrim compile_cone(const Cone& s, const Object& object, int id) {
  const double height = glm::length(s.cap - s.base);
  const RoundPlacement place = place_round(object.transform, s.base, (s.cap - s.base) / height);
  const Vec3 cap_world = transform_point(object.transform, s.cap);
  ConePrim c;
  c.material = object.material;
  c.object = id;
  c.frame = place.frame;
  c.shape = {.height = height, .base_radius = s.base_radius, .top_radius = s.cap_radius, .open = s.open};
  c.slope = (s.cap_radius - s.base_radius) / height;
  c.axis_normal = place.axis_normal;
  // The side is the hull of its two rims (a rim of radius 0 is the apex point).
  c.bounds = rim_bounds(place.base_world, place.U, place.V, s.base_radius);
  c.bounds.grow(rim_bounds(cap_world, place.U, place.V, s.cap_radius));
  c.bounds = padded(c.bounds);
  return c;
}

}  // namespace phong
