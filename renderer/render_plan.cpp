// Compiles a Scene into a RenderPlan: transforms are applied here, once, so the hot loop
// sees world-space primitives; spheres and boxes keep their cheap form wherever the
// transform allows it.
#include "renderer/render_plan.h"
#include "scene/huge_pages.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

namespace phong {

namespace {

glm::dmat3 linear_part(const Mat4& m) { return glm::dmat3(m); }

Vec3 transform_point(const Mat4& m, const Vec3& p) { return Vec3(m * glm::dvec4(p, 1.0)); }

bool is_identity(const Mat4& m) { return m == Mat4(1.0); }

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

// The per-triangle arrays are big (TrianglePrim is 160 B: 200 MiB for 1.3 M triangles): they
// are reserved once and advised as huge pages before anything is written (scene/huge_pages.h).
void add_triangle(RenderPlan& plan, const Vec3& p0, const Vec3& p1, const Vec3& p2,
                  const Vec3* normals, int material, int object) {
  TrianglePrim t;
  t.material = material;
  t.object = object;
  t.p0 = p0;
  t.e1 = p1 - p0;
  t.e2 = p2 - p0;
  if (glm::dot(glm::cross(t.e1, t.e2), glm::cross(t.e1, t.e2)) == 0) return;  // zero area
  if (normals) {
    t.n0 = normals[0];
    t.n1 = normals[1];
    t.n2 = normals[2];
    // Flat unless the three normals differ (as POV-Ray's mesh2 decides).
    t.smooth = !(t.n0 == t.n1 && t.n1 == t.n2);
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
      e.normal_to_world = glm::transpose(glm::inverse(a));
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
      o.normal_to_world = glm::transpose(glm::inverse(a));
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
    p.normal = glm::normalize(glm::transpose(glm::inverse(linear_part(pl.transform))) * pl.normal);
    plan.planes.push_back(p);
  }
  std::size_t triangle_count = scene.triangles.size();
  for (const Mesh& m : scene.meshes) triangle_count += m.indices.size();
  reserve_huge(plan.triangles, triangle_count);
  for (const Triangle& t : scene.triangles) {
    add_triangle(plan, transform_point(t.transform, t.vertices[0]), transform_point(t.transform, t.vertices[1]),
                 transform_point(t.transform, t.vertices[2]), nullptr, t.material, t.object);
  }
  for (const Mesh& m : scene.meshes) {
    // World-space copies (LargeBufferAllocator: fresh pages are dear, see reserve_huge); the
    // normals are the mesh's own under an identity transform.
    std::vector<Vec3, LargeBufferAllocator<Vec3>> positions, transformed_normals;
    positions.reserve(m.positions.size());
    for (const Vec3& p : m.positions) positions.push_back(transform_point(m.transform, p));
    const Vec3* normals = nullptr;
    if (!m.normals.empty() && is_identity(m.transform)) {
      normals = m.normals.data();
    } else if (!m.normals.empty()) {
      const glm::dmat3 n_to_world = glm::transpose(glm::inverse(linear_part(m.transform)));
      transformed_normals.reserve(m.normals.size());
      for (const Vec3& n : m.normals) transformed_normals.push_back(glm::normalize(n_to_world * n));
      normals = transformed_normals.data();
    }
    for (const glm::ivec3& f : m.indices) {
      const auto i0 = static_cast<std::size_t>(f.x), i1 = static_cast<std::size_t>(f.y),
                 i2 = static_cast<std::size_t>(f.z);
      Vec3 n3[3];
      if (normals) {
        n3[0] = normals[i0];
        n3[1] = normals[i1];
        n3[2] = normals[i2];
      }
      add_triangle(plan, positions[i0], positions[i1], positions[i2], normals ? n3 : nullptr, m.material, m.object);
    }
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
    case PrimKind::triangle: return bounds_of(plan.triangles[i]);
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
      if (ref.kind == PrimKind::triangle) {
        const TrianglePrim& t = plan.triangles[static_cast<std::size_t>(ref.index)];
        g = {t.p0, t.e1, t.e2};
      }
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
  plan.options = options;
  plan.features = options.specialise ? features_of(plan) : SceneFeatures{};
  if (options.cull_lights) build_light_culling(plan);
  compile_objects(scene, plan);
  build_acceleration(plan);
  return plan;
}

}  // namespace phong
