// Vector lengths and directions that neither underflow nor overflow: the components are scaled
// by the largest one before squaring, so vectors of 1e-200 or 1e200 keep their exact direction.
// Shared by the loaders (normalising input vectors) and the renderer (light distances).
#pragma once

#include <algorithm>
#include <cmath>
#include <optional>

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

#include "scene/scene.h"

namespace phong {

// The largest magnitude of v's components (its max-norm).
inline double max_abs_component(const Vec3& v) { return std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z)}); }

// The largest |component| m for which safe_length takes the plain length: for
// kPlainLengthMin < m < kPlainLengthMax the squares can neither underflow nor overflow.
inline constexpr double kPlainLengthMin = 1e-150, kPlainLengthMax = 1e150;

// |v|, exact to rounding for any finite v (0 for the zero vector).
inline double safe_length(const Vec3& v) {
  const double m = max_abs_component(v);
  if (!(m > 0)) return 0;
  if (m > kPlainLengthMin && m < kPlainLengthMax) return glm::length(v);
  return m * glm::length(v / m);
}

// The unit vector along v, or nothing for a zero or non-finite v.
inline std::optional<Vec3> unit(Vec3 v) {
  const double m = max_abs_component(v);
  if (!(m > 0) || !std::isfinite(m)) return std::nullopt;
  v /= m;
  return v / glm::length(v);
}

// The matrix that maps normals of an object transformed by `linear` (its linear part): the
// inverse transpose. The one definition the renderer and the exporter use.
inline glm::dmat3 normal_matrix(const glm::dmat3& linear) { return glm::transpose(glm::inverse(linear)); }

}  // namespace phong
