// The Phong reflection model of docs/model.md, one sample at a time:
//   I = Ia·Ka·O + Σ_i Ip_i · f_att,i(d_i) · S_i · ( Kd·O·max(L_i·N, 0) + Ks·max(V·R_i, 0)^n )
// with the specular term of a light only where L_i·N > 0. Terms are returned separately so
// the renderer can write each as its own layer.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include <glm/geometric.hpp>

#include "renderer/trace.h"
#include "scene/vector_math.h"

namespace phong {

struct Terms {
  Color ambient{0, 0, 0};
  Color diffuse{0, 0, 0};
  Color specular{0, 0, 0};
};

// base^n for the highlight, base = max(V·R, 0) in [0, 1]. A whole exponent up to 1024 (those of
// every bench scene and of most written by hand) by repeated squaring: at most 20
// multiplications instead of a call to pow (field-87 and spheres100 trace 2.5–4 % faster).
// Squaring doubles the relative error it is given, so the result is within (n − 1)·2^−53 of
// the exact power (1.1e-13 at n = 1024, against the 1e-12 this project allows), where pow is
// within an ulp; other exponents take pow. 0^0 = 1, as pow has it.
inline constexpr double kSquaredExponentMax = 1024;  // the largest exponent taken by squaring
inline double highlight_power(double base, double n) {
  if (!(n >= 0 && n <= kSquaredExponentMax) || n != static_cast<int>(n)) return std::pow(base, n);
  double result = 1;
  for (unsigned e = static_cast<unsigned>(n);; base *= base) {
    if (e & 1u) result *= base;
    if ((e >>= 1) == 0) return result;
  }
}

// f_att(d) is the scene's attenuation_factor (scene/scene.h), for point lights only.

// The shadow ray toward L leaving the surface of `hit`: a ray leaving a planar primitive, or a
// convex one outwards, cannot meet it again, so every hit on it is skipped (the kind's
// ShadowRule).
inline ShadowOrigin shadow_origin(const Hit& hit, const Surface& surface, const Vec3& L) {
  ShadowOrigin o;
  o.kind = hit.kind;
  o.prim = hit.prim;
  o.skip = shadow_rule(hit.kind) == ShadowRule::flat || glm::dot(surface.outward, L) > 0;
  return o;
}

// The unit vector L from P toward the light and the distance d to it (∞ for a directional
// light); false where a point light sits at P (d = 0: no direction to it).
inline bool toward_light(const LightPlan& light, const Vec3& P, Vec3& L, double& d) {
  if (light.type == LightType::point) {
    const Vec3 to_light = light.position - P;
    d = safe_length(to_light);
    if (d == 0) return false;
    L = to_light / d;
  } else {
    L = light.to_light;
    d = std::numeric_limits<double>::infinity();
  }
  return true;
}

// N·L, clamped to 1 (a unit N and L may round just above it).
inline double n_dot_l(const Vec3& N, const Vec3& L) { return std::min(glm::dot(N, L), 1.0); }

// f_att(d) of a light at distance d: its attenuation_factor for a point light, 1 for a
// directional one.
inline double attenuation_of(const LightPlan& light, double d) {
  return light.type == LightType::point ? attenuation_factor(light.attenuation, d) : 1.0;
}

// The shadow ray along L (at distance d from the light) leaving the surface, written field by
// field where it is kept: a ShadowRay made apart and copied in is read back in wide loads the
// CPU cannot forward from the narrow stores that made it (a third of field-87's trace).
inline void shadow_ray_along(const RenderPlan& plan, const LightPlan& light, const Vec3& L, double d, const Hit& hit,
                             const Surface& surface, ShadowRay& ray) {
  ray.ray.origin = surface.point;
  ray.ray.direction = L;
  ray.t_max = light.type == LightType::point ? d - plan.epsilon : d;
  ray.origin = shadow_origin(hit, surface, L);
}

// The shadow ray the shading traces toward `light` from the surface of `hit`, by its decisions
// in its order (add_light, shading.cpp), or none where it traces none: the light sits on the
// surface, lies behind it (N·L ≤ 0), is beyond a windowed light's reach (f_att = 0) or casts
// no shadows. render.cpp traces a few rows' at once (occluded_rays) and hands the shading the
// answers (ShadeScratch::shadowed).
inline bool shadow_ray(const RenderPlan& plan, const LightPlan& light, const Hit& hit, const Surface& surface,
                       ShadowRay& ray) {
  Vec3 L;
  double d;
  if (!light.shadows || !toward_light(light, surface.point, L, d)) return false;
  if (!(n_dot_l(surface.normal, L) > 0)) return false;
  if (plan.features.attenuation && attenuation_of(light, d) == 0) return false;
  shadow_ray_along(plan, light, L, d, hit, surface, ray);
  return true;
}
// A light's shadow answer for a sample (ShadeScratch::shadowed): traced lit (0), traced
// shadowed (1), or no ray asked for.
inline constexpr std::uint8_t kNoShadowRay = 2;

// The lights that may reach P where plan.cull_lights, in ascending index order: every light that
// is not windowed, and the windowed ones whose padded box holds P (so every light whose f_att
// at P is not 0), in `lights`, which it returns.
const std::vector<int>& lights_in_range(const RenderPlan& plan, const Vec3& P, std::vector<int>& lights);

// Shades the surface seen by `ray` (V = −ray.direction), with shadow rays as lights require.
// The generic path: every light, every term (the reference the specialised paths must equal).
Terms shade(const RenderPlan& plan, const Ray& ray, const Hit& hit, const Surface& surface);

// What the generic path decided for one light at one sample, in the order of docs/model.md's
// tests (`phong explain`, renderer/explain.h). Recorded by the very code that shades.
enum class LightOutcome : unsigned char {
  lit,         // contributes `diffuse` + `specular` (either may still be 0: kd = 0, ks = 0, black light)
  on_surface,  // d = 0: no direction to the light
  behind,      // N·L ≤ 0: no diffuse, no specular, no shadow ray
  out_of_range,  // f_att = 0 (at or beyond a windowed light's radius): no shadow ray either
  shadowed,    // the shadow ray met an object: S = 0
};
const char* to_string(LightOutcome outcome);

struct LightRecord {
  int index = -1;            // in RenderPlan::lights (= the scene's "lights")
  LightOutcome outcome = LightOutcome::lit;
  Vec3 L{0, 0, 0};           // unit, towards the light (0 for on_surface)
  double d = 0;              // distance to a point light; +∞ for a directional light
  double n_dot_l = 0;        // min(N·L, 1), as the diffuse term uses it
  double v_dot_r = 0;        // clamp(V·R, 0, 1), the base of the highlight's power (computed
                             // wherever L is defined, even where the term is not used)
  double f_att = 1;          // f_att(d); 1 for directional lights and where never reached
  bool f_att_known = false;  // false when a test before the attenuation ended the light
  bool shadow_traced = false;  // a shadow ray was traced (light casts shadows, lit so far)
  double shadow_t_max = 0;   // the shadow ray's range (ε, shadow_t_max)
  ShadowOrigin shadow_origin;  // the primitive the shadow ray leaves from, and whether it is skipped
  Color diffuse{0, 0, 0};    // exactly what was added to Terms::diffuse, in light order
  Color specular{0, 0, 0};   // exactly what was added to Terms::specular
};

// shade() with every light's decisions appended to `lights` (cleared first): the generic
// path's template with its recording switch on, so the same expressions in the same order, each
// light's contribution computed once and both added and recorded; the terms are bit for bit
// those shade() returns (tests/renderer/explain_test.cpp). The fast paths never record.
Terms shade_recorded(const RenderPlan& plan, const Ray& ray, const Hit& hit, const Surface& surface,
                     std::vector<LightRecord>& lights);

// The shading path for this plan, chosen once per render: specialised to plan.features
// (no specular, attenuation or shadow code where the scene has none) and visiting only the
// lights in range when plan.cull_lights. Bit-identical to shade() for every sample.
//
// The fast paths keep per-thread state between samples (ShadeScratch): the caller owns one per
// thread and render, made before its first sample. It is not a thread_local on purpose: glibc
// registers a thread_local's destructor under the dynamic loader's lock, which a dlopen on
// another thread holds for its whole run (the phong executable loads OpenImageIO so, from the
// start of main), and a render's first sample then waited ~0.3 s for the load
// (tests/renderer/loader_lock_test.cpp).
struct ShadeScratch {
  std::vector<int> lights;           // the lights in range of the current point (plan.cull_lights)
  std::vector<OccluderHint> hints;   // each light's last occluder, indexed like RenderPlan::lights
  // Where plan.shadow_packets: the sample's shadow answers, indexed like RenderPlan::lights, as
  // render.cpp traced them ahead; null where it did not (each ray is then traced as it comes).
  const std::uint8_t* shadowed = nullptr;
  // Where plan.shade_lanes: each light's state for a group of samples (renderer/shade_lanes.h),
  // and where the lights are culled too, the lights in range of some sample of the group,
  // ascending, with each light's lanes in range as bits (indexed like RenderPlan::lights, 0
  // between groups).
  std::vector<struct LightLanes> light_lanes;
  std::vector<int> group_lights;
  std::vector<std::uint8_t> group_lanes;
  explicit ShadeScratch(const RenderPlan& plan);
  ~ShadeScratch();
};
using ShadeFunction = Terms (*)(const RenderPlan& plan, const Ray& ray, const Hit& hit, const Surface& surface,
                                ShadeScratch& scratch);
ShadeFunction shade_function(const RenderPlan& plan);

}  // namespace phong
