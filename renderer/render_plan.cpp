// Compiles a Scene into a RenderPlan: transforms are applied here, once, so the hot loop
// sees world-space primitives; spheres and boxes keep their cheap form wherever the
// transform allows it.
#include "renderer/render_plan.h"
#include "scene/huge_pages.h"
#include "scene/vector_math.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

namespace phong {

namespace {

glm::dmat3 linear_part(const Mat4& m) { return glm::dmat3(m); }

Vec3 transform_point(const Mat4& m, const Vec3& p) { return Vec3(m * glm::dvec4(p, 1.0)); }

// True if the linear part is s·Q with Q orthogonal (rotation/reflection and uniform scale),
// which maps a sphere to a sphere of radius s·r.
bool is_similarity(const glm::dmat3& a, double& s) {
  const glm::dmat3 g = glm::transpose(a) * a;
  const double s2 = g[0][0];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (std::abs(g[i][j] - (i == j ? s2 : 0.0)) > 1e-14 * s2) return false;
  s = std::sqrt(s2);
  return true;
}

bool is_diagonal(const glm::dmat3& a) {
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (i != j && a[i][j] != 0) return false;
  return true;
}

// Adds the triangle with corners c0, c1, c2 of plan.vertices, unless it has zero area. With
// normal_matrix ≠ kFlatTriangle (the mesh has normals) it is smooth where the corners'
// object-space normals differ (as POV-Ray's mesh2 decides, on the object's own data); flat
// where they are equal, and always for lone triangles.
void add_triangle(RenderPlan& plan, std::int32_t c0, std::int32_t c1, std::int32_t c2, std::int32_t normal_matrix,
                  int material, int object) {
  TrianglePrim t;
  t.material = material;
  t.object = object;
  t.corner[0] = c0;
  t.corner[1] = c1;
  t.corner[2] = c2;
  const TriangleGeom g = geometry_of(plan, t);
  if (glm::dot(glm::cross(g.e1, g.e2), glm::cross(g.e1, g.e2)) == 0) return;  // zero area
  if (normal_matrix != kFlatTriangle) {
    const auto& n = plan.vertex_normals;
    const Vec3 &n0 = n[static_cast<std::size_t>(c0)], &n1 = n[static_cast<std::size_t>(c1)],
               &n2 = n[static_cast<std::size_t>(c2)];
    if (!(n0 == n1 && n1 == n2)) t.normal_matrix = normal_matrix;
  }
  plan.triangles.push_back(t);
}

void compile_objects(const Scene& scene, RenderPlan& plan) {
  for (const Sphere& s : scene.spheres) {
    const glm::dmat3 a = linear_part(s.transform);
    double k;
    if (is_similarity(a, k)) {
      SpherePrim p;
      p.material = s.material;
      p.object = s.object;
      p.center = transform_point(s.transform, s.center);
      p.radius = s.radius * k;
      plan.spheres.push_back(p);
    } else {
      EllipsoidPrim e;
      e.material = s.material;
      e.object = s.object;
      e.world_to_object = glm::inverse(s.transform);
      e.normal_to_world = normal_matrix(a);
      e.center = s.center;
      e.radius = s.radius;
      e.bounds = transformed_bounds(s.transform, s.center - Vec3(s.radius), s.center + Vec3(s.radius));
      plan.ellipsoids.push_back(e);
    }
  }
  for (const Box& b : scene.boxes) {
    const glm::dmat3 a = linear_part(b.transform);
    if (is_diagonal(a)) {
      BoxPrim p;
      p.material = b.material;
      p.object = b.object;
      const Vec3 c0 = transform_point(b.transform, b.min), c1 = transform_point(b.transform, b.max);
      p.lo = glm::min(c0, c1);
      p.hi = glm::max(c0, c1);
      plan.boxes.push_back(p);
    } else {
      OrientedBoxPrim o;
      o.material = b.material;
      o.object = b.object;
      o.world_to_object = glm::inverse(b.transform);
      o.normal_to_world = normal_matrix(a);
      o.lo = b.min;
      o.hi = b.max;
      o.bounds = transformed_bounds(b.transform, b.min, b.max);
      plan.oriented_boxes.push_back(o);
    }
  }
  for (const Plane& pl : scene.planes) {
    PlanePrim p;
    p.material = pl.material;
    p.object = pl.object;
    p.point = transform_point(pl.transform, pl.point);
    p.normal = glm::normalize(normal_matrix(linear_part(pl.transform)) * pl.normal);
    plan.planes.push_back(p);
  }
  // The per-triangle and per-vertex arrays are big for big meshes (1.3 M triangles: 31 MB of
  // TrianglePrim, 16 MB each of vertices and normals): reserved once and advised as huge pages
  // before anything is written (scene/huge_pages.h).
  std::size_t triangle_count = scene.triangles.size(), vertex_count = 3 * scene.triangles.size();
  for (const Mesh& m : scene.meshes) {
    triangle_count += m.indices.size();
    vertex_count += m.positions.size();
  }
  // Triangle corners, BVH items and BVH nodes (up to twice the items) are 32-bit indices.
  constexpr std::size_t kMaxCount = std::numeric_limits<std::int32_t>::max() / 2;
  const std::size_t bounded = triangle_count + scene.spheres.size() + scene.boxes.size();
  if (vertex_count > kMaxCount || bounded > kMaxCount)
    throw std::length_error("the scene has " + std::to_string(bounded) + " bounded objects and triangles and " +
                            std::to_string(vertex_count) + " triangle vertices; the renderer's 32-bit indices allow " +
                            "at most " + std::to_string(kMaxCount) + " of each");
  reserve_huge(plan.triangles, triangle_count);
  reserve_huge(plan.vertices, vertex_count);
  reserve_huge(plan.vertex_normals, vertex_count);
  for (const Triangle& t : scene.triangles) {
    const auto c = static_cast<std::int32_t>(plan.vertices.size());
    for (const Vec3& p : t.vertices) plan.vertices.push_back(transform_point(t.transform, p));
    add_triangle(plan, c, c + 1, c + 2, kFlatTriangle, t.material, t.object);
  }
  plan.vertex_normals.resize(plan.vertices.size(), Vec3(0.0));  // lone triangles have none
  for (const Mesh& m : scene.meshes) {
    const auto base = static_cast<std::int32_t>(plan.vertices.size());
    for (const Vec3& p : m.positions) plan.vertices.push_back(transform_point(m.transform, p));
    // The normals stay in object space: the shading blends them there and maps the blend
    // (smooth_normal), as POV-Ray does. Mapping each normal to world space first would blend
    // different directions with different weights whenever A is not a similarity.
    std::int32_t normals = kFlatTriangle;  // the triangles' index into plan.normal_matrices
    if (m.normals.empty()) {
      plan.vertex_normals.resize(plan.vertices.size(), Vec3(0.0));
    } else {
      plan.vertex_normals.insert(plan.vertex_normals.end(), m.normals.begin(), m.normals.end());
      const glm::dmat3 a = linear_part(m.transform);
      if (a == glm::dmat3(1.0)) {
        normals = kUntransformedNormals;
      } else {
        normals = static_cast<std::int32_t>(plan.normal_matrices.size());
        plan.normal_matrices.push_back(normal_matrix(a));
      }
    }
    for (const glm::ivec3& f : m.indices)
      add_triangle(plan, base + f.x, base + f.y, base + f.z, normals, m.material, m.object);
  }
}

// The BVH's items are the bounded primitives listed kind by kind, in PrimKind order, each kind
// in its array's order: item i is the i-th of that list (no array of them is built).
class ItemRefs {
 public:
  explicit ItemRefs(const RenderPlan& plan)
      : ends_{plan.spheres.size(), plan.ellipsoids.size(), plan.boxes.size(), plan.oriented_boxes.size(),
              plan.triangles.size()} {
    for (std::size_t k = 1; k < ends_.size(); ++k) ends_[k] += ends_[k - 1];
  }
  std::size_t size() const { return ends_.back(); }
  PrimRef operator[](std::size_t item) const {
    std::size_t k = 0;
    while (item >= ends_[k]) ++k;
    return {kKinds[k], static_cast<int>(item - (k > 0 ? ends_[k - 1] : 0))};
  }

