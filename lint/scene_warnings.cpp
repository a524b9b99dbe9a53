// The warnings of scene_warnings.h. Each condition is exact or errs towards silence:
//  * inside tests are exact solid tests in object space, and a point within the
//    self-intersection tolerance of the surface is not inside;
//  * "cannot affect any pixel" intersects convex polyhedra that contain the true sets (the
//    view frustum, an object's world bounding box, the shadow volume of that box), each
//    loosened by a margin, so an answer "disjoint" is certain, an answer "may meet" may not be.
#include "lint/scene_warnings.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <map>
#include <optional>
#include <tuple>

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

#include "povexport/pov_model.h"
#include "scene/camera.h"
#include "scene/vector_math.h"

namespace phong {

namespace {

Vec3 transform_point(const Mat4& m, const Vec3& p) { return Vec3(m * glm::dvec4(p, 1.0)); }

std::string number_text(double v) {
  char s[32];
  std::snprintf(s, sizeof s, "%.3g", v);
  return s;
}

// `sphere "ball"`, or `sphere` when the object has no name.
std::string describe_object(const Object& o) {
  std::string s = kind_name(o.shape);
  if (!o.name.empty()) s += " \"" + o.name + "\"";
  return s;
}
std::string describe_light(const Light& l, std::size_t k) {
  std::string s = std::string(l.type == LightType::point ? "point" : "directional") + " light " + std::to_string(k);
  if (!l.name.empty()) s += " \"" + l.name + "\"";
  return s;
}

// ---- convex polyhedra: {x : n·x ≤ d for every half-space} -------------------------------------

struct HalfSpace {
  Vec3 n;  // unit
  double d;
};
using Polyhedron = std::vector<HalfSpace>;

// n·x ≤ n·point; a zero or non-finite n adds nothing (a missing constraint only enlarges the set).
void add_half_space(Polyhedron& p, const Vec3& n, const Vec3& point) {
  if (const auto u = unit(n)) p.push_back({*u, glm::dot(*u, point)});
}

// Whether the polyhedron, every half-space moved outwards by `margin`, has a point. It must be
// bounded (callers add a bounding box): a bounded non-empty polyhedron has a vertex, where
// three of the planes with independent normals meet, so it is found among those triples. A
// vertex passes with a relative tolerance for the rounding of its solve, which again only
// errs towards "has a point".
bool has_point(const Polyhedron& p, double margin) {
  const std::size_t m = p.size();
  for (std::size_t i = 0; i < m; ++i)
    for (std::size_t j = i + 1; j < m; ++j) {
      for (std::size_t k = j + 1; k < m; ++k) {
        const Vec3 njk = glm::cross(p[j].n, p[k].n), nki = glm::cross(p[k].n, p[i].n), nij = glm::cross(p[i].n, p[j].n);
        const double det = glm::dot(p[i].n, njk);
        if (std::abs(det) < 1e-6) continue;  // (nearly) dependent normals: no well-defined vertex
        const Vec3 x = ((p[i].d + margin) * njk + (p[j].d + margin) * nki + (p[k].d + margin) * nij) / det;
        const double size = std::max({std::abs(x.x), std::abs(x.y), std::abs(x.z)});
        bool inside = std::isfinite(size);
        for (std::size_t l = 0; l < m && inside; ++l)
          inside = glm::dot(p[l].n, x) <= p[l].d + margin + 1e-8 * std::max(size, std::abs(p[l].d));
        if (inside) return true;
      }
    }
  return false;
}

// The box's six faces as half-spaces.
void add_box(Polyhedron& p, const Aabb& b) {
  for (int a = 0; a < 3; ++a) {
    Vec3 e(0);
    e[a] = 1;
    p.push_back({e, b.hi[a]});
    p.push_back({-e, -b.lo[a]});
  }
}

// The closed set of points a camera ray (of any sample of any pixel) can reach: the pyramid
// from the camera through the image's corners, or the orthographic view's prism, in front of
// the image plane.
Polyhedron view_frustum(const CameraFrame& f) {
  Polyhedron p;
  const Vec3 c = f.origin;
  add_half_space(p, -f.D, c);  // in front: D·(x − c) ≥ 0
  if (f.orthographic) {
    add_half_space(p, f.R, c + 0.5 * f.R);
    add_half_space(p, -f.R, c - 0.5 * f.R);
    add_half_space(p, f.U, c + 0.5 * f.U);
    add_half_space(p, -f.U, c - 0.5 * f.U);
    return p;
  }
  const std::array<Vec3, 4> corner = {f.D - 0.5 * f.R + 0.5 * f.U, f.D + 0.5 * f.R + 0.5 * f.U,
                                      f.D + 0.5 * f.R - 0.5 * f.U, f.D - 0.5 * f.R - 0.5 * f.U};
  for (std::size_t i = 0; i < 4; ++i) {
    Vec3 n = glm::cross(corner[i], corner[(i + 1) % 4]);
    if (glm::dot(n, f.D) > 0) n = -n;  // the view direction is inside
    add_half_space(p, n, c);
  }
  return p;
}

// A polyhedron holding every point that `box` may shadow from the light (the points P whose
// shadow ray towards the light passes through the box), or nothing when that may be any point
// (a point light within the box, or a degenerate case). For a point light at L outside the box:
// the cone from L through the box's silhouette edges, cut by the box's face planes L is beyond
// (P = L + s(Q − L) with Q in the box and s ≥ 1 lies beyond them). For a directional light
// (towards the light: u): the prism from the silhouette along −u, cut by the faces it leaves.
std::optional<Polyhedron> shadow_volume(const Aabb& box, const Light& light) {
  const bool point = light.type == LightType::point;
  const Vec3 L = light.position;
  Vec3 u(0);
  if (!point) {
    const auto d = unit(light.direction);
    if (!d) return std::nullopt;
    u = -*d;
  }
  if (point && L.x >= box.lo.x && L.x <= box.hi.x && L.y >= box.lo.y && L.y <= box.hi.y && L.z >= box.lo.z &&
      L.z <= box.hi.z)
    return std::nullopt;
  // front[a][s]: face s (0: lo, 1: hi) of axis a faces the light.
  bool front[3][2];
  for (int a = 0; a < 3; ++a) {
    front[a][0] = point ? L[a] < box.lo[a] : u[a] < 0;
    front[a][1] = point ? L[a] > box.hi[a] : u[a] > 0;
  }
  Polyhedron p;
  const Vec3 centre = box.center();
  for (int a = 0; a < 3; ++a)
    for (int b = a + 1; b < 3; ++b) {
      const int c = 3 - a - b;
      for (int sa = 0; sa < 2; ++sa)
        for (int sb = 0; sb < 2; ++sb) {
          if (front[a][sa] == front[b][sb]) continue;  // not a silhouette edge
          Vec3 e1, e2;
          e1[a] = e2[a] = sa ? box.hi[a] : box.lo[a];
          e1[b] = e2[b] = sb ? box.hi[b] : box.lo[b];
          e1[c] = box.lo[c];
          e2[c] = box.hi[c];
          const Vec3 base = point ? L : e1;
          Vec3 n = point ? glm::cross(e1 - L, e2 - L) : glm::cross(e2 - e1, u);
          const double side = glm::dot(n, centre - base);
          if (!(std::abs(side) > 1e-12 * safe_length(n) * safe_length(centre - base))) continue;
          if (side > 0) n = -n;  // the box is inside
          add_half_space(p, n, base);
        }
    }
  for (int a = 0; a < 3; ++a) {
    Vec3 e(0);
    e[a] = 1;
    if (front[a][0]) p.push_back({-e, -box.lo[a]});  // beyond the lo face: x_a ≥ lo_a
    if (front[a][1]) p.push_back({e, box.hi[a]});    // beyond the hi face: x_a ≤ hi_a
  }
  // The box itself must be inside (a check of the construction; failing it, assume anything).
  const double tolerance = 1e-9 * (safe_length(box.hi - box.lo) + safe_length(box.center()) + safe_length(L));
  for (int i = 0; i < 8; ++i) {
    const Vec3 q((i & 1) ? box.hi.x : box.lo.x, (i & 2) ? box.hi.y : box.lo.y, (i & 4) ? box.hi.z : box.lo.z);
    for (const HalfSpace& h : p)
      if (glm::dot(h.n, q) > h.d + tolerance) return std::nullopt;
  }
  return p;
}

// How many shadow volumes one call of scene_warnings() intersects with the view (each some
// 20 000 flops): beyond them, every further object out of view is assumed to shadow it.
constexpr std::size_t kMaxShadowTests = 2000;

// ---- solids --------------------------------------------------------------------------------------

// A mesh's edges each shared by exactly two triangles, vertices welded by equal positions
// (sorting, not maps: a mesh may have millions of triangles).
bool mesh_is_closed(const Mesh& m) {
  std::vector<std::uint32_t> order(m.positions.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<std::uint32_t>(i);
  const auto key = [&](std::uint32_t i) { return std::make_tuple(m.positions[i].x, m.positions[i].y, m.positions[i].z); };
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return key(a) < key(b); });
  std::vector<std::uint32_t> id(m.positions.size());
  std::uint32_t next = 0;
  for (std::size_t i = 0; i < order.size(); ++i) {
    if (i > 0 && key(order[i]) != key(order[i - 1])) ++next;
    id[order[i]] = next;
  }
  std::vector<std::uint64_t> edges;
  edges.reserve(3 * m.indices.size());
  for (const glm::ivec3& t : m.indices) {
    const std::uint32_t v[3] = {id[static_cast<std::size_t>(t.x)], id[static_cast<std::size_t>(t.y)],
                                id[static_cast<std::size_t>(t.z)]};
    if (v[0] == v[1] || v[1] == v[2] || v[2] == v[0]) continue;  // degenerate: no area, no edges
    for (int e = 0; e < 3; ++e) {
      const auto [a, b] = std::minmax(v[e], v[(e + 1) % 3]);
      edges.push_back(std::uint64_t{a} << 32 | b);
    }
  }
  if (edges.empty()) return false;
  std::sort(edges.begin(), edges.end());
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i;
    while (j < edges.size() && edges[j] == edges[i]) ++j;
    if (j - i != 2) return false;
    i = j;
  }
  return true;
}

