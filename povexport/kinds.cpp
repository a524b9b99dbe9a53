// The exporter's table of object kinds: one row, Kind<S>, per alternative of scene.h's Shape,
// each with every conversion the exporter needs of that kind, side by side:
//   bounds(shape, object)          world-space box (the extent that decides the rescale);
//   distance(shape, object, p)     lower bound on the distance from p to the surface;
//   convert(shape, scale)          the POV-Ray shape in POV units (and its frame, kinds.h);
//   exported(shape)                whether it is written at all;
//   check(shape, scale, where, e)  what POV-Ray cannot take;
//   describe(shape, context)       its lines of the fidelity report, per object;
//   describe_kind(fidelity)        the lines for the kind, once per scene that has it.
// The functions at the end visit the Shape and call the row: a kind without its row is an
// incomplete type there, a compile error. All rows live in this one file so the table reads as
// one; their geometry is in geometry.cpp.
#include "povexport/kinds.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <type_traits>

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

#include "povexport/geometry.h"
#include "povexport/pov_math.h"
#include "scene/camera.h"
#include "scene/text.h"
#include "scene/vector_math.h"

namespace phong::pov {

namespace {

// What a row's describe() sees of its object.
struct ObjectContext {
  const Scene& scene;
  const ScenePlan& plan;
  const Object& object;
  std::string name;  // "object 3 (cylinder)"
  Fidelity& fidelity;
};

// The distance bound of a shape given in object space: world distances are at least
// object-space distances divided by ‖A⁻¹‖, A the transform's linear part.
template <typename F>
double in_object_space(const Object& object, const Vec3& point, F object_distance) {
  Vec3 q = point;
  double factor = 1;
  if (!is_identity(object.transform)) {
    q = transform_point(glm::inverse(object.transform), point);
    factor = 1 / spectral_norm_upper_bound(glm::inverse(glm::dmat3(object.transform)));
  }
  return object_distance(q) * factor;
}

// The eight corners of an object-space box, mapped by the transform.
Aabb transformed_box(const Mat4& m, const Vec3& lo, const Vec3& hi) {
  Aabb b;
  for (int i = 0; i < 8; ++i)
    grow_finite(b, transform_point(m, Vec3((i & 1) ? hi.x : lo.x, (i & 2) ? hi.y : lo.y, (i & 4) ? hi.z : lo.z)));
  return b;
}

// ---- the frame of the kinds POV-Ray builds its own coordinate system for -------------------

// POV-Ray maps a cylinder, cone or disc onto its unit shape along z (Compute_Coordinate_Transform)
// and, when the unit axis (the disc's normal) has |z| > 1 − 1e-10, sets it to exactly ±z: an axis
// within about 1.4e-5 rad of z would turn onto z. Such a shape is written with its axes
// permuted, written (x, y, z) = object (z, x, y), which takes its axis far from z (|z| then
// below 1.5e-3); the frame's permutation puts it back. The margin, 1e-6 instead of 1e-10,
// keeps the test clear of any rounding difference.
constexpr double snap_margin = 1e-6;
bool near_z(const Vec3& unit_axis) { return std::abs(unit_axis.z) > 1 - snap_margin; }

// POV-Ray rejects a cylinder or cone whose axis is shorter than 1e-10 in the numbers written
// (Cone::Compute_Cone_Data): a shape that comes close is written 2^e times larger, the frame
// shrinking it back, with e the smallest that puts the axis at least 1e3 times above that. (Its
// unit shape, and so everything POV-Ray computes there, is the same at any size.)
constexpr double pov_length_floor = 1e3 * pov_epsilon;

// The smallest e >= 0 with length·2^e >= pov_length_floor; a huge value for a length of 0.
int clearing_exponent(double length) {
  if (!(length > 0)) return 1 << 20;
  int e = 0;
  while (e < (1 << 20) && std::ldexp(length, e) < pov_length_floor) ++e;
  return e;
}

// The largest e for which numbers up to `largest` stay far from overflow once written × 2^e.
int largest_exponent(double largest) {
  if (!(largest > 0) || !std::isfinite(largest)) return 0;
  int e = 0;
  std::frexp(largest, &e);  // largest < 2^e
  return std::max(0, 990 - e);
}

struct Frame {
  bool permuted = false;  // written (x, y, z) = object (z, x, y)
  int exponent = 0;       // written = object × 2^exponent
  bool identity() const { return !permuted && exponent == 0; }
};

Vec3 written_point(const Frame& f, Vec3 p, double scale) {
  p *= scale;
  if (f.permuted) p = Vec3(p.z, p.x, p.y);
  return Vec3(std::ldexp(p.x, f.exponent), std::ldexp(p.y, f.exponent), std::ldexp(p.z, f.exponent));
}
Vec3 written_direction(const Frame& f, const Vec3& n) { return f.permuted ? Vec3(n.z, n.x, n.y) : n; }
double written_length(const Frame& f, double r, double scale) { return std::ldexp(r * scale, f.exponent); }

// object = F · written: F's column c is the object axis that written axis c is, × 2^-exponent.
std::optional<Mat4> frame_matrix(const Frame& f) {
  if (f.identity()) return std::nullopt;
  const double k = std::ldexp(1.0, -f.exponent);
  Mat4 m(1.0);
  for (int c = 0; c < 3; ++c) {
    m[c] = glm::dvec4(0.0);
    m[c][f.permuted ? (c + 2) % 3 : c] = k;
  }
  return m;
}

double largest_coordinate(std::initializer_list<Vec3> points, double scale) {
  double m = 0;
  for (const Vec3& p : points) m = std::max({m, std::abs(p.x * scale), std::abs(p.y * scale), std::abs(p.z * scale)});
  return m;
}

// The frame of a cylinder or cone, and whether its axis can be made long enough for POV-Ray.
struct AxisFrame {
  Frame frame;
  bool axis_clear = true;
};
AxisFrame axis_frame(const Vec3& base, const Vec3& cap, double radius, double scale) {
  AxisFrame a;
  if (const std::optional<Vec3> u = unit(cap - base)) a.frame.permuted = near_z(*u);
  const int e = clearing_exponent(safe_length(cap - base) * scale);
  a.axis_clear = e <= largest_exponent(std::max(largest_coordinate({base, cap}, scale), radius * scale));
  a.frame.exponent = a.axis_clear ? e : 0;
  return a;
}

// POV-Ray draws a cone as a cylinder when its written radii differ by less than 1e-10, or when
// (r_big − r_small)²/r_big is below 1e-10 (Cone::Compute_Cone_Data). Writing it larger would
// not help: its bounding box, float32 in unit-cone coordinates z ∈ [r_small/r_big, 1], would
// then lose the cone (see Kind<Cone>::describe).
bool drawn_as_cylinder(double r0, double r1) {
  const double delta = std::abs(r0 - r1), big = std::max(r0, r1);
  return delta > 0 && (delta < pov_epsilon || delta * (delta / big) < pov_epsilon);
}

std::string frame_text(const Frame& f) {
  std::string why;
  if (f.permuted) why = "written with its axes permuted (its axis, a disc's normal, lies within 1e-6 of z, which POV-Ray would snap onto z)";
  if (f.exponent != 0)
    why += (why.empty() ? "written " : ", and ") + std::string("at 2^") + std::to_string(f.exponent) +
           " times its size (POV-Ray rejects an axis below 1e-10)";
  return why + "; the matrix undoes it exactly (a permutation and a power of two)";
}

// ---- the table -------------------------------------------------------------------------------

template <typename S>
struct Kind;  // a kind of Shape without its row here is a compile error in the visits below

template <>
struct Kind<Sphere> {
  static Aabb bounds(const Sphere& s, const Object& o) {
    return transformed_box(o.transform, s.center - Vec3(s.radius), s.center + Vec3(s.radius));
  }
  static double distance(const Sphere& s, const Object& o, const Vec3& p) {
    return in_object_space(o, p, [&](const Vec3& q) { return std::abs(glm::length(q - s.center) - s.radius); });
  }
  static ConvertedShape convert(const Sphere& s, double scale) { return {PovSphere{s.center * scale, s.radius * scale}, {}}; }
  static bool exported(const Sphere&) { return true; }
  static void check(const Sphere&, double, const std::string&, const ErrorSink&) {}
  static void describe(const Sphere&, ObjectContext&) {}
  static void describe_kind(Fidelity&) {}  // in the general grazing line (describe_fidelity)
};

template <>
struct Kind<Plane> {
  // The world plane: unit normal (the inverse transpose maps normals) and a point.
  static void world_plane(const Plane& plane, const Mat4& transform, Vec3& normal, Vec3& point) {
    const glm::dmat3 a(transform);
    normal = glm::normalize(normal_matrix(a) * plane.normal);
    point = transform_point(transform, plane.point);
  }
  static Aabb bounds(const Plane&, const Object&) { return {}; }
  static double distance(const Plane& s, const Object& o, const Vec3& p) {
    Vec3 n, q;
    world_plane(s, o.transform, n, q);
    return std::abs(glm::dot(n, p - q));
  }
  // plane { N, d } is N·p = d with N normalised but d not divided by |N|: give both exactly.
  static ConvertedShape convert(const Plane& p, double scale) {
    const Vec3 n = glm::normalize(p.normal);
    return {PovPlane{n, glm::dot(n, p.point) * scale}, {}};
  }
  static bool exported(const Plane&) { return true; }
  static void check(const Plane&, double, const std::string&, const ErrorSink&) {}

