// The disc kind: the annulus hole_radius ≤ |p − center| ≤ radius of the plane through center
// with the given normal, both circles included (as POV-Ray's discs.cpp); intersected in its
// local frame (round.h, z along the normal) under any affine transform. A ray in the disc's
// plane misses it. Flat.
#pragma once

#include "renderer/kinds/round.h"

namespace phong {

struct DiscPrim : PrimInfo {
  static constexpr bool kBounded = true;
  static constexpr ShadowRule kShadowRule = ShadowRule::flat;
  RoundFrame frame;
  double radius2 = 1;       // radius², object units
  double hole_radius2 = 0;  // hole_radius²
  Vec3 normal{0, 0, 1};     // world, unit
  Aabb bounds;
};

bool intersect(const DiscPrim& d, const Ray& ray, double t_min, Hit& hit);
inline Vec3 outward(const DiscPrim& d, const Vec3&, const Hit&) { return d.normal; }
inline Aabb bounds_of(const DiscPrim& d) { return d.bounds; }

inline Budget budget_of(const Disc&) { return {.bounded = 1}; }
DiscPrim compile_disc(const Disc& s, const Object& object, int id);

template <class Stores>
void compile(const Disc& s, const Object& object, int id, Stores& stores) {
  prims_of<DiscPrim>(stores).push_back(compile_disc(s, object, id));
}

}  // namespace phong