 private:
  static constexpr std::array<PrimKind, 5> kKinds = {PrimKind::sphere, PrimKind::ellipsoid, PrimKind::box,
                                                     PrimKind::oriented_box, PrimKind::triangle};
  std::array<std::size_t, 5> ends_;
};

Aabb prim_bounds(const RenderPlan& plan, PrimRef ref) {
  const auto i = static_cast<std::size_t>(ref.index);
  switch (ref.kind) {
    case PrimKind::sphere: return bounds_of(plan.spheres[i]);
    case PrimKind::ellipsoid: return plan.ellipsoids[i].bounds;
    case PrimKind::box: return bounds_of(plan.boxes[i]);
    case PrimKind::oriented_box: return plan.oriented_boxes[i].bounds;
    case PrimKind::triangle: return bounds_of(geometry_of(plan, plan.triangles[i]));
    case PrimKind::plane: break;  // unbounded: never in the BVH
  }
  return {};
}

// Lists bvh_prims in the order the BVH's leaves list them (so items[k] == k), and copies the
// triangles' intersection data into triangle_geometry in that same order, so a leaf's
// triangles sit side by side in memory. The traversal visits the same primitives in the same
// order, so every hit (and every image) is unchanged; the primitive arrays keep their order.
void store_in_leaf_order(RenderPlan& plan, const ItemRefs& refs) {
  const std::size_t n = plan.bvh.items.size();
  reserve_huge(plan.bvh_prims, n);
  if (!plan.triangles.empty()) reserve_huge(plan.triangle_geometry, n);
  // The items visit the triangles out of order: fetch a few ahead, so the misses overlap.
  constexpr std::size_t kAhead = 8;
  for (std::size_t k = 0; k < n; ++k) {
    if (k + kAhead < n) {
      const PrimRef ahead = refs[static_cast<std::size_t>(plan.bvh.items[k + kAhead])];
      if (ahead.kind == PrimKind::triangle) __builtin_prefetch(&plan.triangles[static_cast<std::size_t>(ahead.index)]);
    }
    const PrimRef ref = refs[static_cast<std::size_t>(plan.bvh.items[k])];
    if (!plan.triangles.empty()) {
      TriangleGeom g;  // zero for the other kinds, which never read it
      if (ref.kind == PrimKind::triangle) g = geometry_of(plan, plan.triangles[static_cast<std::size_t>(ref.index)]);
      plan.triangle_geometry.push_back(g);
    }
    plan.bvh.items[k] = static_cast<std::int32_t>(k);
    plan.bvh_prims.push_back(ref);
  }
}

void build_acceleration(RenderPlan& plan) {
  const ItemRefs refs(plan);
  plan.bvh = build_bvh(refs.size(), [&](std::size_t item) { return prim_bounds(plan, refs[item]); });
  // The root's box is the union of every item's box, grown in item order.
  Aabb extent = plan.bvh.empty() ? Aabb{} : plan.bvh.nodes[0].bounds;
  store_in_leaf_order(plan, refs);

  extent.grow(plan.camera.origin);
  for (const LightPlan& l : plan.lights)
    if (l.type == LightType::point) extent.grow(l.position);
  for (const PlanePrim& p : plan.planes) extent.grow(p.point);
  const double size = glm::length(extent.hi - extent.lo);
  plan.scene_size = size > 0 && std::isfinite(size) ? size : 1.0;
  plan.epsilon = kEpsilonRelative * plan.scene_size;
}

SceneFeatures features_of(const RenderPlan& plan) {
  SceneFeatures f;
  f.specular = false;
  f.attenuation = false;
  f.shadows = false;
  for (const Material& m : plan.materials) f.specular = f.specular || m.ks > 0;
  for (const LightPlan& l : plan.lights) {
    f.attenuation = f.attenuation || (l.type == LightType::point && l.attenuation.model != AttenuationModel::none);
    f.shadows = f.shadows || l.shadows;
  }
  return f;
}

// A windowed light contributes exactly 0 where its computed distance d ≥ r0 (shading.cpp).
// The box is padded well beyond the rounding of |P − c| (a few ULP of the coordinates'
// magnitude), so a point outside it always computes d ≥ r0: culling drops no contribution.
void build_light_culling(RenderPlan& plan) {
  std::vector<Aabb> bounds;
  for (std::size_t i = 0; i < plan.lights.size(); ++i) {
    const LightPlan& l = plan.lights[i];
    if (l.type != LightType::point || l.attenuation.model != AttenuationModel::windowed) {
      plan.always_lit.push_back(static_cast<int>(i));
      continue;
    }
    const Vec3& c = l.position;
    const double r = l.attenuation.radius;
    const double magnitude = std::max({std::abs(c.x), std::abs(c.y), std::abs(c.z), r});
    const double pad = 1e-9 * magnitude + std::numeric_limits<double>::min();
    Aabb b;
    b.grow(c - Vec3(r + pad));
    b.grow(c + Vec3(r + pad));
    bounds.push_back(b);
    plan.culled_lights.push_back(static_cast<int>(i));
  }
  plan.cull_lights = !bounds.empty();
  if (plan.cull_lights) plan.light_bvh = build_bvh(bounds);
}

}  // namespace

RenderPlan compile(const Scene& scene, const Output& output, const CompileOptions& options) {
  RenderPlan plan;
  plan.width = output.width;
  plan.height = output.height;
  plan.samples = output.samples;
  plan.camera = make_camera_frame(scene.camera, output.width, output.height);
  plan.ambient = scene.ambient;
  plan.background = scene.background;
  plan.materials = scene.materials;
  for (const Light& l : scene.lights) {
    LightPlan p;
    p.type = l.type;
    p.position = l.position;
    p.to_light = -glm::normalize(l.direction);
    p.intensity = l.intensity;
    p.attenuation = l.attenuation;
    p.shadows = l.shadows;
    plan.lights.push_back(p);
  }
  plan.features = options.specialise ? features_of(plan) : SceneFeatures{};
  if (options.cull_lights) build_light_culling(plan);
  compile_objects(scene, plan);
  build_acceleration(plan);
  return plan;
}

PlanStats stats_of(const RenderPlan& plan) {
  return {.triangles = plan.triangles.size(),
          .bvh_nodes = plan.bvh.nodes.size(),
          .bvh_bytes = plan.bvh.nodes.size() * sizeof(BvhNode) + plan.bvh.items.size() * sizeof(std::int32_t),
          .lights = plan.lights.size(),
          .culled_lights = plan.culled_lights.size(),
          .features = plan.features};
}

}  // namespace phong
