// The cylinder kind: the points at distance `radius` from the axis between the end discs, and
// unless open the discs themselves; intersected in its local frame (round.h) under any affine
// transform. Closed or open it is convex (the side bounds a convex solid), so the convex shadow
// rule is exact: leaving outwards it cannot meet itself; leaving inwards (inside an open one)
// it must test itself, and meets the far wall.
#pragma once

#include "renderer/kinds/round.h"

namespace phong {

struct CylinderPrim : PrimInfo {
  static constexpr bool kBounded = true;
  static constexpr ShadowRule kShadowRule = ShadowRule::convex;
  RoundFrame frame;
  RoundShape shape;      // base_radius == top_radius == radius
  Vec3 axis_normal{0, 0, 1};  // world, unit: outward normal of the top disc
  Aabb bounds;
};

bool intersect(const CylinderPrim& c, const Ray& ray, double t_min, Hit& hit);
// Away from the axis on the side, ∓axis on the end discs.
Vec3 outward(const CylinderPrim& c, const Vec3& point, const Hit& hit);
inline Aabb bounds_of(const CylinderPrim& c) { return c.bounds; }

inline Budget budget_of(const Cylinder&) { return {.bounded = 1}; }
CylinderPrim compile_cylinder(const Cylinder& s, const Object& object, int id);

template <class Stores>
void compile(const Cylinder& s, const Object& object, int id, Stores& stores) {
  prims_of<CylinderPrim>(stores).push_back(compile_cylinder(s, object, id));
}

}  // namespace phong
