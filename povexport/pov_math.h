// What the exporter's conversion files share: POV-Ray 3.7's fixed tolerances and the few matrix
// and box helpers every file of the conversion uses. Internal to povexport.
#pragma once

#include <cmath>
#include <limits>
#include <string>

#include <glm/vec4.hpp>

#include "scene/aabb.h"
#include "scene/scene.h"

namespace phong::pov {

inline constexpr double inf = std::numeric_limits<double>::infinity();

// POV-Ray's fixed tolerances (docs/model.md, "POV-Ray 3.7 semantics"), in POV units.
inline constexpr double pov_epsilon = 1e-10;         // N·L skip, |N·D| miss, fade_distance minimum
inline constexpr double pov_min_isect_depth = 1e-4;  // primary hits
inline constexpr double pov_shadow_tolerance = 1e-3; // shadow occluders, both ends
inline constexpr double pov_max_distance = 1e7;      // hits beyond are dropped
inline constexpr double float32_rel = 0x1p-24;       // float32 rounding, relative

inline std::string object_origin(int k) { return "objects/" + std::to_string(k); }

inline bool is_identity(const Mat4& m) { return m == Mat4(1.0); }

inline bool is_affine(const Mat4& m) {
  return m[0][3] == 0.0 && m[1][3] == 0.0 && m[2][3] == 0.0 && m[3][3] == 1.0;
}

inline Vec3 transform_point(const Mat4& m, const Vec3& p) { return Vec3(m * glm::dvec4(p, 1.0)); }

// S·M·S⁻¹ for S = scale·I: the linear part is unchanged, the translation scales.
inline Mat4 scaled_matrix(const Mat4& m, double scale) {
  Mat4 r = m;
  r[3][0] *= scale;
  r[3][1] *= scale;
  r[3][2] *= scale;
  return r;
}

// Grows the box by a finite point only: a point with an infinite or NaN coordinate (an overflowed
// transform) must not make the scene's extent infinite; plan_scene reports such objects.
inline void grow_finite(Aabb& box, const Vec3& p) {
  if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)) box.grow(p);
}

// The centre of a box, the origin for an empty one.
inline Vec3 center_or_origin(const Aabb& box) { return box.empty() ? Vec3(0) : box.center(); }

}  // namespace phong::pov
