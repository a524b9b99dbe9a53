// Ray queries against a RenderPlan: the closest hit (for camera rays) and any hit (for shadow
// rays, which stop at the first occluder), then the surface at a hit, computed once.
#pragma once

#include "renderer/render_plan.h"

namespace phong {

// The closest hit with t in (t_min, ∞), or a hit with found() == false.
Hit closest_hit(const RenderPlan& plan, const Ray& ray, double t_min);

// The primitive a shadow ray leaves from. A ray leaving a planar primitive can never hit it
// again, nor can one leaving a convex primitive outwards (its kind's ShadowRule,
// renderer/kinds/common.h); such self-hits are skipped outright, which is exact at every scale,
// where a distance tolerance alone would fail at grazing angles.
struct ShadowOrigin {
  PrimKind kind{};
  int prim = -1;
  bool skip = false;  // true: ignore every hit on this primitive
};

// True if something lies on the ray at t in (t_min, t_max).
bool occluded(const RenderPlan& plan, const Ray& ray, double t_min, double t_max, const ShadowOrigin& origin);

struct Surface {
  Vec3 point{0, 0, 0};
  Vec3 normal{0, 0, 1};  // unit, turned to face the ray origin (N·D ≤ 0)
  Vec3 outward{0, 0, 1};  // unit, before face-forwarding (geometric for triangles)
  int material = 0;
  int object = 0;
};

Surface surface_at(const RenderPlan& plan, const Ray& ray, const Hit& hit);

}  // namespace phong
