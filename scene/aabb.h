// The one axis-aligned box type: the renderer's BVH and bounds, the exporter's scene extent and
// the classifier's nudges all use it. Empty (lo = +inf, hi = -inf) until something is added.
#pragma once

#include <algorithm>
#include <limits>

#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

namespace phong {

struct Aabb {
  glm::dvec3 lo{std::numeric_limits<double>::infinity()};
  glm::dvec3 hi{-std::numeric_limits<double>::infinity()};

  // Inline: the BVH build calls these once per item per level.
  void grow(const glm::dvec3& p) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  void grow(const Aabb& b) {
    lo = glm::min(lo, b.lo);
    hi = glm::max(hi, b.hi);
  }
  bool empty() const { return !(lo.x <= hi.x && lo.y <= hi.y && lo.z <= hi.z); }
  glm::dvec3 center() const { return (lo + hi) * 0.5; }  // of a non-empty box
  double extent() const {  // the largest side, 0 if empty
    if (empty()) return 0;
    const glm::dvec3 d = hi - lo;
    return std::max({d.x, d.y, d.z});
  }
  double half_diagonal() const { return empty() ? 0 : 0.5 * glm::length(hi - lo); }
  double half_area() const {  // surface area / 2, the SAH cost measure
    const glm::dvec3 e = glm::max(hi - lo, glm::dvec3(0.0));
    return e.x * e.y + e.y * e.z + e.z * e.x;
  }
};

}  // namespace phong
