#include "renderer/kinds/box.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/geometric.hpp>

namespace phong {

namespace {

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

bool intersect(const BoxPrim& b, const Ray& ray, double t_min, Hit& hit) {
  return intersect_box(ray.origin, ray.direction, b.lo, b.hi, 1.0, t_min, hit);
}

bool intersect(const OrientedBoxPrim& b, const Ray& ray, double t_min, Hit& hit) {
  double scale;
  const Ray r = to_object(b.world_to_object, ray, scale);
  return intersect_box(r.origin, r.direction, b.lo, b.hi, scale, t_min, hit);
}

Vec3 normal_at(const BoxPrim&, int face) { return box_face_normal(face); }

Vec3 normal_at(const OrientedBoxPrim& b, int face) {
  return glm::normalize(b.normal_to_world * box_face_normal(face));
}

Aabb bounds_of(const BoxPrim& b) {
  Aabb a;
  a.grow(b.lo);
  a.grow(b.hi);
  return a;
}

}  // namespace phong
