// Point-to-surface distances and transformed-disc boxes for the kinds table.
#include "povexport/geometry.h"

#include <algorithm>
#include <cmath>

#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

#include "povexport/pov_math.h"

namespace phong::pov {

double spectral_norm_upper_bound(const glm::dmat3& a) {
  const glm::dmat3 b = glm::transpose(a) * a;
  double worst = 0;
  for (int r = 0; r < 3; ++r) {
    double row = 0;
    for (int c = 0; c < 3; ++c) row += std::abs(b[c][r]);
    worst = std::max(worst, row);
  }
  return std::sqrt(worst) * (1 + 1e-12);
}

// Ericson, Real-Time Collision Detection §5.1.5: the Voronoi region of p decides the nearest
// feature (vertex, edge or face).
double point_triangle_distance(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = glm::dot(ab, ap), d2 = glm::dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return glm::length(p - a);
  const Vec3 bp = p - b;
  const double d3 = glm::dot(ab, bp), d4 = glm::dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return glm::length(p - b);
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return glm::length(p - (a + ab * (d1 / (d1 - d3))));
  const Vec3 cp = p - c;
  const double d5 = glm::dot(ab, cp), d6 = glm::dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return glm::length(p - c);
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return glm::length(p - (a + ac * (d2 / (d2 - d6))));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return glm::length(p - (b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)))));
  const double denom = 1 / (va + vb + vc);
  return glm::length(p - (a + ab * (vb * denom) + ac * (vc * denom)));
}

double point_box_surface_distance(const Vec3& p, const Vec3& lo, const Vec3& hi) {
  const Vec3 q = glm::clamp(p, glm::min(lo, hi), glm::max(lo, hi));
  if (q != p) return glm::length(p - q);
  const Vec3 a = p - glm::min(lo, hi), b = glm::max(lo, hi) - p;
  return std::min({a.x, a.y, a.z, b.x, b.y, b.z});
}

Meridian to_meridian(const Vec3& p, const Vec3& origin, const Vec3& axis) {
  const Vec3 d = p - origin;
  const double along = glm::dot(d, axis);
  return {along, glm::length(d - along * axis)};
}

double meridian_segment_distance(const Meridian& m, double a0, double r0, double a1, double r1) {
  const glm::dvec2 p(m.along, m.away), a(a0, r0), ab(a1 - a0, r1 - r0);
  const double len2 = glm::dot(ab, ab);
  const double t = len2 > 0 ? std::clamp(glm::dot(p - a, ab) / len2, 0.0, 1.0) : 0.0;
  return glm::length(p - (a + t * ab));
}

void grow_by_disc(Aabb& box, const Mat4& m, const Vec3& center, const Vec3& normal, double radius) {
  const Vec3 c = transform_point(m, center);
  Vec3 e;
  for (int i = 0; i < 3; ++i) {
    const Vec3 row(m[0][i], m[1][i], m[2][i]);
    const double along = glm::dot(row, normal);
    e[i] = radius * std::sqrt(std::max(glm::dot(row, row) - along * along, 0.0));
  }
  grow_finite(box, c - e);
  grow_finite(box, c + e);
}

}  // namespace phong::pov
