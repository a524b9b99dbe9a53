// Ray queries against a RenderPlan: the closest hit (for camera rays) and any hit (for shadow
// rays, which stop at the first occluder), then the surface at a hit, computed once.
#pragma once

#include <cstdint>
#include <span>

#include "renderer/render_plan.h"

namespace phong {

// The closest hit with t in (t_min, ∞), or a hit with found() == false.
Hit closest_hit(const RenderPlan& plan, const Ray& ray, double t_min);
// The same, with the ray's slab-test constants made by the caller (RayBoxTest(ray)), so that
// it can make many rays' ahead of tracing them (render.cpp).
Hit closest_hit(const RenderPlan& plan, const Ray& ray, const RayBoxTest& test, double t_min);

// closest_hit of two rays, with their slab-test constants: where their directions have the same
// sign bits, one walk of the BVH tests both rays' boxes at once (traverse_pair, bvh.h); else
// one walk each. Each hit is bit for bit the one closest_hit gives its ray.
void closest_hits(const RenderPlan& plan, const Ray& a, const RayBoxTest& test_a, const Ray& b,
                  const RayBoxTest& test_b, double t_min, Hit& hit_a, Hit& hit_b);

// closest_hit of `count` (2 … kPacketRays) rays, rays[r] with its slab-test constants tests[r],
// into *hits[r], for rays whose directions have the same sign bits (RayPacketBoxTest::
// same_signs): one walk of the BVH tests each node once for all of them (traverse_packet,
// bvh.h). Each hit is bit for bit the one closest_hit gives its ray.
inline constexpr int kPacketRays = kMaxPacketRays;  // bvh.h: the most traverse_packet walks
void closest_hits_of_packet(const RenderPlan& plan, int count, const Ray* const* rays, const RayBoxTest* const* tests,
                            double t_min, Hit* const* hits);

// The primitive a shadow ray leaves from. A ray leaving a planar primitive can never hit it
// again, nor can one leaving a convex primitive outwards (its kind's ShadowRule,
// renderer/kinds/common.h); such self-hits are skipped outright, which is exact at every scale,
// where a distance tolerance alone would fail at grazing angles.
struct ShadowOrigin {
  PrimKind kind{};
  int prim = -1;
  bool skip = false;  // true: ignore every hit on this primitive

  bool skips(PrimKind k, int index) const { return skip && k == kind && index == prim; }
};

// The last occluder the shadow rays toward one light met, which the next shadow ray toward it
// tries first (POV-Ray's trick): from nearby points it usually meets the same one, and is then
// answered without walking the tree. Exact, i.e. the answer is always the walk's: the hinted
// primitive counts only if the ray also passes its leaf's box with the same slab test, and as
// every ancestor's box holds the leaf's and that test is monotone in the box's bounds (rounding
// is monotone), the walk would reach that leaf and test that primitive too.
struct OccluderHint {
  BvhSlot at;                  // the occluder's place in the BVH; any place (even a stale one) is safe
  std::uint64_t answered = 0;  // shadow rays the hint answered (for tests)
};

// True if something lies on the ray at t in (t_min, t_max). With a hint: tried before the tree
// walk, and then set to the occluder the walk finds, or to none when the ray is not occluded.
// With `cells`, the light buffer of the light the ray runs straight at (its direction the unit
// vector toward it): only the subtrees of the ray's cell are walked, which gives the same
// answer (light_buffer.h); where the cell lists none, only the unbounded kinds are tested, and
// the hint, which could not block the ray either, is set to none without being tried.
bool occluded(const RenderPlan& plan, const Ray& ray, double t_min, double t_max, const ShadowOrigin& origin,
              OccluderHint* hint = nullptr, const LightBuffer* cells = nullptr);

// One shadow ray as occluded() takes it.
struct ShadowRay {
  Ray ray;
  double t_max = 0;
  ShadowOrigin origin;
};

// occluded(plan, r.ray, t_min, r.t_max, r.origin, nullptr, cells) of each of `rays`, into
// shadowed[k] (1 or 0), for rays toward one light (`cells`: its light buffer, or null): a ray
// whose cell is empty is answered there, and the rest are traced kPacketRays at a time, in
// order, in one walk of the BVH where their signs agree (traverse_packet, bvh.h). The same
// answers as occluded()'s, which depend on no order of walking.
void occluded_rays(const RenderPlan& plan, std::span<const ShadowRay> rays, double t_min, const LightBuffer* cells,
                   std::uint8_t* shadowed);

struct Surface {
  Vec3 point{0, 0, 0};
  Vec3 normal{0, 0, 1};  // unit, turned to face the ray origin (N·D ≤ 0)
  Vec3 outward{0, 0, 1};  // unit, before face-forwarding (geometric for triangles)
  int material = 0;
  int object = 0;
};

Surface surface_at(const RenderPlan& plan, const Ray& ray, const Hit& hit);

}  // namespace phong
