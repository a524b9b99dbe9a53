// Ray intersection of the compiled primitives. Everything is double precision; the sphere
// uses the closest-approach form of the discriminant, which keeps its precision when the ray
// starts far from the sphere (Haines et al., "Precision Improvements for Ray/Sphere
// Intersection", Ray Tracing Gems, 2019).
#include "renderer/primitives.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

namespace phong {

namespace {

bool accept(double t, double t_min, Hit& hit) { return t > t_min && t < hit.t; }

constexpr double kEdgeTolerance = 1e-9;  // relative, in t

// Slab test against [lo, hi]; on a hit returns entry and exit distances and their faces
// (face = axis·2 + (1 if the max side)).
bool slab(const Vec3& o, const Vec3& d, const Vec3& lo, const Vec3& hi, double& t_near,
          double& t_far, int& face_near, int& face_far) {
  t_near = -std::numeric_limits<double>::infinity();
  t_far = std::numeric_limits<double>::infinity();
  face_near = face_far = 0;
  for (int a = 0; a < 3; ++a) {
    if (d[a] == 0) {
      if (o[a] < lo[a] || o[a] > hi[a]) return false;
      continue;
    }
    const double inv = 1.0 / d[a];
    double ta = (lo[a] - o[a]) * inv, tb = (hi[a] - o[a]) * inv;
    int fa = a * 2, fb = a * 2 + 1;
    if (ta > tb) {
      std::swap(ta, tb);
      std::swap(fa, fb);
    }
    // A ray through an edge meets two faces at (nearly) the same t: like POV-Ray's box
    // (CLOSE_TOLERANCE), take the face the ray meets more squarely, the larger |d|.
    const double tol = kEdgeTolerance * std::abs(ta);
    if (ta > t_near + tol || (ta >= t_near - tol && std::abs(d[a]) > std::abs(d[face_near / 2]))) {
      t_near = std::max(t_near, ta);
      face_near = fa;
    }
    const double tol_far = kEdgeTolerance * std::abs(tb);
    if (tb < t_far - tol_far || (tb <= t_far + tol_far && std::abs(d[a]) > std::abs(d[face_far / 2]))) {
      t_far = std::min(t_far, tb);
      face_far = fb;
    }
    if (t_near > t_far) return false;
  }
  return true;
}

bool intersect_box(const Vec3& o, const Vec3& d, const Vec3& lo, const Vec3& hi, double scale,
                   double t_min, Hit& hit) {
  double t_near, t_far;
  int f_near, f_far;
  if (!slab(o, d, lo, hi, t_near, t_far, f_near, f_far)) return false;
  t_near *= scale;
  t_far *= scale;
  if (accept(t_near, t_min, hit)) {
    hit.t = t_near;
    hit.face = f_near;
    return true;
  }
  if (accept(t_far, t_min, hit)) {
    hit.t = t_far;
    hit.face = f_far;
    return true;
  }
  return false;
}

Vec3 box_face_normal(int face) {
  Vec3 n(0.0);
  n[face / 2] = (face & 1) ? 1.0 : -1.0;
  return n;
}

}  // namespace

Aabb transformed_bounds(const Mat4& to_world, const Vec3& lo, const Vec3& hi) {
  Aabb b;
  for (int i = 0; i < 8; ++i) {
    const Vec3 corner((i & 1) ? hi.x : lo.x, (i & 2) ? hi.y : lo.y, (i & 4) ? hi.z : lo.z);
    b.grow(Vec3(to_world * glm::dvec4(corner, 1.0)));
  }
  return b;
}

namespace {

// The ray in object space, with unit direction; `scale` maps object t back to world t.
Ray to_object(const Mat4& world_to_object, const Ray& ray, double& scale) {
  Ray r;
  r.origin = Vec3(world_to_object * glm::dvec4(ray.origin, 1.0));
  const Vec3 d = Vec3(world_to_object * glm::dvec4(ray.direction, 0.0));
  const double len = glm::length(d);
  r.direction = d / len;
  scale = 1.0 / len;
  return r;
}

}  // namespace

bool intersect(const EllipsoidPrim& e, const Ray& ray, double t_min, Hit& hit) {
  double scale;
  const Ray r = to_object(e.world_to_object, ray, scale);
  double t0, t1;
  if (!sphere_roots(r.origin, r.direction, e.center, e.radius, t0, t1)) return false;
  if (accept(t0 * scale, t_min, hit)) {
    hit.t = t0 * scale;
    return true;
  }
  if (accept(t1 * scale, t_min, hit)) {
    hit.t = t1 * scale;
    return true;
  }
  return false;
}

bool intersect(const BoxPrim& b, const Ray& ray, double t_min, Hit& hit) {
  return intersect_box(ray.origin, ray.direction, b.lo, b.hi, 1.0, t_min, hit);
}

bool intersect(const OrientedBoxPrim& b, const Ray& ray, double t_min, Hit& hit) {
  double scale;
  const Ray r = to_object(b.world_to_object, ray, scale);
  return intersect_box(r.origin, r.direction, b.lo, b.hi, scale, t_min, hit);
}

Vec3 normal_at(const SpherePrim& s, const Vec3& p) { return (p - s.center) / s.radius; }

Vec3 normal_at(const EllipsoidPrim& e, const Vec3& p) {
  const Vec3 q = Vec3(e.world_to_object * glm::dvec4(p, 1.0));
  return glm::normalize(e.normal_to_world * (q - e.center));
}

Vec3 normal_at(const BoxPrim&, int face) { return box_face_normal(face); }

Vec3 normal_at(const OrientedBoxPrim& b, int face) {
  return glm::normalize(b.normal_to_world * box_face_normal(face));
}

Vec3 geometric_normal(const TriangleGeom& tri) { return glm::normalize(glm::cross(tri.e1, tri.e2)); }

Vec3 smooth_normal(const TriangleGeom& tri, const Vec3 (&n)[3], double u, double v, const glm::dmat3* to_world) {
  const Vec3 sum = (1 - u - v) * n[0] + u * n[1] + v * n[2];
  const double len = glm::length(sum);
  if (!(len > 0)) return geometric_normal(tri);
  const Vec3 s = sum / len;  // ŝ, in object space
  if (to_world == nullptr) return s;
  // M is invertible and ŝ a unit vector, so M·ŝ is never zero.
  return glm::normalize(*to_world * s);
}

Aabb bounds_of(const SpherePrim& s) {
  Aabb b;
  b.grow(s.center - Vec3(s.radius));
  b.grow(s.center + Vec3(s.radius));
  return b;
}

Aabb bounds_of(const BoxPrim& b) {
  Aabb a;
  a.grow(b.lo);
  a.grow(b.hi);
  return a;
}

Aabb bounds_of(const TriangleGeom& tri) {
  Aabb b;
  b.grow(tri.p0);
  b.grow(tri.p0 + tri.e1);
  b.grow(tri.p0 + tri.e2);
  return b;
}

}  // namespace phong
