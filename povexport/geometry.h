// Distances and boxes the kinds table (kinds.cpp) builds its rows from: point-to-surface
// distances in object space, the norm bound that carries them to world space, and the box of a
// transformed disc. Internal to povexport; no POV-Ray semantics here.
#pragma once

#include <glm/mat3x3.hpp>
#include <glm/vec2.hpp>

#include "scene/aabb.h"
#include "scene/scene.h"

namespace phong::pov {

// Upper bound on the spectral norm of a 3×3 matrix: sqrt of the Gershgorin bound on the largest
// eigenvalue of AᵀA (exact for rotations and diagonal matrices).
double spectral_norm_upper_bound(const glm::dmat3& a);

// Distance from p to triangle abc.
double point_triangle_distance(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

// Distance from p to the surface of an axis-aligned box (also from inside).
double point_box_surface_distance(const Vec3& p, const Vec3& lo, const Vec3& hi);

// A point in the coordinates of an axis through `origin` along the unit `axis`: its signed
// distance along the axis and its distance from it (the meridian half-plane of a surface of
// revolution about that axis).
struct Meridian {
  double along = 0;
  double away = 0;  // >= 0
};
Meridian to_meridian(const Vec3& p, const Vec3& origin, const Vec3& axis);

// Distance, in the meridian half-plane, from (along, away) to the segment from (a0, r0) to
// (a1, r1), r0, r1 >= 0: the distance to the surface of revolution that segment sweeps (its
// nearest point lies in the same half-plane).
double meridian_segment_distance(const Meridian& m, double a0, double r0, double a1, double r1);

// Grows `box` by the exact bounds of the disc of the given radius about `center` with the unit
// `normal`, mapped by the affine m: per world axis i, ± radius·sqrt(|A_i|² − (A_i·n)²) about
// m(center), A_i row i of m's linear part (the extreme of A_i·(cos θ e1 + sin θ e2) over θ).
void grow_by_disc(Aabb& box, const Mat4& m, const Vec3& center, const Vec3& normal, double radius);

}  // namespace phong::pov
