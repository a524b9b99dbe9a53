// Compiles a Scene into a RenderPlan: transforms are applied here, once, by each kind's compile
// step (renderer/kinds/), so the hot loop sees world-space primitives wherever the transform
// allows it; then the BVH over the bounded ones, the light culling, the scene's size and the
// lights' light buffers.
#include "renderer/render_plan.h"
#include "renderer/simd.h"
#include "renderer/worker_pool.h"
#include "scene/huge_pages.h"
#include "scene/vector_math.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>
#include <variant>

namespace phong {

namespace {

// Every object's shape compiled by its kind's compile overload (renderer/kinds/*.h), in object
// order: each kind's array is in object order (triangles: lone ones, then meshes').
void compile_objects(const Scene& scene, RenderPlan& plan) {
  Budget total;
  for (const Object& o : scene.objects) total += std::visit([](const auto& shape) { return budget_of(shape); }, o.shape);
  // Triangle corners, BVH items and BVH nodes (up to twice the items) are 32-bit indices.
  constexpr std::size_t kMaxCount = std::numeric_limits<std::int32_t>::max() / 2;
  if (total.vertices > kMaxCount || total.bounded > kMaxCount)
    throw std::length_error("the scene has " + std::to_string(total.bounded) + " bounded objects and triangles and " +
                            std::to_string(total.vertices) + " triangle vertices; the renderer's 32-bit indices allow " +
                            "at most " + std::to_string(kMaxCount) + " of each");
  Kinds::for_each([&]<class P>(std::type_identity<P>) { reserve(plan.store<P>(), total); });
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const Object& o = scene.objects[i];
    std::visit([&](const auto& shape) { compile(shape, o, static_cast<int>(i), plan.stores); }, o.shape);
  }
  Kinds::for_each([&]<class P>(std::type_identity<P>) { finish(plan.store<P>()); });
}

// The BVH's items are the bounded primitives listed kind by kind, in the list's order
// (kBoundedKinds), each kind in its array's order: item i is the i-th of that list (no array of
// them is built).
class ItemRefs {
 public:
  explicit ItemRefs(const RenderPlan& plan) {
    std::size_t k = 0;
    Kinds::for_each([&]<class P>(std::type_identity<P>) {
      if constexpr (P::kBounded) ends_[k++] = plan.of<P>().size();
    });
    for (std::size_t j = 1; j < ends_.size(); ++j) ends_[j] += ends_[j - 1];
  }
  std::size_t size() const { return ends_.back(); }
  // The kind of every item, where they are all of one kind (and there is at least one).
  std::optional<PrimKind> sole_kind() const {
    for (std::size_t k = 0; k < ends_.size(); ++k) {
      const std::size_t count = ends_[k] - (k > 0 ? ends_[k - 1] : 0);
      if (count > 0) return count == size() ? std::optional(kBoundedKinds[k]) : std::nullopt;
    }
    return std::nullopt;
  }
  PrimRef operator[](std::size_t item) const {
    std::size_t k = 0;
    while (item >= ends_[k]) ++k;
    return {kBoundedKinds[k], static_cast<int>(item - (k > 0 ? ends_[k - 1] : 0))};
  }