// Whether q (object space) is inside the closed mesh: the parity of the crossings of a ray.
// A ray that passes near an edge or a vertex, or runs along a triangle, is ambiguous and
// another direction is tried; nothing when every direction is ambiguous.
std::optional<bool> inside_mesh(const Mesh& m, const Vec3& q) {
  static const Vec3 kDirections[] = {{0.5773, 0.5775, 0.5771}, {-0.2672, 0.8019, -0.5345}, {0.8728, -0.2182, 0.4364},
                                     {-0.4082, -0.4083, 0.8165}, {0.1201, -0.9702, -0.2101}};
  for (const Vec3& raw : kDirections) {
    const Vec3 dir = glm::normalize(raw);
    int crossings = 0;
    bool ambiguous = false;
    for (const glm::ivec3& t : m.indices) {
      const Vec3 a = m.positions[static_cast<std::size_t>(t.x)], b = m.positions[static_cast<std::size_t>(t.y)],
                 c = m.positions[static_cast<std::size_t>(t.z)];
      const Vec3 e1 = b - a, e2 = c - a, pv = glm::cross(dir, e2);
      const double det = glm::dot(e1, pv);
      const double scale = safe_length(e1) * safe_length(e2);
      if (!(scale > 0)) continue;  // degenerate triangle: no area
      const Vec3 s = q - a, qv = glm::cross(s, e1);
      if (std::abs(det) <= 1e-9 * scale) {  // the ray runs along the triangle's plane
        if (std::abs(glm::dot(glm::cross(e1, e2), s)) <= 1e-9 * scale * safe_length(s)) ambiguous = true;
        continue;
      }
      const double u = glm::dot(s, pv) / det, v = glm::dot(dir, qv) / det, tt = glm::dot(e2, qv) / det;
      constexpr double kEdge = 1e-9;
      if (u < -kEdge || v < -kEdge || u + v > 1 + kEdge || tt < -kEdge * safe_length(e1)) continue;
      if (u < kEdge || v < kEdge || u + v > 1 - kEdge || std::abs(tt) <= kEdge * safe_length(e1)) {
        ambiguous = true;
        break;
      }
      ++crossings;
    }
    if (!ambiguous) return crossings % 2 == 1;
  }
  return std::nullopt;
}

