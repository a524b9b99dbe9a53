#include "renderer/kinds/round.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

namespace phong {

void perpendiculars(const Vec3& axis, Vec3& u, Vec3& v) {
  const double sign = std::copysign(1.0, axis.z);
  const double a = -1.0 / (sign + axis.z);
  const double b = axis.x * axis.y * a;
  u = Vec3(1.0 + sign * axis.x * axis.x * a, sign * b, -sign * axis.x);
  v = Vec3(b, sign + axis.y * axis.y * a, -axis.y);
}

RoundFrame round_frame(const Mat4& transform, const Vec3& base, const Vec3& axis) {
  Vec3 u, v;
  perpendiculars(axis, u, v);
  // Rows u, v, axis: object offsets from the base to local coordinates.
  const glm::dmat3 rows = glm::transpose(glm::dmat3(u, v, axis));
  RoundFrame f;
  f.to_local = rows * glm::inverse(linear_part(transform));
  f.origin = transform_point(transform, base);
  f.normal_to_world = glm::transpose(f.to_local);
  return f;
}

LocalRay local_ray(const RoundFrame& f, const Ray& ray, const Vec3& local_centre) {
  LocalRay r;
  r.o = f.to_local * (ray.origin - f.origin);
  r.d = f.to_local * ray.direction;
  r.shift = glm::dot(local_centre - r.o, r.d) / glm::dot(r.d, r.d);
  r.o += r.shift * r.d;
  return r;
}

bool cylinder_roots(const LocalRay& r, double radius, double& t0, double& t1) {
  const Vec3& o = r.o;
  const Vec3& d = r.d;
  const double a = d.x * d.x + d.y * d.y;
  if (a == 0) return false;  // along the axis: never meets the side
  // a·t² − 2b·t + c = 0, b = −(o·d) in the plane; b² − a·c = a·(r² − |closest|²), closest the
  // ray's nearest point to the axis.
  const double b = -(o.x * d.x + o.y * d.y);
  const double tc = b / a;
  const double cx = o.x + tc * d.x, cy = o.y + tc * d.y;
  const double disc = radius * radius - (cx * cx + cy * cy);
  if (disc < 0) return false;
  const double q = b + std::copysign(std::sqrt(a * disc), b);
  const double c = o.x * o.x + o.y * o.y - radius * radius;
  t0 = q == 0 ? 0 : c / q;
  t1 = q / a;
  if (t0 > t1) std::swap(t0, t1);
  return true;
}

bool cone_roots(const LocalRay& r, double r0, double k, double& t0, double& t1) {
  const Vec3& o = r.o;
  const Vec3& d = r.d;
  // A·t² + 2B·t + C = 0 for x² + y² − ρ(z)², ρ(z) = r0 + k·z.
  const double rho = r0 + k * o.z;
  const double A = d.x * d.x + d.y * d.y - k * k * d.z * d.z;
  const double B = o.x * d.x + o.y * d.y - rho * k * d.z;
  const double C = o.x * o.x + o.y * o.y - rho * rho;
  const double disc = B * B - A * C;
  if (disc < 0) return false;
  const double q = -(B + std::copysign(std::sqrt(disc), B));
  if (q == 0) {
    // B = 0 and A·C = 0: a double root at 0 if A ≠ 0; a ray lying in the surface otherwise.
    if (A == 0) return false;
    t0 = t1 = 0;
    return true;
  }
  // A = 0 (the ray parallel to a line of the cone): the one root C/q = −C/(2B).
  t0 = C / q;
  t1 = A != 0 ? q / A : std::numeric_limits<double>::infinity();
  if (t0 > t1) std::swap(t0, t1);
  return true;
}

bool intersect_round(const RoundShape& shape, const LocalRay& r, bool have_roots, double t0, double t1,
                     double t_min, Hit& hit) {
  bool found = false;
  if (have_roots) {
    for (const double t : {t0, t1}) {
      const double z = r.o.z + t * r.d.z;
      if (z >= 0 && z <= shape.height && accept(r.shift + t, t_min, hit)) {
        hit.t = r.shift + t;
        hit.face = kLateral;
        found = true;
        break;  // t1 ≥ t0: no nearer root left
      }
    }
  }
  if (shape.open || r.d.z == 0) return found;
  const struct {
    double z, radius;
    int face;
  } ends[2] = {{0.0, shape.base_radius, kBaseCap}, {shape.height, shape.top_radius, kTopCap}};
  for (const auto& end : ends) {
    if (!(end.radius > 0)) continue;
    const double t = (end.z - r.o.z) / r.d.z;
    const double x = r.o.x + t * r.d.x, y = r.o.y + t * r.d.y;
    if (x * x + y * y <= end.radius * end.radius && accept(r.shift + t, t_min, hit)) {
      hit.t = r.shift + t;
      hit.face = end.face;
      found = true;
    }
  }
  return found;
}

Aabb rim_bounds(const Vec3& c, const Vec3& U, const Vec3& V, double r) {
  Aabb b;
  Vec3 half;
  for (int i = 0; i < 3; ++i) half[i] = r * std::sqrt(U[i] * U[i] + V[i] * V[i]);
  b.grow(c - half);
  b.grow(c + half);
  return b;
}

Aabb padded(const Aabb& b) {
  const double magnitude = std::max({glm::length(b.lo), glm::length(b.hi), glm::length(b.hi - b.lo)});
  const Vec3 pad(16 * std::numeric_limits<double>::epsilon() * magnitude);
  Aabb p;
  p.grow(b.lo - pad);
  p.grow(b.hi + pad);
  return p;
}

RoundPlacement place_round(const Mat4& transform, const Vec3& base, const Vec3& axis) {
  RoundPlacement p;
  p.frame = round_frame(transform, base, axis);
  p.base_world = p.frame.origin;
  Vec3 u, v;
  perpendiculars(axis, u, v);
  const glm::dmat3 a = linear_part(transform);
  p.U = a * u;
  p.V = a * v;
  p.axis_normal = glm::normalize(p.frame.normal_to_world * Vec3(0, 0, 1));
  return p;
}

}  // namespace phong
