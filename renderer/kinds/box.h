// The box kind: an axis-aligned box under scale and translation stays axis-aligned in world
// space (BoxPrim); under any other affine transform it is intersected in object space
// (OrientedBoxPrim). Both are convex solids. Hit::face names the side: axis·2, + 1 for max.
#pragma once

#include <glm/common.hpp>
#include <glm/matrix.hpp>

#include "renderer/kinds/common.h"
#include "scene/vector_math.h"

namespace phong {

struct BoxPrim : PrimInfo {
  static constexpr bool kBounded = true;
  static constexpr ShadowRule kShadowRule = ShadowRule::convex;
  Vec3 lo{0, 0, 0}, hi{0, 0, 0};
};

// A box under a general affine transform: intersected in object space.
struct OrientedBoxPrim : PrimInfo {
  static constexpr bool kBounded = true;
  static constexpr ShadowRule kShadowRule = ShadowRule::convex;
  Mat4 world_to_object{1.0};
  glm::dmat3 normal_to_world{1.0};
  Vec3 lo{0, 0, 0}, hi{0, 0, 0};
  Aabb bounds;
};

bool intersect(const BoxPrim& b, const Ray& ray, double t_min, Hit& hit);
bool intersect(const OrientedBoxPrim& b, const Ray& ray, double t_min, Hit& hit);

// Outward unit normals of a side (face: Hit::face).
Vec3 normal_at(const BoxPrim& b, int face);
Vec3 normal_at(const OrientedBoxPrim& b, int face);
inline Vec3 outward(const BoxPrim& b, const Vec3&, const Hit& hit) { return normal_at(b, hit.face); }
inline Vec3 outward(const OrientedBoxPrim& b, const Vec3&, const Hit& hit) { return normal_at(b, hit.face); }

Aabb bounds_of(const BoxPrim& b);
inline Aabb bounds_of(const OrientedBoxPrim& b) { return b.bounds; }

inline Budget budget_of(const Box&) { return {.bounded = 1}; }

template <class Stores>
void compile(const Box& b, const Object& object, int id, Stores& stores) {
  const glm::dmat3 a = linear_part(object.transform);
  if (is_diagonal(a)) {
    BoxPrim p;
    p.material = object.material;
    p.object = id;
    const Vec3 c0 = transform_point(object.transform, b.min), c1 = transform_point(object.transform, b.max);
    p.lo = glm::min(c0, c1);
    p.hi = glm::max(c0, c1);
    prims_of<BoxPrim>(stores).push_back(p);
  } else {
    OrientedBoxPrim o;
    o.material = object.material;
    o.object = id;
    o.world_to_object = glm::inverse(object.transform);
    o.normal_to_world = normal_matrix(a);
    o.lo = b.min;
    o.hi = b.max;
    o.bounds = transformed_bounds(object.transform, b.min, b.max);
    prims_of<OrientedBoxPrim>(stores).push_back(o);
  }
}

}  // namespace phong
