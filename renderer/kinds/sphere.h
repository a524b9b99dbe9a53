// The sphere kind: a sphere under a similarity stays a sphere in world space (SpherePrim);
// under any other affine transform it is an ellipsoid, intersected in object space. The
// discriminant uses the closest-approach form, which keeps its precision when the ray starts
// far from the sphere (Haines et al., "Precision Improvements for Ray/Sphere Intersection",
// Ray Tracing Gems, 2019). Both are convex solids.
#pragma once

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

#include "renderer/kinds/common.h"
#include "scene/vector_math.h"

namespace phong {

struct SpherePrim : PrimInfo {
  static constexpr bool kBounded = true;
  static constexpr ShadowRule kShadowRule = ShadowRule::convex;
  Vec3 center{0, 0, 0};
  double radius = 1;
};

// A sphere under a general affine transform: intersected in object space.
struct EllipsoidPrim : PrimInfo {
  static constexpr bool kBounded = true;
  static constexpr ShadowRule kShadowRule = ShadowRule::convex;
  Mat4 world_to_object{1.0};
  glm::dmat3 normal_to_world{1.0};  // inverse transpose of the linear part
  Vec3 center{0, 0, 0};
  double radius = 1;
  Aabb bounds;
};

// Roots of |o + t·d − c| = r for unit d, both of them, in ascending order.
inline bool sphere_roots(const Vec3& o, const Vec3& d, const Vec3& c, double r, double& t0, double& t1) {
  const Vec3 f = o - c;
  const double b = -glm::dot(f, d);
  const Vec3 closest = f + b * d;  // from the centre to the ray's closest point
  const double disc = r * r - glm::dot(closest, closest);
  if (disc < 0) return false;
  const double q = b + std::copysign(std::sqrt(disc), b);
  const double cc = glm::dot(f, f) - r * r;
  t0 = q == 0 ? 0 : cc / q;
  t1 = q;
  if (t0 > t1) std::swap(t0, t1);
  return true;
}

// Inline, so the traversal loop does not call out for its commonest primitives.
inline bool intersect(const SpherePrim& s, const Ray& ray, double t_min, Hit& hit) {
  double t0, t1;
  if (!sphere_roots(ray.origin, ray.direction, s.center, s.radius, t0, t1)) return false;
  if (t0 > t_min && t0 < hit.t) {
    hit.t = t0;
    return true;
  }
  if (t1 > t_min && t1 < hit.t) {
    hit.t = t1;
    return true;
  }
  return false;
}
bool intersect(const EllipsoidPrim& e, const Ray& ray, double t_min, Hit& hit);

// Outward unit normals at a world point on the surface.
Vec3 normal_at(const SpherePrim& s, const Vec3& p);
Vec3 normal_at(const EllipsoidPrim& e, const Vec3& p);
inline Vec3 outward(const SpherePrim& s, const Vec3& p, const Hit&) { return normal_at(s, p); }
inline Vec3 outward(const EllipsoidPrim& e, const Vec3& p, const Hit&) { return normal_at(e, p); }

Aabb bounds_of(const SpherePrim& s);
inline Aabb bounds_of(const EllipsoidPrim& e) { return e.bounds; }

inline Budget budget_of(const Sphere&) { return {.bounded = 1}; }

template <class Stores>
void compile(const Sphere& s, const Object& object, int id, Stores& stores) {
  const glm::dmat3 a = linear_part(object.transform);
  double k;
  if (is_similarity(a, k)) {
    SpherePrim p;
    p.material = object.material;
    p.object = id;
    p.center = transform_point(object.transform, s.center);
    p.radius = s.radius * k;
    prims_of<SpherePrim>(stores).push_back(p);
  } else {
    EllipsoidPrim e;
    e.material = object.material;
    e.object = id;
    e.world_to_object = glm::inverse(object.transform);
    e.normal_to_world = normal_matrix(a);
    e.center = s.center;
    e.radius = s.radius;
    e.bounds = transformed_bounds(object.transform, s.center - Vec3(s.radius), s.center + Vec3(s.radius));
    prims_of<EllipsoidPrim>(stores).push_back(e);
  }
}

}  // namespace phong