 private:
  std::array<std::size_t, kBoundedKinds.size()> ends_{};
};

Aabb prim_bounds(const RenderPlan& plan, PrimRef ref) {
  return visit_kind(ref.kind, [&]<class P>(std::type_identity<P>) -> Aabb {
    if constexpr (P::kBounded) return bounds_item(plan.store<P>(), ref.index);
    else return {};  // unbounded: never in the BVH
  });
}

// Puts every bounded kind's array in the order the BVH's leaves list its primitives, and lists
// bvh_prims in that order (unless `one_kind` names the kind of every item), so that a slot is
// its item and the tree keeps no item array: a leaf's primitives sit side by side in memory.
// The traversal visits the same primitives in the same order, so every hit (and every image)
// is unchanged; only the indices (Hit::prim) differ.
void store_in_leaf_order(RenderPlan& plan, const ItemRefs& refs, std::optional<PrimKind> one_kind) {
  const std::size_t n = plan.bvh.items.size();
  Kinds::for_each([&]<class P>(std::type_identity<P>) {
    std::vector<P>& prims = plan.store<P>().prims;
    if (!P::kBounded || prims.empty()) return;
    // Gathered into a copy, then copied back: the array keeps its memory, and the copy's goes
    // back to the system at once (renderer/large_buffer.h).
    std::vector<P, LargeBufferAllocator<P>> ordered;
    ordered.reserve(prims.size());
    // The items visit the primitives out of order: fetch a few ahead, so the misses overlap.
    constexpr std::size_t kAhead = 8;
    for (std::size_t k = 0; k < n; ++k) {
      if (k + kAhead < n) {
        const PrimRef ahead = refs[static_cast<std::size_t>(plan.bvh.items[k + kAhead])];
        if (ahead.kind == kind_of<P>) __builtin_prefetch(&prims[static_cast<std::size_t>(ahead.index)]);
      }
      const PrimRef ref = refs[static_cast<std::size_t>(plan.bvh.items[k])];
      if (ref.kind == kind_of<P>) ordered.push_back(prims[static_cast<std::size_t>(ref.index)]);
    }
    std::copy(ordered.begin(), ordered.end(), prims.begin());
  });
  if (one_kind) {
    plan.bvh_kind = one_kind;
  } else {
    reserve_huge(plan.bvh_prims, n);
    std::array<int, Kinds::size> count{};
    for (std::size_t k = 0; k < n; ++k) {
      const PrimKind kind = refs[static_cast<std::size_t>(plan.bvh.items[k])].kind;
      plan.bvh_prims.push_back({kind, count[index_of(kind)]++});
    }
  }
  plan.bvh.items = decltype(plan.bvh.items)();  // slot k is now item k (bvh.h)
}

// Light buffers for the shadow-casting lights (light_buffer.h), built on the pool's threads a
// light at a time. Chosen on the bench scenes (trace_bench, 1 thread): 64, 96 or 128 cells a
// side and 4 to 32 subtrees a cell trace field-87, spheres100 and growth-spheres-10000 within
// 2 % of one another, 16 a side 10 % slower. Subtrees are cut at 4 cells (growth-spheres-10000
// traced 4 % slower at 16, 8 % at 64), or at 64 where every item is a triangle (mesh-327k 5 %
// faster than without light buffers, 1 % more than at 4). A tree of one leaf has them too: its
// empty cells answer most shadow rays without the slab test of its box (sphere-plane and
// growth-spheres-1 7–10 % faster), and 16 cells a side do it as well as 96 (sphere-plane traced
// alike at 8 to 96), built in a tenth of a millisecond instead of two.
void build_light_buffers(RenderPlan& plan, bool triangles_alone, WorkerPool* pool) {
  constexpr std::size_t kMaxCells = 1 << 20;      // cells of all lights together (4 MiB of offsets)
  constexpr int kSide = 96;                       // cells a face side, halved while kMaxCells is exceeded
  constexpr int kOneLeafSide = 16;                // for a tree of one leaf (above)
  constexpr std::size_t kMaxEntriesPerCell = 16;  // a light's cells covered by subtrees, on average
  if (plan.bvh.empty()) return;
  std::vector<LightPlan*> lights;
  for (LightPlan& l : plan.lights)
    if (l.shadows) lights.push_back(&l);
  if (lights.empty()) return;
  // A point light's cube has 6 faces of side², a directional light's plane (2·side)².
  int side = plan.bvh.nodes[0].count > 0 ? kOneLeafSide : kSide;
  auto sizes_of = [&](const LightPlan& l) {
    const bool point = l.type == LightType::point;
    const int s = point ? side : 2 * side;
    const std::size_t cells = (point ? 6u : 1u) * static_cast<std::size_t>(s) * static_cast<std::size_t>(s);
    return std::pair(LightBuffer::Sizes{.side = s,
                                        .scene = plan.scene_size,
                                        .subtree_cells = triangles_alone ? 64u : 4u,
                                        .max_subtrees = 8,
                                        .max_entries = kMaxEntriesPerCell * cells},
                     cells);
  };
  auto all_cells = [&] {
    std::size_t n = 0;
    for (const LightPlan* l : lights) n += sizes_of(*l).second;
    return n;
  };
  while (side > 4 && all_cells() > kMaxCells) side /= 2;
  std::atomic<std::size_t> next{0};
  auto build = [&] {
    for (std::size_t i = next++; i < lights.size(); i = next++) {
      LightPlan& l = *lights[i];
      const LightBuffer::Sizes sizes = sizes_of(l).first;
      l.cells = l.type == LightType::point ? LightBuffer::around_point(plan.bvh, l.position, sizes)
                                           : LightBuffer::along_direction(plan.bvh, l.to_light, sizes);
    }
  };
  if (pool != nullptr && lights.size() > 1) pool->run(build);
  else build();
}

void build_acceleration(RenderPlan& plan, const CompileOptions& options) {
  const ItemRefs refs(plan);
  // Triangles alone: a node's visit costs two triangle tests. Measured on the icosphere meshes
  // against 1: the same trace (within 1 %), 28 % fewer nodes (mesh-1.3M: 13 MB) and a 10 %
  // faster build; with other kinds it stays 1 (field-87, of spheres, boxes, cylinders and
  // cones, traced 8 % slower with 2: their tests cost more than a triangle's).
  const std::optional<PrimKind> sole = refs.sole_kind();
  plan.bvh = build_bvh(refs.size(), [&](std::size_t item) { return prim_bounds(plan, refs[item]); }, options.pool,
                       {.traversal = sole == kind_of<TrianglePrim> ? 2.0 : 1.0});
  // The root's box is the union of every item's box, grown in item order.
  Aabb extent = plan.bvh.bounds;
  store_in_leaf_order(plan, refs, options.one_kind_items ? sole : std::nullopt);

  extent.grow(plan.camera.origin);
  for (const LightPlan& l : plan.lights)
    if (l.type == LightType::point) extent.grow(l.position);
  Kinds::for_each([&]<class P>(std::type_identity<P>) {
    if constexpr (!P::kBounded)
      for (const P& p : plan.of<P>()) extent.grow(anchor_of(p));
  });
  const double size = glm::length(extent.hi - extent.lo);
  plan.scene_size = size > 0 && std::isfinite(size) ? size : 1.0;
  plan.epsilon = kEpsilonRelative * plan.scene_size;
  if (options.light_buffers) build_light_buffers(plan, sole == kind_of<TrianglePrim>, options.pool);
  // Shadow rays traced ahead in packets: where every item is a triangle, whose shadow rays'
  // walks are long (the meshes traced 9–11 % faster). Elsewhere most are short, or answered by
  // an empty light-buffer cell, and tracing ahead cost more than it saved (field-87,
  // spheres100, growth-spheres-10000: 14–19 % slower).
  plan.shadow_packets = options.shadow_packets && sole == kind_of<TrianglePrim> && !plan.cull_lights &&
                        std::any_of(plan.lights.begin(), plan.lights.end(), [](const LightPlan& l) { return l.shadows; });
}

SceneFeatures features_of(const RenderPlan& plan) {
  SceneFeatures f;
  f.specular = false;
  f.attenuation = false;
  f.shadows = false;
  for (const Material& m : plan.materials) f.specular = f.specular || m.ks > 0;
  for (const LightPlan& l : plan.lights) {
    f.attenuation = f.attenuation || (l.type == LightType::point && attenuates(l.attenuation));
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
    const Windowed* windowed = std::get_if<Windowed>(&l.attenuation);
    if (l.type != LightType::point || windowed == nullptr) {
      plan.always_lit.push_back(static_cast<int>(i));
      continue;
    }
    const Vec3& c = l.position;
    const double r = windowed->radius;
    const double magnitude = std::max(max_abs_component(c), r);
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

// Both compile overloads; `consumed`, if given, is the scene, whose objects are released once
// compiled.
RenderPlan compile_scene(const Scene& scene, const Output& output, const CompileOptions& options, Scene* consumed) {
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
  plan.occluder_hints = options.occluder_hints;
  plan.ray_pairs = options.ray_pairs;
  plan.ray_packets = options.ray_packets;
  plan.avx2 = options.avx2 && cpu_has_avx2();
  compile_objects(scene, plan);
  if (consumed != nullptr) consumed->objects = {};  // destroys the objects, which frees their arrays
  build_acceleration(plan, options);
  // Lanes run in the AVX2 packet walks, on leaves of triangles alone (trace.cpp).
  plan.triangle_lanes = options.triangle_lanes && plan.avx2 && plan.bvh_kind == kind_of<TrianglePrim> &&
                        (plan.ray_packets || plan.shadow_packets);
  plan.shade_lanes = options.shade_lanes && plan.avx2;
  return plan;
}

}  // namespace

RenderPlan compile(const Scene& scene, const Output& output, const CompileOptions& options) {
  return compile_scene(scene, output, options, nullptr);
}

RenderPlan compile(Scene&& scene, const Output& output, const CompileOptions& options) {
  return compile_scene(scene, output, options, &scene);
}

PlanStats stats_of(const RenderPlan& plan) {
  PlanStats st{.triangles = plan.of<TrianglePrim>().size(),
               .bvh_nodes = plan.bvh.nodes.size(),
               .bvh_bytes = plan.bvh.nodes.size() * sizeof(BvhNode) + plan.bvh_prims.size() * sizeof(PrimRef),
               .lights = plan.lights.size(),
               .culled_lights = plan.culled_lights.size(),
               .features = plan.features,
               .ray_packets = plan.ray_packets,
               .shadow_packets = plan.shadow_packets,
               .avx2 = plan.avx2,
               .triangle_lanes = plan.triangle_lanes,
               .shade_lanes = plan.shade_lanes};
  for (const LightPlan& l : plan.lights) {
    st.light_buffers += !l.cells.empty();
    st.light_buffer_bytes += l.cells.bytes();
  }
  return st;
}

}  // namespace phong
