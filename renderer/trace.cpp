// Closest-hit and any-hit queries: the BVH for bounded primitives, a loop for the unbounded
// kinds (planes). Every per-kind step is one visit_kind over renderer/kinds.h's list.
#include "renderer/trace.h"

#include <limits>
#include <type_traits>
#include <new>

#include <glm/geometric.hpp>

namespace phong {

namespace {

// One primitive of kind P.
template <class P>
bool intersect_one(const RenderPlan& plan, int index, const Ray& ray, double t_min, Hit& hit) {
  if (!intersect_item(plan.store<P>(), index, ray, t_min, hit)) return false;
  hit.kind = kind_of<P>;
  hit.prim = index;
  return true;
}

// The BVH's items as the traversal meets them, by slot (RenderPlan::bvh_kind): all of kind P,
// slot k being P's primitive k, or of several kinds, looked up in bvh_prims and dispatched.
template <class P>
struct ItemsOfOneKind {
  const RenderPlan& plan;
  PrimRef ref(std::int32_t slot) const { return {kind_of<P>, slot}; }
  bool intersect(std::int32_t slot, const Ray& ray, double t_min, Hit& hit) const {
    return intersect_one<P>(plan, slot, ray, t_min, hit);
  }
};
struct ItemsOfSeveralKinds {
  const RenderPlan& plan;
  PrimRef ref(std::int32_t slot) const { return plan.bvh_prims[static_cast<std::size_t>(slot)]; }
  bool intersect(std::int32_t slot, const Ray& ray, double t_min, Hit& hit) const {
    const PrimRef r = ref(slot);
    return visit_kind(r.kind, [&]<class P>(std::type_identity<P>) {
      return intersect_one<P>(plan, r.index, ray, t_min, hit);
    });
  }
};

// f(items) with the plan's items seen as one of the two above.
template <class F>
decltype(auto) with_items(const RenderPlan& plan, F&& f) {
  if (!plan.bvh_kind) return f(ItemsOfSeveralKinds{plan});
  return visit_kind(*plan.bvh_kind, [&]<class P>(std::type_identity<P>) {
    if constexpr (P::kBounded) return f(ItemsOfOneKind<P>{plan});
    else return f(ItemsOfSeveralKinds{plan});  // never: an unbounded kind is not in the BVH
  });
}

// The two queries' walks of the BVH, compiled once for each kind of items, each a function of its
// own: inlined into the queries, the eight walks each made GCC inline less of the one a scene
// takes (field-87 traced 3–4 % slower; as functions, 1 %).
template <class Items>
[[gnu::noinline]] void closest_in_bvh(const Items& items, const Bvh& bvh, const Ray& ray, const RayBoxTest& test,
                                      double t_min, Hit& hit) {
  traverse<false>(bvh, test, t_min, hit.t, [&](std::int32_t slot, double& t_max) {
    if (!items.intersect(slot, ray, t_min, hit)) return false;
    t_max = hit.t;
    return true;
  });
}

// closest_in_bvh for two rays whose directions' signs agree, in one walk (traverse_pair).
template <class Items>
[[gnu::noinline]] void closest_pair_in_bvh(const Items& items, const Bvh& bvh, const Ray* const rays[2],
                                           const RayBoxTest& a, const RayBoxTest& b, double t_min, Hit* const hits[2]) {
  RayBoxTest::Pair t_max{hits[0]->t, hits[1]->t};
  traverse_pair(bvh, RayPairBoxTest(a, b), t_min, t_max, [&](int lane, std::int32_t slot, double& t) {
    if (!items.intersect(slot, *rays[lane], t_min, *hits[lane])) return;
    t = hits[lane]->t;
  });
}

// A leaf's triangles against the packet's rays that met it (traverse_packet's hit_leaf), four
// rays at a time in lanes (triangle_hits on Lanes4), each triangle's corners read once for
// them: on_hit(ray, slot, t, u, v) for each lane that hits, in item order for each ray, which
// returns the ray's t_max from then on (its hit's t, or −∞ for an any-hit query). A ray's
// answers are those of its own item-by-item loop: lanes take the lone ray's operations, and a
// ray's items read and lower its own t_max alone.
template <class OnHit>
[[gnu::always_inline]] inline void triangle_leaf_in_lanes(const TriangleStore& store, const BvhNode& n,
                                                          const Ray* const* rays, const int* met, int k,
                                                          double t_min, const double* t_max, OnHit&& on_hit) {
  constexpr double kNone = -std::numeric_limits<double>::infinity();  // a spare lane's t_max: it hits nothing
  for (int g = 0; g < k; g += kLanes4) {
    int ray_of[kLanes4];
    for (int l = 0; l < kLanes4; ++l) ray_of[l] = met[g + l < k ? g + l : g];
    const Ray *r0 = rays[ray_of[0]], *r1 = rays[ray_of[1]], *r2 = rays[ray_of[2]], *r3 = rays[ray_of[3]];
    const auto gather = [&](Vec3 Ray::*v, int a) {
      return Lanes4{(r0->*v)[a], (r1->*v)[a], (r2->*v)[a], (r3->*v)[a]};
    };
    const Lanes4 o[3] = {gather(&Ray::origin, 0), gather(&Ray::origin, 1), gather(&Ray::origin, 2)};
    const Lanes4 d[3] = {gather(&Ray::direction, 0), gather(&Ray::direction, 1), gather(&Ray::direction, 2)};
    const auto t_of = [&](int l) { return g + l < k ? t_max[ray_of[l]] : kNone; };
    Lanes4 t_hit{t_of(0), t_of(1), t_of(2), t_of(3)};
    const Lanes4 t_min4 = Lanes4{} + t_min;
    for (std::int32_t i = 0; i < n.count; ++i) {
      const std::int32_t slot = n.offset + i;
      Lanes4 t, u, v;
      const LaneMask4 hit = triangle_hits(geometry_of(store, store.prims[static_cast<std::size_t>(slot)]), o, d,
                                          t_min4, t_hit, t, u, v);
      if (none_of(hit)) continue;
      for (int l = 0; l < kLanes4; ++l)
        if (hit[l]) t_hit[l] = on_hit(ray_of[l], slot, t[l], u[l], v[l]);
    }
  }
}

// Whether a walk's leaves test triangles in lanes (triangle_leaf_in_lanes).
template <class Items>
inline constexpr bool kTrianglesInLanes = std::is_same_v<Items, ItemsOfOneKind<TrianglePrim>>;

// closest_in_bvh for a packet of rays whose directions' signs agree, in one walk (traverse_packet).
// kAvx2: the walk compiled for AVX2, whose slab tests go four rays at a time, and whose
// leaves of triangles test four rays at a time where `lanes`.
template <bool kAvx2, class Items>
[[gnu::always_inline]] inline void closest_packet_walk(const Items& items, const Bvh& bvh, int count,
                                                       const Ray* const* rays, const RayBoxTest* const* tests,
                                                       double t_min, Hit* const* hits, bool lanes) {
  double t_max[kPacketRays];
  for (int r = 0; r < count; ++r) t_max[r] = hits[r]->t;
  traverse_packet<kAvx2>(bvh, RayPacketBoxTest(tests, count), tests, count, t_min, t_max,
                  [&](const BvhNode& n, const int* met, int k) __attribute__((always_inline)) {
                    if constexpr (kAvx2 && kTrianglesInLanes<Items>) {
                      if (lanes) {
                        triangle_leaf_in_lanes(items.plan.template store<TrianglePrim>(), n, rays, met, k, t_min, t_max,
                                               [&](int r, std::int32_t slot, double t, double u, double v)
                                                   __attribute__((always_inline)) {
                                                 Hit& hit = *hits[r];
                                                 hit.t = t;
                                                 hit.u = u;
                                                 hit.v = v;
                                                 hit.kind = kind_of<TrianglePrim>;
                                                 hit.prim = slot;
                                                 return t_max[r] = t;
                                               });
                        return;
                      }
                    }
                    for (int j = 0; j < k; ++j) {
                      const int r = met[j];
                      for (std::int32_t i = 0; i < n.count; ++i)
                        if (items.intersect(n.offset + i, *rays[r], t_min, *hits[r])) t_max[r] = hits[r]->t;
                    }
                  });
}
// The walk compiled for SSE2, a ray at a time at the leaves (lanes of SSE2 halves measured
// slower than that), and for AVX2 (renderer/simd.h), where `lanes` turns the lanes on.
template <class Items>
[[gnu::noinline]] void closest_packet_in_bvh(const Items& items, const Bvh& bvh, int count, const Ray* const* rays,
                                             const RayBoxTest* const* tests, double t_min, Hit* const* hits) {
  closest_packet_walk<false>(items, bvh, count, rays, tests, t_min, hits, false);
}
template <class Items>
[[gnu::noinline, gnu::target("avx2")]] void closest_packet_in_bvh_avx2(const Items& items, const Bvh& bvh, int count,
                                                                      const Ray* const* rays,
                                                                      const RayBoxTest* const* tests, double t_min,
                                                                      Hit* const* hits, bool lanes) {
  closest_packet_walk<true>(items, bvh, count, rays, tests, t_min, hits, lanes);
}

// The shadow ray's own primitive skipped (ShadowOrigin), whether the item at `slot` lies on the
// ray at t in (t_min, t_max).
template <class Items>
[[gnu::always_inline]] inline bool blocks(const Items& items, std::int32_t slot, const Ray& ray, double t_min,
                                          double t_max, const ShadowOrigin& origin) {
  const PrimRef ref = items.ref(slot);
  if (origin.skips(ref.kind, ref.index)) return false;
  Hit hit;
  hit.t = t_max;
  return items.intersect(slot, ray, t_min, hit);
}

// The hint's occluder, if it blocks the ray and the walk would reach it (trace.h). Inlined, as
// it was written in the walk before the light buffers shared it (out of line, sphere-plane
// traced 1–4 % slower).
template <class Items>
[[gnu::always_inline]] inline bool hint_blocks(const Items& items, const Bvh& bvh, const Ray& ray,
                                               const RayBoxTest& test, double t_min, double t_max,
                                               const ShadowOrigin& origin, OccluderHint* hint) {
  if (hint == nullptr || hint->at.node < 0 || static_cast<std::size_t>(hint->at.node) >= bvh.nodes.size()) return false;
  const BvhNode& leaf = bvh.nodes[static_cast<std::size_t>(hint->at.node)];
  if (leaf.count > 0 && hint->at.slot >= leaf.offset && hint->at.slot < leaf.offset + leaf.count &&
      test.hits(leaf, t_min, t_max) && blocks(items, hint->at.slot, ray, t_min, t_max, origin)) {
    ++hint->answered;
    return true;
  }
  return false;
}

template <class Items>
[[gnu::noinline]] bool occluded_in_bvh(const Items& items, const Bvh& bvh, const Ray& ray, double t_min, double t_max,
                                       const ShadowOrigin& origin, OccluderHint* hint) {
  const RayBoxTest test(ray);
  if (hint_blocks(items, bvh, ray, test, t_min, t_max, origin, hint)) return true;
  BvhSlot at;
  const bool found = traverse<true>(
      bvh, test, t_min, t_max,
      [&](std::int32_t slot, double&) { return blocks(items, slot, ray, t_min, t_max, origin); }, &at);
  // Lit: forget the hint, so that rays in the light do not pay for trying it.
  if (hint != nullptr) hint->at = at;
  return found;
}

// occluded_in_bvh with the light's cells: the subtrees of the ray's cell walked instead of the
// whole tree, which gives the same answer (light_buffer.h).
template <class Items>
[[gnu::noinline]] bool occluded_in_cells(const Items& items, const Bvh& bvh, std::span<const std::int32_t> subtrees,
                                         const Ray& ray, double t_min, double t_max, const ShadowOrigin& origin,
                                         OccluderHint* hint) {
  const RayBoxTest test(ray);
  if (hint_blocks(items, bvh, ray, test, t_min, t_max, origin, hint)) return true;
  BvhSlot at;
  bool found = false;
  for (const std::int32_t root : subtrees) {
    found = traverse<true>(
        bvh, test, t_min, t_max,
        [&](std::int32_t slot, double&) { return blocks(items, slot, ray, t_min, t_max, origin); }, &at, root);
    if (found) break;
  }
  if (hint != nullptr) hint->at = at;
  return found;
}

// occluded_in_bvh for a packet of rays whose directions' signs agree, in one walk
// (traverse_packet; kAvx2 as closest_packet_walk's): shadowed[r] for each.
template <bool kAvx2, class Items>
[[gnu::always_inline]] inline void occluded_packet_walk(const Items& items, const Bvh& bvh, int count,
                                                        const ShadowRay* const* rays, const RayBoxTest* const* tests,
                                                        double t_min, std::uint8_t* shadowed, bool lanes) {
  constexpr double kBlocked = -std::numeric_limits<double>::infinity();
  double t_max[kPacketRays];
  const Ray* ray_of[kPacketRays];
  for (int r = 0; r < count; ++r) {
    t_max[r] = rays[r]->t_max;
    ray_of[r] = &rays[r]->ray;
  }
  traverse_packet<kAvx2>(bvh, RayPacketBoxTest(tests, count), tests, count, t_min, t_max,
                  [&](const BvhNode& n, const int* met, int k) __attribute__((always_inline)) {
                    if constexpr (kAvx2 && kTrianglesInLanes<Items>) {
                      if (lanes) {
                        triangle_leaf_in_lanes(items.plan.template store<TrianglePrim>(), n, ray_of, met, k, t_min,
                                               t_max,
                                               [&](int r, std::int32_t slot, double, double, double)
                                                   __attribute__((always_inline)) {
                                                     if (!rays[r]->origin.skips(kind_of<TrianglePrim>, slot))
                                                       t_max[r] = kBlocked;
                                                     return t_max[r];
                                                   });
                        return;
                      }
                    }
                    for (int j = 0; j < k; ++j) {
                      const int r = met[j];
                      for (std::int32_t i = 0; i < n.count && t_max[r] != kBlocked; ++i)
                        if (blocks(items, n.offset + i, rays[r]->ray, t_min, rays[r]->t_max, rays[r]->origin))
                          t_max[r] = kBlocked;
                    }
                  });
  for (int r = 0; r < count; ++r) shadowed[r] = t_max[r] == kBlocked;
}
// Compiled for SSE2 and for AVX2, as closest_packet_in_bvh.
template <class Items>
[[gnu::noinline]] void occluded_packet_in_bvh(const Items& items, const Bvh& bvh, int count,
                                              const ShadowRay* const* rays, const RayBoxTest* const* tests,
                                              double t_min, std::uint8_t* shadowed) {
  occluded_packet_walk<false>(items, bvh, count, rays, tests, t_min, shadowed, false);
}
template <class Items>
[[gnu::noinline, gnu::target("avx2")]] void occluded_packet_in_bvh_avx2(const Items& items, const Bvh& bvh, int count,
                                                                       const ShadowRay* const* rays,
                                                                       const RayBoxTest* const* tests, double t_min,
                                                                       std::uint8_t* shadowed, bool lanes) {
  occluded_packet_walk<true>(items, bvh, count, rays, tests, t_min, shadowed, lanes);
}

// f(kind, index) for every primitive of the unbounded kinds (outside the BVH), in list order
// then array order, with the kind as a type; stops and returns true at the first f that does.
template <class F>
bool for_each_unbounded(const RenderPlan& plan, F&& f) {
  bool stop = false;
  Kinds::for_each([&]<class P>(std::type_identity<P> kind) {
    if constexpr (!P::kBounded) {
      const std::size_t n = plan.of<P>().size();
      for (std::size_t i = 0; i < n && !stop; ++i) stop = f(kind, static_cast<int>(i));
    }
  });
  return stop;
}

// The any-hit query's first step, before the BVH: whether a primitive of the unbounded kinds
// (but the ray's own) lies on the ray at t in (t_min, t_max).
bool occluded_unbounded(const RenderPlan& plan, const Ray& ray, double t_min, double t_max,
                        const ShadowOrigin& origin) {
  return for_each_unbounded(plan, [&]<class P>(std::type_identity<P>, int i) {
    if (origin.skips(kind_of<P>, i)) return false;
    Hit hit;
    hit.t = t_max;
    return intersect_one<P>(plan, i, ray, t_min, hit);
  });
}

// The closest hit's last step, after the BVH: every primitive of the unbounded kinds.
void closest_unbounded(const RenderPlan& plan, const Ray& ray, double t_min, Hit& hit) {
  for_each_unbounded(plan, [&]<class P>(std::type_identity<P>, int i) {
    intersect_one<P>(plan, i, ray, t_min, hit);
    return false;
  });
}

}  // namespace

Hit closest_hit(const RenderPlan& plan, const Ray& ray, double t_min) {
  return closest_hit(plan, ray, RayBoxTest(ray), t_min);
}

Hit closest_hit(const RenderPlan& plan, const Ray& ray, const RayBoxTest& test, double t_min) {
  Hit hit;
  if (!plan.bvh.empty())
    with_items(plan, [&](const auto& items) { closest_in_bvh(items, plan.bvh, ray, test, t_min, hit); });
  closest_unbounded(plan, ray, t_min, hit);
  return hit;
}

void closest_hits(const RenderPlan& plan, const Ray& a, const RayBoxTest& test_a, const Ray& b,
                  const RayBoxTest& test_b, double t_min, Hit& hit_a, Hit& hit_b) {
  if (!RayPairBoxTest::same_signs(test_a, test_b)) {
    hit_a = closest_hit(plan, a, test_a, t_min);
    hit_b = closest_hit(plan, b, test_b, t_min);
    return;
  }
  Hit* const hits[2] = {&hit_a, &hit_b};
  const Ray* const rays[2] = {&a, &b};
  hit_a = Hit{};
  hit_b = Hit{};
  if (!plan.bvh.empty())
    with_items(plan, [&](const auto& items) { closest_pair_in_bvh(items, plan.bvh, rays, test_a, test_b, t_min, hits); });
  closest_unbounded(plan, a, t_min, hit_a);
  closest_unbounded(plan, b, t_min, hit_b);
}

void closest_hits_of_packet(const RenderPlan& plan, int count, const Ray* const* rays, const RayBoxTest* const* tests,
                            double t_min, Hit* const* hits) {
  for (int r = 0; r < count; ++r) *hits[r] = Hit{};
  if (!plan.bvh.empty())
    with_items(plan, [&](const auto& items) {
      if (plan.avx2)
        closest_packet_in_bvh_avx2(items, plan.bvh, count, rays, tests, t_min, hits, plan.triangle_lanes);
      else
        closest_packet_in_bvh(items, plan.bvh, count, rays, tests, t_min, hits);
    });
  for (int r = 0; r < count; ++r) closest_unbounded(plan, *rays[r], t_min, *hits[r]);
}

bool occluded(const RenderPlan& plan, const Ray& ray, double t_min, double t_max, const ShadowOrigin& origin,
              OccluderHint* hint, const LightBuffer* cells) {
  if (occluded_unbounded(plan, ray, t_min, t_max, origin)) return true;
  if (plan.bvh.empty()) return false;
  if (cells == nullptr)
    return with_items(plan, [&](const auto& items) {
      return occluded_in_bvh(items, plan.bvh, ray, t_min, t_max, origin, hint);
    });
  // Most shadow rays meet nothing, and an empty cell tells so here, before the walks' dispatch
  // on the kind of items and without the slab constants; and without the hint, which cannot
  // block a ray that no subtree of its cell can (light_buffer.h). The hint is forgotten, as the
  // walk forgets it where the ray is lit.
  const std::span<const std::int32_t> subtrees = cells->subtrees_for(ray, t_max);
  if (subtrees.empty()) {
    if (hint != nullptr) hint->at = {};
    return false;
  }
  return with_items(plan, [&](const auto& items) {
    return occluded_in_cells(items, plan.bvh, subtrees, ray, t_min, t_max, origin, hint);
  });
}

void occluded_rays(const RenderPlan& plan, std::span<const ShadowRay> rays, double t_min, const LightBuffer* cells,
                   std::uint8_t* shadowed) {
  // The rays the BVH must answer, a packet at a time (their indices in `rays`).
  int pending[kPacketRays];
  int waiting = 0;
  const auto trace_pending = [&] {
    const ShadowRay* packet[kPacketRays];
    union Tests {  // made in place, as RayBoxTest has no default
      RayBoxTest of[kPacketRays];
      Tests() {}
    } tests;
    const RayBoxTest* test_of[kPacketRays];
    for (int r = 0; r < waiting; ++r) {
      packet[r] = &rays[static_cast<std::size_t>(pending[r])];
      test_of[r] = new (&tests.of[r]) RayBoxTest(packet[r]->ray);
    }
    std::uint8_t answers[kPacketRays];
    if (waiting > 1 && RayPacketBoxTest::same_signs(test_of, waiting)) {
      with_items(plan, [&](const auto& items) {
        if (plan.avx2)
          occluded_packet_in_bvh_avx2(items, plan.bvh, waiting, packet, test_of, t_min, answers, plan.triangle_lanes);
        else
          occluded_packet_in_bvh(items, plan.bvh, waiting, packet, test_of, t_min, answers);
      });
    } else {
      for (int r = 0; r < waiting; ++r)
        answers[r] = with_items(plan, [&](const auto& items) {
          return occluded_in_bvh(items, plan.bvh, packet[r]->ray, t_min, packet[r]->t_max, packet[r]->origin, nullptr);
        });
    }
    for (int r = 0; r < waiting; ++r) shadowed[pending[r]] = answers[r];
    waiting = 0;
  };
  for (std::size_t k = 0; k < rays.size(); ++k) {
    const ShadowRay& r = rays[k];
    shadowed[k] = occluded_unbounded(plan, r.ray, t_min, r.t_max, r.origin);
    if (shadowed[k] != 0 || plan.bvh.empty()) continue;
    if (cells != nullptr && cells->subtrees_for(r.ray, r.t_max).empty()) continue;  // nothing in its direction
    pending[waiting++] = static_cast<int>(k);
    if (waiting == kPacketRays) trace_pending();
  }
  if (waiting > 0) trace_pending();
}

Surface surface_at(const RenderPlan& plan, const Ray& ray, const Hit& hit) {
  Surface s;
  s.point = ray.origin + hit.t * ray.direction;
  const Vec3 shading = visit_kind(hit.kind, [&]<class P>(std::type_identity<P>) {
    const KindStore<P>& store = plan.store<P>();
    const PrimInfo& info = info_item(store, hit.prim);
    s.material = info.material;
    s.object = info.object;
    const Normals n = normals_item(store, hit.prim, s.point, hit);
    s.outward = n.outward;
    return n.shading;
  });
  // Face-forward against the ray, as POV-Ray does (also for interpolated normals).
  s.normal = glm::dot(shading, ray.direction) > 0 ? -shading : shading;
  return s;
}

}  // namespace phong
