// What the round kinds (cylinder, cone, disc) share: a local frame in which the axis (the
// disc's normal) is z and the base (centre) the origin, in object units, so any affine
// transform is handled by one matrix; the roots of the lateral surface; the end discs; and
// exact bounds (an end disc is an ellipse under any affine map, and its box is closed form).
//
// The local ray is o' = to_local·(o − origin), d' = to_local·d, not normalised: a point
// o' + t·d' is the image of o + t·d, so t is the world distance itself. Its origin is moved
// along the ray to the point nearest the object's centre before solving (t = shift + t'),
// which keeps the quadratic's coefficients of the object's size when the ray starts far away.
#pragma once

#include <glm/mat3x3.hpp>

#include "renderer/kinds/common.h"

namespace phong {

// Hit::face of the round kinds.
inline constexpr int kLateral = 0;  // the curved side
inline constexpr int kBaseCap = 1;  // the end disc at the base (local z = 0), outward −axis
inline constexpr int kTopCap = 2;   // the end disc at the cap (local z = height), outward +axis

struct RoundFrame {
  glm::dmat3 to_local{1.0};        // world → local, linear part
  Vec3 origin{0, 0, 0};            // the world position of the local origin
  glm::dmat3 normal_to_world{1.0};  // transpose(to_local): a local normal's world direction
};

// Unit u, v with (u, v, axis) a right-handed orthonormal basis, for unit `axis`; exact (0 and
// ±1 entries) for an axis along a coordinate axis (Duff et al., "Building an Orthonormal Basis,
// Revisited", JCGT 2017).
void perpendiculars(const Vec3& axis, Vec3& u, Vec3& v);

// The frame of a round object whose own (object-space) frame has origin `base` and z along
// unit `axis`, under `transform` (object → world).
RoundFrame round_frame(const Mat4& transform, const Vec3& base, const Vec3& axis);

struct LocalRay {
  Vec3 o, d;          // local origin (moved) and direction
  double shift = 0;   // world t of o: a local root t' is at world t = shift + t'
};
LocalRay local_ray(const RoundFrame& f, const Ray& ray, const Vec3& local_centre);

// The roots of the lateral surface x² + y² = (r0 + k·z)², ascending; false if none. k = 0 (a
// cylinder) takes the closest-approach form of the discriminant (the sphere's, in the plane).
bool cylinder_roots(const LocalRay& r, double radius, double& t0, double& t1);
bool cone_roots(const LocalRay& r, double r0, double k, double& t0, double& t1);

// Lowers hit to the first accepted of: the lateral roots t0 ≤ t1 whose point has
// 0 ≤ z ≤ height (both ends included, as POV-Ray's cones.cpp), then, unless open, the end
// discs x² + y² ≤ r² (rim included; a zero radius has no disc). On an exact tie the side wins
// (it is tested first and a cap must be strictly nearer), as in POV-Ray, where the side's hits
// come first.
struct RoundShape {
  double height = 1;
  double base_radius = 1, top_radius = 1;
  bool open = false;
};
bool intersect_round(const RoundShape& shape, const LocalRay& r, bool have_roots, double t0, double t1,
                     double t_min, Hit& hit);

// The world box of a disc of radius r centred at world point c, spanned by world vectors U, V
// (the images of the object's unit u, v): c ± r·sqrt(U_i² + V_i²) on axis i, exact up to
// rounding.
Aabb rim_bounds(const Vec3& c, const Vec3& U, const Vec3& V, double r);
// b grown by a few ULP of its largest coordinate and side: room for the rounding of the
// formula above and of the points the intersection reports.
Aabb padded(const Aabb& b);

// A round object placed in the world, for the compile steps: its frame (origin `base`, z along
// unit `axis`, object space), and the world images of the base and of its perpendiculars u, v.
struct RoundPlacement {
  RoundFrame frame;
  Vec3 base_world;    // the base (centre) in world space
  Vec3 U, V;          // A·u, A·v
  Vec3 axis_normal;   // world unit normal of the +axis end disc
};
RoundPlacement place_round(const Mat4& transform, const Vec3& base, const Vec3& axis);

}  // namespace phong