  // Largest distance along any camera ray at which it meets the plane (inf if the horizon is in
  // view, 0 if no ray meets it), in scene units.
  static double max_hit_distance(const Scene& scene, const Plane& plane, const Mat4& transform) {
    const CameraFrame f = make_camera_frame(scene.camera, scene.output.width, scene.output.height);
    Vec3 n, p;
    world_plane(plane, transform, n, p);
    double worst = 0;
    if (f.orthographic) {
      const double nd = glm::dot(n, glm::normalize(f.D));
      if (nd == 0) return 0;
      for (double x : {-0.5, 0.5})
        for (double y : {-0.5, 0.5}) worst = std::max(worst, glm::dot(n, p - (f.origin + x * f.R + y * f.U)) / nd);
      return worst;
    }
    const double h = glm::dot(n, p - f.origin);
    double min_nw = inf, max_w = 0;
    int positive = 0, negative = 0;
    for (double x : {-0.5, 0.5})
      for (double y : {-0.5, 0.5}) {
        const Vec3 w = f.D + x * f.R + y * f.U;
        const double nw = glm::dot(n, w);
        positive += nw > 0;
        negative += nw < 0;
        min_nw = std::min(min_nw, std::abs(nw));
        max_w = std::max(max_w, glm::length(w));
      }
    if (positive != 4 && negative != 4) return inf;  // the horizon is in view
    if ((positive == 4) != (h > 0)) return 0;        // the plane is behind every ray
    return std::abs(h) * max_w / min_nw;
  }
  static void describe(const Plane& plane, ObjectContext& c) {
    const double s = c.plan.scale;
    const double t = max_hit_distance(c.scene, plane, c.object.transform);
    if (t * s >= pov_max_distance)
      c.fidelity.approximations.push_back(
          {c.name + ": POV-Ray drops hits beyond 1e7 POV units (" + format_number(pov_max_distance / s) + " scene units)",
           std::isinf(t) ? std::string("the horizon is in view: pixels near it may show the background instead of the plane")
                         : "camera rays meet it up to " + format_number(t) + " scene units away"});
  }
  static void describe_kind(Fidelity&) {}
};

template <>
struct Kind<Box> {
  static Aabb bounds(const Box& b, const Object& o) { return transformed_box(o.transform, b.min, b.max); }
  static double distance(const Box& b, const Object& o, const Vec3& p) {
    return in_object_space(o, p, [&](const Vec3& q) { return point_box_surface_distance(q, b.min, b.max); });
  }
  static ConvertedShape convert(const Box& b, double scale) { return {PovBox{b.min * scale, b.max * scale}, {}}; }
  static bool exported(const Box&) { return true; }
  static void check(const Box&, double, const std::string&, const ErrorSink&) {}
  static void describe(const Box&, ObjectContext&) {}
  static void describe_kind(Fidelity&) {}
};

template <>
struct Kind<Triangle> {
  static Aabb bounds(const Triangle& t, const Object& o) {
    Aabb b;
    for (const Vec3& v : t.vertices) grow_finite(b, transform_point(o.transform, v));
    return b;
  }
  static double distance(const Triangle& t, const Object& o, const Vec3& p) {
    return in_object_space(o, p, [&](const Vec3& q) { return point_triangle_distance(q, t.vertices[0], t.vertices[1], t.vertices[2]); });
  }
  static ConvertedShape convert(const Triangle& t, double scale) {
    return {PovTriangle{{t.vertices[0] * scale, t.vertices[1] * scale, t.vertices[2] * scale}}, {}};
  }
  static bool exported(const Triangle&) { return true; }
  static void check(const Triangle&, double, const std::string&, const ErrorSink&) {}
  static void describe(const Triangle&, ObjectContext&) {}
  static void describe_kind(Fidelity&) {}
};

template <>
struct Kind<Mesh> {
  static Aabb bounds(const Mesh& m, const Object& o) {
    Aabb b;
    for (const Vec3& v : m.positions) grow_finite(b, transform_point(o.transform, v));
    return b;
  }
  static double distance(const Mesh& mesh, const Object& o, const Vec3& p) {
    return in_object_space(o, p, [&](const Vec3& q) {
      double d = inf;
      const auto n = static_cast<int>(mesh.positions.size());
      for (const glm::ivec3& f : mesh.indices) {
        if (f.x < 0 || f.y < 0 || f.z < 0 || f.x >= n || f.y >= n || f.z >= n) continue;
        d = std::min(d, point_triangle_distance(q, mesh.positions[static_cast<std::size_t>(f.x)],
                                                mesh.positions[static_cast<std::size_t>(f.y)],
                                                mesh.positions[static_cast<std::size_t>(f.z)]));
      }
      return d;
    });
  }
  static ConvertedShape convert(const Mesh& m, double scale) {
    PovMesh2 mesh;
    mesh.vertices.reserve(m.positions.size());
    for (const Vec3& v : m.positions) mesh.vertices.push_back(v * scale);
    mesh.normals = m.normals;
    mesh.faces = m.indices;
    return {std::move(mesh), {}};
  }
  static bool exported(const Mesh& m) { return !m.indices.empty(); }
  static void check(const Mesh& mesh, double, const std::string& where, const ErrorSink& error) {
    const auto n = static_cast<int>(mesh.positions.size());
    if (!mesh.normals.empty() && mesh.normals.size() != mesh.positions.size()) error(where + "/normals", "expected one normal per position");
    for (std::size_t t = 0; t < mesh.indices.size(); ++t) {
      const glm::ivec3& f = mesh.indices[t];
      if (f.x < 0 || f.y < 0 || f.z < 0 || f.x >= n || f.y >= n || f.z >= n) {
        error(where + "/indices/" + std::to_string(t), "vertex index out of range");
        break;
      }
    }
  }
  static void describe(const Mesh& mesh, ObjectContext& c) {
    auto& exact = c.fidelity.exact;
    auto& approx = c.fidelity.approximations;
    if (mesh.indices.empty()) {
      exact.push_back(c.name + ": no triangles, not exported (it is invisible in both)");
      return;
    }
    double max_coord = 0;
    for (const Vec3& v : mesh.positions) max_coord = std::max({max_coord, std::abs(v.x), std::abs(v.y), std::abs(v.z)});
    approx.push_back({c.name + ": mesh2 stores vertices" + std::string(mesh.normals.empty() ? "" : " and normals") + " in float32",
                      "vertex error <= 2^-24 * " + format_number(max_coord) + " = " + format_number(max_coord * float32_rel) +
                          " scene units (object space); normals relative 6e-8"});
    if (mesh.normals.empty()) return;
    exact.push_back(c.name + ": mesh2 normal_vectors, normalised barycentric interpolation of the unit vertex normals");
    // POV-Ray flat-shades a triangle whose three normals differ by squared distance <= 1e-10.
    // Ours interpolates them; the interpolated normal lies in the cone of the three, so its angle
    // to the face normal is at most the largest vertex normal's.
    int flat = 0;
    double worst = 0;
    for (const glm::ivec3& f : mesh.indices) {
      const auto at = [&](int v) { return static_cast<std::size_t>(v); };
      if (f.x < 0 || f.y < 0 || f.z < 0 || at(f.x) >= mesh.normals.size() || at(f.y) >= mesh.normals.size() ||
          at(f.z) >= mesh.normals.size())
        continue;
      const Vec3 n1 = mesh.normals[at(f.x)], n2 = mesh.normals[at(f.y)], n3 = mesh.normals[at(f.z)];
      const Vec3 d1 = n1 - n2, d2 = n1 - n3;
      if (glm::dot(d1, d1) > pov_epsilon || glm::dot(d2, d2) > pov_epsilon) continue;
      const Vec3 g = glm::cross(mesh.positions[at(f.z)] - mesh.positions[at(f.x)], mesh.positions[at(f.y)] - mesh.positions[at(f.x)]);
      if (glm::length(g) == 0) continue;
      ++flat;
      for (const Vec3& n : {n1, n2, n3}) {
        const double angle = std::atan2(glm::length(glm::cross(g, n)), std::abs(glm::dot(g, n)));
        worst = std::max(worst, angle);
      }
    }
    if (flat > 0 && worst > 1e-7)
      approx.push_back({c.name + ": " + std::to_string(flat) + " triangles have three vertex normals within 1e-5 of each other; "
                                                               "POV-Ray shades them with the face normal",
                        "shading normal differs by <= " + format_number(worst) + " rad"});
  }
  static void describe_kind(Fidelity&) {}
};

// Cylinders and cones share POV-Ray's Cone object (cones.cpp): its unit shape is x² + y² = 1
// (cylinder) or x² + y² = z² (cone), z ∈ [small/large radius, 1], closed by discs unless `open`.
// The lateral surface and the end discs are those of the scene's shape; its normals are the
// gradients, face-forwarded as ours.
void describe_end_discs(Fidelity& fid, const char* kind) {
  fid.approximations.push_back({std::string("grazing rays on ") + kind + " end discs: POV-Ray tests them only for rays more than "
                                                                         "1e-10 rad from their plane (in its unit shape's coordinates)",
                                "only rays that graze an end disc's plane"});
}

void describe_axial(const char* sdl, const AxisFrame& a, ObjectContext& c) {
  std::string line = c.name + ": POV-Ray's " + sdl + ", the same surface";
  if (!a.frame.identity()) line += "; " + frame_text(a.frame);
  c.fidelity.exact.push_back(line);
}

template <>
struct Kind<Cylinder> {
  static AxisFrame frame(const Cylinder& s, double scale) { return axis_frame(s.base, s.cap, s.radius, scale); }
  static Aabb bounds(const Cylinder& s, const Object& o) {
    const Vec3 u = glm::normalize(s.cap - s.base);
    Aabb b;
    grow_by_disc(b, o.transform, s.base, u, s.radius);
    grow_by_disc(b, o.transform, s.cap, u, s.radius);
    return b;
  }
  static double distance(const Cylinder& s, const Object& o, const Vec3& p) {
    return in_object_space(o, p, [&](const Vec3& q) {
      const double h = glm::length(s.cap - s.base);
      const Meridian m = to_meridian(q, s.base, (s.cap - s.base) / h);
      double d = meridian_segment_distance(m, 0, s.radius, h, s.radius);
      if (!s.open) d = std::min({d, meridian_segment_distance(m, 0, 0, 0, s.radius), meridian_segment_distance(m, h, 0, h, s.radius)});
      return d;
    });
  }
  static ConvertedShape convert(const Cylinder& s, double scale) {
    const Frame f = frame(s, scale).frame;
    return {PovCylinder{written_point(f, s.base, scale), written_point(f, s.cap, scale), written_length(f, s.radius, scale), s.open},
            frame_matrix(f)};
  }
  static bool exported(const Cylinder&) { return true; }
  static void check(const Cylinder& s, double scale, const std::string& where, const ErrorSink& error) {
    if (!frame(s, scale).axis_clear)
      error(where + "/cap", "the axis is too short for POV-Ray (it rejects a cylinder whose axis is below 1e-10 POV units)");
  }
  static void describe(const Cylinder& s, ObjectContext& c) {
    describe_axial(s.open ? "cylinder { base, cap, radius open }" : "cylinder { base, cap, radius }", frame(s, c.plan.scale), c);
  }
  // POV-Ray skips the lateral surface for rays within 1e-5 rad of its unit cylinder's axis
  // (x² + y² of the unit direction <= 1e-10): over the unit length such a ray moves at most
  // 1e-5 of the radius away from the axis, so it can meet the lateral surface only that close.
  static void describe_kind(Fidelity& fid) {
    fid.approximations.push_back({"grazing rays on cylinders: POV-Ray tests the lateral surface only for rays more than 1e-5 rad "
                                  "from the axis (in its unit cylinder's coordinates)",
                                  "only rays that run nearly along the axis within about 1e-5 x the radius of the lateral surface"});
    describe_end_discs(fid, "cylinder");
  }
};

template <>
struct Kind<Cone> {
  static AxisFrame frame(const Cone& s, double scale) {
    return axis_frame(s.base, s.cap, std::max(s.base_radius, s.cap_radius), scale);
  }
  static Aabb bounds(const Cone& s, const Object& o) {
    const Vec3 u = glm::normalize(s.cap - s.base);
    Aabb b;
    grow_by_disc(b, o.transform, s.base, u, s.base_radius);
    grow_by_disc(b, o.transform, s.cap, u, s.cap_radius);
    return b;
  }
  static double distance(const Cone& s, const Object& o, const Vec3& p) {
    return in_object_space(o, p, [&](const Vec3& q) {
      const double h = glm::length(s.cap - s.base);
      const Meridian m = to_meridian(q, s.base, (s.cap - s.base) / h);
      double d = meridian_segment_distance(m, 0, s.base_radius, h, s.cap_radius);
      if (!s.open)
        d = std::min({d, meridian_segment_distance(m, 0, 0, 0, s.base_radius), meridian_segment_distance(m, h, 0, h, s.cap_radius)});
      return d;
    });
  }
  // POV-Ray swaps the ends itself when the first radius is the smaller (the larger end becomes
  // its unit cone's top), which moves nothing; a zero radius at either end is its apex.
  static ConvertedShape convert(const Cone& s, double scale) {
    const Frame f = frame(s, scale).frame;
    return {PovCone{written_point(f, s.base, scale), written_length(f, s.base_radius, scale), written_point(f, s.cap, scale),
                    written_length(f, s.cap_radius, scale), s.open},
            frame_matrix(f)};
  }
  static bool exported(const Cone&) { return true; }
  static void check(const Cone& s, double scale, const std::string& where, const ErrorSink& error) {
    if (!frame(s, scale).axis_clear)
      error(where + "/cap", "the axis is too short for POV-Ray (it rejects a cone whose axis is below 1e-10 POV units)");
  }
  static void describe(const Cone& s, ObjectContext& c) {
    const AxisFrame a = frame(s, c.plan.scale);
    describe_axial(s.open ? "cone { base, base_radius, cap, cap_radius open }" : "cone { base, base_radius, cap, cap_radius }", a, c);
    const double r0 = std::ldexp(s.base_radius * c.plan.scale, a.frame.exponent);
    const double r1 = std::ldexp(s.cap_radius * c.plan.scale, a.frame.exponent);
    const double delta = std::abs(s.base_radius - s.cap_radius), big = std::max(s.base_radius, s.cap_radius);
    if (drawn_as_cylinder(r0, r1)) {
      c.fidelity.approximations.push_back(
          {c.name + ": its radii are so close that POV-Ray draws a cylinder of one of them",
           "the surface moves by <= " + format_number(delta) + " scene units (the difference of the radii)"});
    } else if (std::min(s.base_radius, s.cap_radius) > 0) {
      // The unit cone's z range [r_small/r_big, 1] is stored in float32, each end within 2^-24
      // of its value; a unit of that z is the distance from the apex to the large end,
      // len·r_big/Δr.
      const double apex_distance = glm::length(s.cap - s.base) * big / delta;
      c.fidelity.approximations.push_back(
          {c.name + ": POV-Ray's bounding box of a frustum is float32 in its unit cone's coordinates",
           "it may cut <= 2^-24 x " + format_number(apex_distance) + " = " + format_number(apex_distance * float32_rel) +
               " scene units (object space) off either end"});
    }
  }
  // POV-Ray solves the lateral quadratic as a linear equation where its leading coefficient is
  // below 1e-10 (a ray nearly parallel to a generator of its unit cone), keeping the near root;
  // the far one is then beyond the cone unless the ray passes within about 1e-10 of the apex.
  static void describe_kind(Fidelity& fid) {
    fid.approximations.push_back({"rays nearly parallel to a cone's generator: POV-Ray keeps one root of the lateral quadratic "
                                  "where its leading coefficient is below 1e-10",
                                  "only rays within about 1e-10 (unit cone coordinates) of the apex"});
    describe_end_discs(fid, "cone");
  }
};

template <>
struct Kind<Disc> {
  static Frame frame(const Disc& s) { return Frame{near_z(s.normal), 0}; }
  static Aabb bounds(const Disc& s, const Object& o) {
    Aabb b;
    grow_by_disc(b, o.transform, s.center, s.normal, s.radius);
    return b;
  }
  static double distance(const Disc& s, const Object& o, const Vec3& p) {
    return in_object_space(o, p, [&](const Vec3& q) {
      return meridian_segment_distance(to_meridian(q, s.center, s.normal), 0, s.hole_radius, 0, s.radius);
    });
  }
  // POV-Ray normalises the normal and keeps the hole's boundary (hole_radius <= r <= radius);
  // the unit normal of the scene is written as it is.
  static ConvertedShape convert(const Disc& s, double scale) {
    const Frame f = frame(s);
    return {PovDisc{written_point(f, s.center, scale), written_direction(f, s.normal), written_length(f, s.radius, scale),
                    written_length(f, s.hole_radius, scale)},
            frame_matrix(f)};
  }
  static bool exported(const Disc&) { return true; }
  static void check(const Disc&, double, const std::string&, const ErrorSink&) {}
  static void describe(const Disc& s, ObjectContext& c) {
    std::string line = c.name + ": POV-Ray's disc { center, normal, radius" + (s.hole_radius > 0 ? ", hole_radius }" : " }") +
                       ", the same annulus, boundaries included";
    if (!frame(s).identity()) line += "; " + frame_text(frame(s));
    c.fidelity.exact.push_back(line);
  }
  static void describe_kind(Fidelity& fid) {
    fid.approximations.push_back({"grazing rays on discs: POV-Ray needs abs(N.D) > 1e-10, as for planes",
                                  "only rays within 1e-10 rad of a disc's plane"});
  }
};

template <typename S>
using KindOf = Kind<std::decay_t<S>>;

}  // namespace

// ---- the visits ------------------------------------------------------------------------------

Aabb object_bounds(const Object& object) {
  return std::visit([&](const auto& s) { return KindOf<decltype(s)>::bounds(s, object); }, object.shape);
}

double distance_lower_bound(const Object& object, const Vec3& point) {
  return std::visit([&](const auto& s) { return KindOf<decltype(s)>::distance(s, object, point); }, object.shape);
}

ConvertedShape convert_shape(const Object& object, double scale) {
  return std::visit([&](const auto& s) { return KindOf<decltype(s)>::convert(s, scale); }, object.shape);
}

bool is_exported(const Object& object) {
  return std::visit([](const auto& s) { return KindOf<decltype(s)>::exported(s); }, object.shape);
}

void check_shape(const Object& object, int index, double scale, const ErrorSink& error) {
  const std::string where = object_origin(index);
  std::visit([&](const auto& s) { KindOf<decltype(s)>::check(s, scale, where, error); }, object.shape);
}

void describe_shape(const Scene& scene, const ScenePlan& plan, int index, Fidelity& fidelity) {
  const Object& object = scene.objects[static_cast<std::size_t>(index)];
  ObjectContext c{scene, plan, object, "object " + std::to_string(index) + " (" + kind_name(object.shape) + ")", fidelity};
  std::visit([&](const auto& s) { KindOf<decltype(s)>::describe(s, c); }, object.shape);
}

void describe_kinds(const Scene& scene, Fidelity& fidelity) {
  std::set<std::size_t> seen;
  for (const Object& object : scene.objects)
    if (seen.insert(object.shape.index()).second)
      std::visit([&](const auto& s) { KindOf<decltype(s)>::describe_kind(fidelity); }, object.shape);
}

Mat4 pov_matrix(const Mat4& transform, const std::optional<Mat4>& frame, double scale) {
  Mat4 m = scaled_matrix(transform, scale);
  if (!frame) return m;
  // Each column of the frame has one non-zero entry, a power of two: every entry of the product
  // is one product by a power of two, exact.
  const Mat4 t = m;
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r)
      if ((*frame)[c][r] != 0) m[c] = t[r] * (*frame)[c][r];
  return m;
}

}  // namespace phong::pov
