#include "renderer/kinds/cylinder.h"

#include <glm/geometric.hpp>

namespace phong {

bool intersect(const CylinderPrim& c, const Ray& ray, double t_min, Hit& hit) {
  const LocalRay r = local_ray(c.frame, ray, Vec3(0, 0, 0.5 * c.shape.height));
  double t0 = 0, t1 = 0;
  const bool roots = cylinder_roots(r, c.shape.base_radius, t0, t1);
  return intersect_round(c.shape, r, roots, t0, t1, t_min, hit);
}

Vec3 outward(const CylinderPrim& c, const Vec3& point, const Hit& hit) {
  if (hit.face == kTopCap) return c.axis_normal;
  if (hit.face == kBaseCap) return -c.axis_normal;
  // The gradient of x² + y² in the local frame: radial, whatever the point's height.
  const Vec3 p = c.frame.to_local * (point - c.frame.origin);
  return glm::normalize(c.frame.normal_to_world * Vec3(p.x, p.y, 0));
}

CylinderPrim compile_cylinder(const Cylinder& s, const Object& object, int id) {
  const double height = glm::length(s.cap - s.base);
  const RoundPlacement place = place_round(object.transform, s.base, (s.cap - s.base) / height);
  const Vec3 cap_world = transform_point(object.transform, s.cap);
  CylinderPrim c;
  c.material = object.material;
  c.object = id;
  c.frame = place.frame;
  c.shape = {.height = height, .base_radius = s.radius, .top_radius = s.radius, .open = s.open};
  c.axis_normal = place.axis_normal;
  // The side's extremes lie on the rims: the box of the two end ellipses.
  c.bounds = rim_bounds(place.base_world, place.U, place.V, s.radius);
  c.bounds.grow(rim_bounds(cap_world, place.U, place.V, s.radius));
  c.bounds = padded(c.bounds);
  return c;
}

}  // namespace phong