// Triangles the inside tests of one scene_warnings() call may visit in meshes (distance bounds
// and ray parities, each a pass over the mesh): beyond them, a point in a mesh's bounds is
// "unknown" (no warning).
constexpr std::size_t kMaxMeshTriangleVisits = 20'000'000;

struct Solids {
  const Scene& scene;
  const std::vector<Aabb>& bounds;  // pov::object_bounds of each object
  double tolerance;  // distances below this count as on the surface
  std::map<std::size_t, bool> closed_meshes;
  std::size_t mesh_visits = 0;

  bool closed(std::size_t k) {
    const Object& o = scene.objects[k];
    if (const auto* c = std::get_if<Cylinder>(&o.shape)) return !c->open;
    if (const auto* c = std::get_if<Cone>(&o.shape)) return !c->open;
    if (const auto* m = std::get_if<Mesh>(&o.shape)) {
      auto it = closed_meshes.find(k);
      if (it == closed_meshes.end()) it = closed_meshes.emplace(k, mesh_is_closed(*m)).first;
      return it->second;
    }
    return std::holds_alternative<Sphere>(o.shape) || std::holds_alternative<Box>(o.shape);
  }

  enum class Where { inside, outside, unknown };

  // Where p is with respect to the closed object k: unknown within the tolerance of its
  // surface, where a mesh's parity is ambiguous, and for objects that are not closed.
  Where where(std::size_t k, const Vec3& p) {
    const Object& o = scene.objects[k];
    const Aabb& b = bounds[k];
    if (b.empty()) return Where::unknown;
    if (glm::any(glm::lessThan(p, b.lo - Vec3(tolerance))) || glm::any(glm::greaterThan(p, b.hi + Vec3(tolerance))))
      return Where::outside;  // beyond its bounds (nothing is inside an object that is not closed either)
    if (!closed(k)) return Where::unknown;  // after the bounds: for a mesh it sorts its edges (once)
    if (const auto* m = std::get_if<Mesh>(&o.shape)) {
      // A distance bound and a parity or two: a few passes over the triangles.
      mesh_visits += 3 * m->indices.size();
      if (mesh_visits > kMaxMeshTriangleVisits) return Where::unknown;
    }
    if (!(pov::distance_lower_bound(o, p) > tolerance)) return Where::unknown;
    const Vec3 q = transform_point(glm::inverse(o.transform), p);
    const std::optional<bool> in = std::visit(
        [&](const auto& s) -> std::optional<bool> {
          using S = std::decay_t<decltype(s)>;
          if constexpr (std::is_same_v<S, Sphere>) {
            return glm::length(q - s.center) < s.radius;
          } else if constexpr (std::is_same_v<S, Box>) {
            return glm::all(glm::greaterThan(q, s.min)) && glm::all(glm::lessThan(q, s.max));
          } else if constexpr (std::is_same_v<S, Cylinder> || std::is_same_v<S, Cone>) {
            const Vec3 axis = s.cap - s.base;
            const double h = glm::length(axis);
            const double t = glm::dot(q - s.base, axis) / h;
            if (!(t > 0 && t < h)) return false;
            const double radial = glm::length(q - s.base - axis * (t / h));
            if constexpr (std::is_same_v<S, Cylinder>) {
              return radial < s.radius;
            } else {
              return radial < s.base_radius + (s.cap_radius - s.base_radius) * (t / h);
            }
          } else if constexpr (std::is_same_v<S, Mesh>) {
            return inside_mesh(s, q);
          } else {
            return std::nullopt;
          }
        },
        o.shape);
    return !in ? Where::unknown : *in ? Where::inside : Where::outside;
  }

