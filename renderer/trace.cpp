// Closest-hit and any-hit queries: the BVH for bounded primitives, a loop for the unbounded
// kinds (planes). Every per-kind step is one visit_kind over renderer/kinds.h's list.
#include "renderer/trace.h"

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

bool intersect_ref(const RenderPlan& plan, const PrimRef& ref, const Ray& ray, double t_min, Hit& hit) {
  return visit_kind(ref.kind, [&]<class P>(std::type_identity<P>) {
    return intersect_one<P>(plan, ref.index, ray, t_min, hit);
  });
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

}  // namespace

Hit closest_hit(const RenderPlan& plan, const Ray& ray, double t_min) {
  return closest_hit(plan, ray, RayBoxTest(ray), t_min);
}

Hit closest_hit(const RenderPlan& plan, const Ray& ray, const RayBoxTest& test, double t_min) {
  Hit hit;
  traverse<false>(plan.bvh, test, t_min, hit.t, [&](std::int32_t item, double& t_max) {
    if (!intersect_ref(plan, plan.bvh_prims[static_cast<std::size_t>(item)], ray, t_min, hit)) return false;
    t_max = hit.t;
    return true;
  });
  for_each_unbounded(plan, [&]<class P>(std::type_identity<P>, int i) {
    intersect_one<P>(plan, i, ray, t_min, hit);
    return false;
  });
  return hit;
}

bool occluded(const RenderPlan& plan, const Ray& ray, double t_min, double t_max, const ShadowOrigin& origin,
              OccluderHint* hint) {
  auto skipped = [&](PrimKind kind, int index) { return origin.skip && kind == origin.kind && index == origin.prim; };
  auto blocks = [&](std::int32_t item) {
    const PrimRef& ref = plan.bvh_prims[static_cast<std::size_t>(item)];
    if (skipped(ref.kind, ref.index)) return false;
    Hit hit;
    hit.t = t_max;
    return intersect_ref(plan, ref, ray, t_min, hit);
  };
  const bool unbounded = for_each_unbounded(plan, [&]<class P>(std::type_identity<P>, int i) {
    if (skipped(kind_of<P>, i)) return false;
    Hit hit;
    hit.t = t_max;
    return intersect_one<P>(plan, i, ray, t_min, hit);
  });
  if (unbounded) return true;
  const Bvh& bvh = plan.bvh;
  if (bvh.empty()) return false;
  const RayBoxTest test(ray);
  if (hint != nullptr && hint->at.node >= 0 && static_cast<std::size_t>(hint->at.node) < bvh.nodes.size()) {
    const BvhNode& leaf = bvh.nodes[static_cast<std::size_t>(hint->at.node)];
    if (leaf.count > 0 && hint->at.slot >= leaf.offset && hint->at.slot < leaf.offset + leaf.count &&
        test.hits(leaf, t_min, t_max) && blocks(bvh.items[static_cast<std::size_t>(hint->at.slot)])) {
      ++hint->answered;
      return true;
    }
  }
  BvhSlot at;
  const bool found = traverse<true>(bvh, test, t_min, t_max, [&](std::int32_t item, double&) { return blocks(item); }, &at);
  // Lit: forget the hint, so that rays in the light do not pay for trying it.
  if (hint != nullptr) hint->at = at;
  return found;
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
