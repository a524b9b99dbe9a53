// The plane kind: unbounded, so outside the BVH and tested by every ray; flat.
#pragma once

#include <glm/geometric.hpp>

#include "renderer/kinds/common.h"
#include "scene/vector_math.h"

namespace phong {

struct PlanePrim : PrimInfo {
  static constexpr bool kBounded = false;
  static constexpr ShadowRule kShadowRule = ShadowRule::flat;
  Vec3 point{0, 0, 0};
  Vec3 normal{0, 0, 0};  // unit
};

inline bool intersect(const PlanePrim& p, const Ray& ray, double t_min, Hit& hit) {
  const double denom = glm::dot(ray.direction, p.normal);
  if (denom == 0) return false;  // parallel: no hit, also for a ray lying in the plane
  const double t = glm::dot(p.point - ray.origin, p.normal) / denom;
  if (!(t > t_min && t < hit.t)) return false;
  hit.t = t;
  return true;
}

inline Vec3 outward(const PlanePrim& p, const Vec3&, const Hit&) { return p.normal; }

// An unbounded kind has no box; the plan's scene size takes this point of it instead.
inline Vec3 anchor_of(const PlanePrim& p) { return p.point; }

inline Budget budget_of(const Plane&) { return {}; }

template <class Stores>
void compile(const Plane& pl, const Object& object, int id, Stores& stores) {
  PlanePrim p;
  p.material = object.material;
  p.object = id;
  p.point = transform_point(object.transform, pl.point);
  p.normal = glm::normalize(normal_matrix(linear_part(object.transform)) * pl.normal);
  prims_of<PlanePrim>(stores).push_back(p);
}

}  // namespace phong