  bool inside(std::size_t k, const Vec3& p) { return where(k, p) == Where::inside; }

  // The first closed object holding p, if any.
  std::optional<std::size_t> container(const Vec3& p) {
    for (std::size_t k = 0; k < scene.objects.size(); ++k)
      if (inside(k, p)) return k;
    return std::nullopt;
  }
};

// The plane of a plane object in world space: n·x = d, n unit.
struct WorldPlane {
  Vec3 n;
  double d;
};
WorldPlane world_plane(const Object& o, const Plane& plane) {
  const Vec3 n = glm::normalize(normal_matrix(glm::dmat3(o.transform)) * plane.normal);
  return {n, glm::dot(n, transform_point(o.transform, plane.point))};
}

// −1 or +1: the strict side of the plane every camera ray starts on; 0 when they straddle it or
// touch it.
int camera_side(const CameraFrame& f, const WorldPlane& w) {
  std::vector<Vec3> origins = {f.origin};
  if (f.orthographic)
    for (double x : {-0.5, 0.5})
      for (double y : {-0.5, 0.5}) origins.push_back(f.origin + x * f.R + y * f.U);
  int side = 0;
  for (const Vec3& o : origins) {
    const double s = glm::dot(w.n, o) - w.d;
    const int here = s > 0 ? 1 : s < 0 ? -1 : 0;
    if (here == 0 || (side != 0 && here != side)) return 0;
    side = here;
  }
  return side;
}

