// The cone kind: a right circular cone or frustum, the radius going linearly from base_radius
// at the base to cap_radius at the cap (either may be 0, a point, which has no end disc),
// unless open closed by its end discs; intersected in its local frame (round.h) under any
// affine transform. Like POV-Ray's cones.cpp only the nappe between the ends counts (0 ≤ z ≤
// height), so the cone with a zero radius ends at its apex. Convex, as the cylinder.
#pragma once

#include "renderer/kinds/round.h"

namespace phong {

struct ConePrim : PrimInfo {
  static constexpr bool kBounded = true;
  static constexpr ShadowRule kShadowRule = ShadowRule::convex;
  RoundFrame frame;
  RoundShape shape;
  double slope = 0;           // (top_radius − base_radius) / height: ρ(z) = base_radius + slope·z
  Vec3 axis_normal{0, 0, 1};  // world, unit: outward normal of the top disc
  Aabb bounds;
};

bool intersect(const ConePrim& c, const Ray& ray, double t_min, Hit& hit);
// On the side the gradient of sqrt(x² + y²) − ρ(z): (x/ρ_xy, y/ρ_xy, −slope) in the local frame,
// at the apex (no direction around the axis) the axis itself, away from the cone; ∓axis on the
// end discs.
Vec3 outward(const ConePrim& c, const Vec3& point, const Hit& hit);
inline Aabb bounds_of(const ConePrim& c) { return c.bounds; }

inline Budget budget_of(const Cone&) { return {.bounded = 1}; }
ConePrim compile_cone(const Cone& s, const Object& object, int id);

template <class Stores>
void compile(const Cone& s, const Object& object, int id, Stores& stores) {
  prims_of<ConePrim>(stores).push_back(compile_cone(s, object, id));
}

}  // namespace phong
