// A reference ray caster in long double for the stress suite: spheres, planes, axis-aligned
// boxes, triangles, cylinders, cones and discs under identity transforms, point and
// directional lights with every
// attenuation model, hard shadows. It is the closed form of docs/model.md evaluated with
// 64-bit mantissas (x86 extended precision), written for clarity, not speed, and independent of
// renderer/ except for the camera frame (scene/camera.h), whose rays it then traces itself.
// It deliberately does not handle transforms, meshes or sampling: the suite builds its
// reference scenes from what it can check.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <tuple>
#include <variant>

#include "scene/camera.h"
#include "scene/scene.h"

namespace phong::stress {

using Real = long double;

struct V3 {
  Real x = 0, y = 0, z = 0;
  V3() = default;
  V3(Real a, Real b, Real c) : x(a), y(b), z(c) {}
  explicit V3(const Vec3& v) : x(v.x), y(v.y), z(v.z) {}
  Real operator[](int i) const { return i == 0 ? x : i == 1 ? y : z; }
};
inline V3 operator+(V3 a, V3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline V3 operator-(V3 a, V3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline V3 operator-(V3 a) { return {-a.x, -a.y, -a.z}; }
inline V3 operator*(Real s, V3 a) { return {s * a.x, s * a.y, s * a.z}; }
inline V3 operator*(V3 a, V3 b) { return {a.x * b.x, a.y * b.y, a.z * b.z}; }
inline Real dot(V3 a, V3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline V3 cross(V3 a, V3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
inline Real length(V3 a) { return std::sqrt(dot(a, a)); }
inline V3 normalize(V3 a) { return (1 / length(a)) * a; }

// f_att(d) of docs/model.md, with the documented guards (README "What it computes").
inline Real attenuation(const Attenuation& a, Real d) {
  if (const auto* m = std::get_if<InverseSquare>(&a)) {
    const Real dd = std::max(d, static_cast<Real>(m->min_distance));
    return 1 / (dd * dd);
  }
  if (const auto* m = std::get_if<Windowed>(&a)) {
    if (d >= m->radius) return 0;
    return std::max<Real>(1 - std::pow(d / m->radius, static_cast<Real>(m->exponent)), 0);
  }
  if (const auto* m = std::get_if<PovFade>(&a)) return 2 / (1 + std::pow(d / m->distance, static_cast<Real>(m->power)));
  return 1;  // none
}

struct RefTerms {
  V3 ambient, diffuse, specular;
  V3 color() const { return ambient + diffuse + specular; }
};

// The Phong terms of one surface point, given the unit normal N facing the viewer, V, and a
// shadow predicate blocked(P, L, d).
template <typename Blocked>
RefTerms shade_point(const Scene& s, const Material& m, V3 P, V3 N, V3 V, Blocked blocked) {
  RefTerms t;
  const V3 O(m.color);
  t.ambient = static_cast<Real>(m.ka) * (V3(s.ambient) * O);
  for (const Light& light : s.lights) {
    V3 L;
    Real d;
    if (light.type == LightType::point) {
      const V3 to = V3(light.position) - P;
      d = length(to);
      if (d == 0) continue;  // documented: a light on the surface has no direction
      L = (1 / d) * to;
    } else {
      L = -normalize(V3(light.direction));
      d = std::numeric_limits<Real>::infinity();
    }
    const Real NdotL = std::min<Real>(dot(N, L), 1);
    if (NdotL <= 0) continue;
    const Real f = light.type == LightType::point ? attenuation(light.attenuation, d) : 1;
    if (f == 0) continue;
    if (light.shadows && blocked(P, L, d)) continue;
    const V3 Ip = f * V3(light.intensity);
    t.diffuse = t.diffuse + (static_cast<Real>(m.kd) * NdotL) * (Ip * O);
    if (m.ks > 0) {
      const V3 R = (2 * NdotL) * N - L;
      const Real VdotR = std::clamp<Real>(dot(V, R), 0, 1);
      t.specular = t.specular + (static_cast<Real>(m.ks) * std::pow(VdotR, static_cast<Real>(m.n))) * Ip;
    }
  }
  return t;
}

struct RefHit {
  Real t = std::numeric_limits<Real>::infinity();
  int object = -1;    // index in Scene::objects; -1: no hit
  bool flat = false;  // a plane, triangle or disc: a ray leaving it cannot meet it again
  V3 normal;          // outward / geometric, unit
};

class Reference {
 public:
  explicit Reference(const Scene& scene) : s_(scene) {
    frame_ = make_camera_frame(scene.camera, scene.output.width, scene.output.height);
  }

  // The ray through (fx, fy) of the image, as scene/camera.h defines it.
  void camera_ray(Real fx, Real fy, V3& o, V3& d) const {
    const Real x0 = fx - Real(0.5), y0 = Real(0.5) - fy;
    if (frame_.orthographic) {
      o = V3(frame_.origin) + x0 * V3(frame_.R) + y0 * V3(frame_.U);
      d = normalize(V3(frame_.D));
    } else {
      o = V3(frame_.origin);
      d = normalize(V3(frame_.D) + x0 * V3(frame_.R) + y0 * V3(frame_.U));
    }
  }

  // Closest hit with t > t_min, skipping object `skip` when set.
  RefHit closest(V3 o, V3 d, Real t_min, Real t_max, const RefHit* skip = nullptr) const {
    RefHit best;
    best.t = t_max;
    for (std::size_t i = 0; i < s_.objects.size(); ++i) {
      const int id = static_cast<int>(i);
      if (skip && skip->object == id) continue;
      auto consider = [&](Real t, V3 n, bool flat) {
        if (t > t_min && t < best.t) best = {t, id, flat, n};
      };
      std::visit([&](const auto& shape) { hits(shape, o, d, consider); }, s_.objects[i].shape);
    }
    return best;
  }

  int material_of(const RefHit& h) const { return s_.objects[static_cast<std::size_t>(h.object)].material; }

  // The colour seen along (o, d); `lit` (optional) tells whether any light reached the point.
  V3 trace(V3 o, V3 d, RefTerms* terms = nullptr) const {
    const RefHit h = closest(o, d, 0, std::numeric_limits<Real>::infinity());
    if (h.object < 0) {
      if (terms) *terms = {};
      return V3(s_.background);
    }
    const V3 P = o + h.t * d;
    const V3 N = dot(h.normal, d) > 0 ? -h.normal : h.normal;
    const Material& m = s_.materials[static_cast<std::size_t>(material_of(h))];
    const Real size_eps = 1e-12L * scale_;
    const RefTerms t = shade_point(s_, m, P, N, -d, [&](V3 p, V3 L, Real dist) {
      // Leaving a planar primitive, or a convex one outwards (every other primitive here), it
      // cannot meet itself again: skip it, as the renderer's documented rule does.
      const bool outwards = dot(h.normal, L) > 0 || h.flat;
      const Real t_max = std::isinf(dist) ? dist : dist * (1 - 1e-15L);
      return closest(p, L, size_eps, t_max, outwards ? &h : nullptr).object >= 0;
    });
    if (terms) *terms = t;
    return t.color();
  }

  V3 pixel(Real fx, Real fy, RefTerms* terms = nullptr) const {
    V3 o, d;
    camera_ray(fx, fy, o, d);
    return trace(o, d, terms);
  }

  void set_scale(Real s) { scale_ = s; }

 private:
  // Every hit of one shape on the ray, as consider(t, outward normal, flat).
  template <class F>
  static void hits(const Sphere& sp, V3 o, V3 d, F& consider) {
    const V3 c(sp.center);
    const Real r = sp.radius;
    const V3 f = o - c;
    const Real b = dot(f, d);
    const V3 closest = f - b * d;
    const Real disc = r * r - dot(closest, closest);
    if (disc < 0) return;
    const Real q = std::sqrt(disc);
    for (const Real t : {-b - q, -b + q}) consider(t, (1 / r) * (o + t * d - c), false);
  }
  template <class F>
  static void hits(const Plane& pl, V3 o, V3 d, F& consider) {
    const V3 n = normalize(V3(pl.normal));
    const Real den = dot(d, n);
    if (den == 0) return;
    consider(dot(V3(pl.point) - o, n) / den, n, true);
  }
  template <class F>
  static void hits(const Box& bx, V3 o, V3 d, F& consider) {
    const V3 lo(bx.min), hi(bx.max);
    Real tn = -std::numeric_limits<Real>::infinity(), tf = std::numeric_limits<Real>::infinity();
    int an = 0, af = 0;
    for (int a = 0; a < 3; ++a) {
      if (d[a] == 0) {
        if (o[a] < lo[a] || o[a] > hi[a]) return;
        continue;
      }
      Real ta = (lo[a] - o[a]) / d[a], tb = (hi[a] - o[a]) / d[a];
      if (ta > tb) std::swap(ta, tb);
      if (ta > tn) tn = ta, an = a;
      if (tb < tf) tf = tb, af = a;
      if (tn > tf) return;
    }
    auto face = [&](int a, Real t) {
      V3 n;
      const Real p = (o + t * d)[a];
      const Real sgn = std::abs(p - hi[a]) < std::abs(p - lo[a]) ? 1 : -1;
      if (a == 0) n.x = sgn;
      if (a == 1) n.y = sgn;
      if (a == 2) n.z = sgn;
      return n;
    };
    consider(tn, face(an, tn), false);
    consider(tf, face(af, tf), false);
  }
  template <class F>
  static void hits(const Triangle& tr, V3 o, V3 d, F& consider) {
    const V3 p0(tr.vertices[0]), p1(tr.vertices[1]), p2(tr.vertices[2]);
    const V3 e1 = p1 - p0, e2 = p2 - p0;
    const V3 pv = cross(d, e2);
    const Real det = dot(e1, pv);
    if (det == 0) return;
    const V3 tv = o - p0;
    const Real u = dot(tv, pv) / det;
    const V3 qv = cross(tv, e1);
    const Real v = dot(d, qv) / det;
    if (u < 0 || v < 0 || u + v > 1) return;
    consider(dot(e2, qv) / det, normalize(cross(e1, e2)), true);
  }
  template <class F>
  static void hits(const Mesh&, V3, V3, F&) {}  // not handled (see the top of this file)
  // A cylinder or cone: the side |q_⊥| = r0 + k·z for 0 ≤ z ≤ h (q = p − base, z = q·a), the
  // end discs unless open; solved directly in the axis' coordinates.
  template <class F>
  static void round_hits(V3 base, V3 cap, Real r0, Real r1, bool open, V3 o, V3 d, F& consider) {
    const Real h = length(cap - base);
    const V3 a = (1 / h) * (cap - base);
    const Real k = (r1 - r0) / h;
    const V3 ol = o - base;
    const Real oz = dot(ol, a), dz = dot(d, a);
    const V3 op = ol - oz * a, dp = d - dz * a;
    const Real rho = r0 + k * oz;
    const Real A = dot(dp, dp) - k * k * dz * dz, B = dot(op, dp) - rho * k * dz, C = dot(op, op) - rho * rho;
    const Real disc = B * B - A * C;
    if (A != 0 && disc >= 0) {
      for (const Real t : {(-B - std::sqrt(disc)) / A, (-B + std::sqrt(disc)) / A}) {
        const Real z = oz + t * dz;
        if (z < 0 || z > h) continue;
        const V3 radial = normalize(op + t * dp);
        consider(t, normalize(radial - k * a), false);
      }
    }
    if (open || dz == 0) return;
    for (const auto& [zc, rc, sign] : {std::tuple{Real(0), r0, Real(-1)}, std::tuple{h, r1, Real(1)}}) {
      const Real t = (zc - oz) / dz;
      const V3 q = op + t * dp;
      if (rc > 0 && dot(q, q) <= rc * rc) consider(t, sign * a, false);
    }
  }
  template <class F>
  static void hits(const Cylinder& c, V3 o, V3 d, F& consider) {
    round_hits(V3(c.base), V3(c.cap), c.radius, c.radius, c.open, o, d, consider);
  }
  template <class F>
  static void hits(const Cone& c, V3 o, V3 d, F& consider) {
    round_hits(V3(c.base), V3(c.cap), c.base_radius, c.cap_radius, c.open, o, d, consider);
  }
  template <class F>
  static void hits(const Disc& dc, V3 o, V3 d, F& consider) {
    const V3 n = normalize(V3(dc.normal)), c(dc.center);
    const Real den = dot(d, n);
    if (den == 0) return;
    const Real t = dot(c - o, n) / den;
    const V3 q = o + t * d - c;
    const Real r2 = dot(q, q), hole = dc.hole_radius, r = dc.radius;
    if (r2 >= hole * hole && r2 <= r * r) consider(t, n, true);
  }

  const Scene& s_;
  CameraFrame frame_;
  Real scale_ = 1;
};

}  // namespace phong::stress