bool black(const Light& l) { return !(l.intensity.r > 0 || l.intensity.g > 0 || l.intensity.b > 0); }

// The median of `sorted` (ascending) without one element equal to `value`.
double median_without(const std::vector<double>& sorted, double value) {
  const std::size_t skip = static_cast<std::size_t>(std::lower_bound(sorted.begin(), sorted.end(), value) - sorted.begin());
  const auto at = [&](std::size_t i) { return sorted[i < skip ? i : i + 1]; };
  const std::size_t n = sorted.size() - 1;
  return n % 2 ? at(n / 2) : 0.5 * (at(n / 2 - 1) + at(n / 2));
}

// True if the box lies wholly outside one of the view's half-spaces (a sufficient condition
// for missing the view, at the cost of 8 corners per plane).
bool outside(const Polyhedron& view, const Aabb& b) {
  for (const HalfSpace& h : view) {
    // The corner farthest into the half-space: the one minimising n·x.
    const Vec3 nearest(h.n.x > 0 ? b.lo.x : b.hi.x, h.n.y > 0 ? b.lo.y : b.hi.y, h.n.z > 0 ? b.lo.z : b.hi.z);
    if (glm::dot(h.n, nearest) > h.d) return true;
  }
  return false;
}

}  // namespace

std::vector<SceneWarning> scene_warnings(const Scene& scene, const Output& output) {
  std::vector<SceneWarning> out;
  const std::string file = scene.source.string();
  const auto at = [&](const std::string& pointer) { return file + "#" + pointer; };
  const auto object_at = [&](std::size_t k) { return at("/objects/" + std::to_string(k)); };
  const auto light_at = [&](std::size_t k) { return at("/lights/" + std::to_string(k)); };

  const CameraFrame frame = make_camera_frame(scene.camera, output.width, output.height);
  // The scene's extent, as the exporter measures it (at the scene's own output size: an
  // orthographic view's corners are in it), for the tolerances.
  const Aabb extent = pov::scene_bounds(scene);
  const double size = std::max(2 * extent.half_diagonal(), std::numeric_limits<double>::min());
  std::vector<Aabb> bounds;
  for (const Object& o : scene.objects) bounds.push_back(pov::object_bounds(o));
  Solids solids{scene, bounds, 1e-9 * size, {}};

  // A field of view under 1°.
  if (scene.camera.type == CameraType::perspective && scene.camera.fov < kMinFovDegrees) {
    const double fov = scene.camera.fov;
    out.push_back({kWarningFovInDegrees, at("/camera/fov"),
                   "a field of view of " + number_text(fov) + "°: fov is in degrees (" + number_text(fov) +
                       " radians would be \"fov\": " + number_text(fov * 180 / M_PI) + ")"});
  }

  // The camera inside a closed object.
  const std::optional<std::size_t> camera_in = solids.container(scene.camera.position);
  if (camera_in) {
    const Object& o = scene.objects[*camera_in];
    out.push_back({kWarningCameraInside, at("/camera/position"),
                   "the camera is inside objects/" + std::to_string(*camera_in) + " (a closed " + describe_object(o) +
                       "): its rays start inside it, so the image shows only its inner surface and what "
                       "it encloses"});
  }
  // Whether every camera ray starts outside object k (the orthographic view's whole image
  // rectangle must miss its bounds).
  const auto camera_outside = [&](std::size_t k) {
    if (camera_in == k) return false;
    if (!frame.orthographic) return solids.where(k, frame.origin) == Solids::Where::outside;
    Aabb view;
    for (double x : {-0.5, 0.5})
      for (double y : {-0.5, 0.5}) view.grow(frame.origin + x * frame.R + y * frame.U);
    const Aabb& b = bounds[k];
    const Vec3 gap(solids.tolerance);
    return glm::any(glm::lessThan(view.hi + gap, b.lo)) || glm::any(glm::greaterThan(view.lo - gap, b.hi));
  };

  // A shadow-casting point light inside a closed object the camera is outside of: its shadow
  // rays are blocked everywhere outside the object, and the camera sees nothing inside it.
  std::vector<bool> light_reported(scene.lights.size(), false);
  for (std::size_t i = 0; i < scene.lights.size(); ++i) {
    const Light& l = scene.lights[i];
    if (l.type != LightType::point || !l.shadows) continue;
    for (std::size_t k = 0; k < scene.objects.size(); ++k) {
      if (!solids.inside(k, l.position) || !camera_outside(k)) continue;
      out.push_back({kWarningLightInside, light_at(i),
                     describe_light(l, i) + " is inside objects/" + std::to_string(k) + " (a closed " +
                         describe_object(scene.objects[k]) +
                         ") and casts shadows: it lights only that object's inside, which the camera, outside it, "
                         "never sees, so it adds nothing to the image (\"shadows\": false lets it shine through)"});
      light_reported[i] = true;
      break;
    }
  }

  // Lights whose contribution is zero at every point the camera can see.
  for (std::size_t i = 0; i < scene.lights.size(); ++i) {
    const Light& l = scene.lights[i];
    if (light_reported[i]) continue;
    std::string why;
    if (black(l)) {
      why = "its intensity is 0";
    } else if (const auto* w = std::get_if<Windowed>(&l.attenuation); w && l.type == LightType::point) {
      // An object reaches it if its surface may come within the radius: its bounds must (the
      // distance to the box bounds the distance to the surface from below); then the
      // surface's distance bound decides, but for meshes, whose bound visits every triangle.
      bool reaches = false;
      for (std::size_t k = 0; k < scene.objects.size() && !reaches; ++k) {
        const Object& o = scene.objects[k];
        if (!bounds[k].empty()) {
          const Vec3 nearest = glm::clamp(l.position, bounds[k].lo, bounds[k].hi);
          if (!(safe_length(nearest - l.position) < w->radius)) continue;
          if (std::holds_alternative<Mesh>(o.shape)) {
            reaches = true;
            continue;
          }
        }
        reaches = pov::distance_lower_bound(o, l.position) < w->radius;
      }
      if (!reaches)
        why = "no object comes within its windowed attenuation's radius (" + number_text(w->radius) +
              "), beyond which it adds exactly 0";
    }
    if (why.empty() && l.shadows) {
      // An infinite plane between the camera and the light: the camera sees only the plane's
      // camera side (where N·L < 0) and points on that side, whose shadow rays cross the plane.
      for (std::size_t k = 0; k < scene.objects.size() && why.empty(); ++k) {
        const auto* plane = std::get_if<Plane>(&scene.objects[k].shape);
        if (!plane) continue;
        const WorldPlane wp = world_plane(scene.objects[k], *plane);
        const int cam = camera_side(frame, wp);
        if (cam == 0) continue;
        const double light_side = l.type == LightType::point ? glm::dot(wp.n, l.position) - wp.d
                                                             : -glm::dot(wp.n, l.direction);
        if (light_side * cam < 0)
          why = std::string(l.type == LightType::point ? "it is" : "it shines from") +
                " on the far side of objects/" + std::to_string(k) + " (" + describe_object(scene.objects[k]) +
                ") from the camera and casts shadows, so every point the camera sees faces away from it or is "
                "in that plane's shadow";
      }
    }
    if (!why.empty())
      out.push_back({kWarningLightAddsNothing, light_at(i), describe_light(l, i) + " adds nothing to the image: " + why});
  }

  // Objects no camera ray can reach and whose shadows cannot fall in the view.
  Polyhedron view = view_frustum(frame);
  for (HalfSpace& h : view) h.d += 1e-6 * size;  // loosened, as has_point loosens
  Polyhedron frustum = view_frustum(frame);
  std::size_t shadow_tests = 0;
  Aabb far_box;  // bounds every polyhedron: 10^9 scene extents around the scene
  far_box.grow(extent.center() - Vec3(1e9 * size));
  far_box.grow(extent.center() + Vec3(1e9 * size));
  add_box(frustum, far_box);
  const double margin = 1e-6 * size;
  for (std::size_t k = 0; k < scene.objects.size(); ++k) {
    const Object& o = scene.objects[k];
    bool affects = false;
    if (const auto* plane = std::get_if<Plane>(&o.shape)) {
      const WorldPlane wp = world_plane(o, *plane);
      Polyhedron below = frustum, above = frustum;
      below.push_back({wp.n, wp.d});
      above.push_back({-wp.n, -wp.d});
      const bool b = has_point(below, margin), a = has_point(above, margin);
      if (a == b) continue;  // the view meets the plane (or, degenerate, neither side: assume it does)
      const double view_side = a ? 1 : -1;
      for (const Light& l : scene.lights) {
        if (!l.shadows || black(l)) continue;
        const double s = l.type == LightType::point ? glm::dot(wp.n, l.position) - wp.d : -glm::dot(wp.n, l.direction);
        // Shadow rays from the view's side cross the plane unless the light is on that side.
        if (l.type == LightType::point ? !(s * view_side > 0) : s * view_side < 0) affects = true;
      }
    } else {
      const Aabb& b = bounds[k];
      if (b.empty()) continue;
      if (!outside(view, b)) continue;
      for (const Light& l : scene.lights) {
        if (!l.shadows || black(l) || affects) continue;
        std::optional<Polyhedron> shadow = shadow_volume(b, l);
        if (++shadow_tests > kMaxShadowTests) shadow.reset();  // the budget is spent: assume it shadows
        if (!shadow) {
          affects = true;
          continue;
        }
        Polyhedron p = frustum;
        p.insert(p.end(), shadow->begin(), shadow->end());
        affects = has_point(p, margin);
      }
    }
    if (!affects)
      out.push_back({kWarningObjectUnseen, object_at(k),
                     describe_object(o) + " cannot affect any pixel: it lies outside the camera's view and casts no "
                                          "shadow into it"});
  }

  // Meshes far bigger or smaller than the rest of the scene: mixed units.
  std::vector<double> diagonals(scene.objects.size(), 0), sorted;
  for (std::size_t k = 0; k < scene.objects.size(); ++k) {
    diagonals[k] = 2 * bounds[k].half_diagonal();
    if (diagonals[k] > 0) sorted.push_back(diagonals[k]);
  }
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t k = 0; k < scene.objects.size(); ++k) {
    if (!std::holds_alternative<Mesh>(scene.objects[k].shape) || !(diagonals[k] > 0)) continue;
    const std::size_t others = sorted.size() - 1;
    double reference = 0;
    std::string against;
    if (others > 0) {
      reference = median_without(sorted, diagonals[k]);
      against = others == 1 ? "the scene's other object (bounding-box diagonal " + number_text(reference) + ")"
                            : "the scene's other objects (median bounding-box diagonal " + number_text(reference) + ")";
    } else if (scene.camera.type == CameraType::perspective) {
      reference = glm::length(bounds[k].center() - scene.camera.position);
      against = "its distance from the camera (" + number_text(reference) + ")";
    } else {
      reference = scene.camera.height;
      against = "the orthographic view's height (" + number_text(reference) + ")";
    }
    if (!(reference > 0)) continue;
    const double ratio = diagonals[k] / reference;
    if (ratio < kMeshScaleRatio && ratio > 1 / kMeshScaleRatio) continue;
    const auto& mesh = std::get<Mesh>(scene.objects[k].shape);
    const std::string what = mesh.file.empty() ? "mesh" : "mesh " + mesh.file.filename().string();
    out.push_back({kWarningMeshScale, object_at(k),
                   what + " has a bounding-box diagonal of " + number_text(diagonals[k]) + ", " +
                       number_text(ratio >= 1 ? ratio : 1 / ratio) + "× " + (ratio >= 1 ? "larger" : "smaller") +
                       " than " + against + ": is it in other units (e.g. millimetres in a scene in metres)? "
                       "A \"scale\" transform fixes it"});
  }
  return out;
}

}  // namespace phong
