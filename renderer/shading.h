// The Phong reflection model of docs/model.md, one sample at a time:
//   I = Ia·Ka·O + Σ_i Ip_i · f_att,i(d_i) · S_i · ( Kd·O·max(L_i·N, 0) + Ks·max(V·R_i, 0)^n )
// with the specular term of a light only where L_i·N > 0. Terms are returned separately so
// the renderer can write each as its own layer.
#pragma once

#include "renderer/trace.h"

namespace phong {

struct Terms {
  Color ambient{0, 0, 0};
  Color diffuse{0, 0, 0};
  Color specular{0, 0, 0};
};

// f_att(d) is the scene's attenuation_factor (scene/scene.h), for point lights only.

// The shadow ray toward L leaving the surface of `hit`: a ray leaving a planar primitive, or a
// convex one outwards, cannot meet it again, so every hit on it is skipped (the kind's
// ShadowRule).
ShadowOrigin shadow_origin(const Hit& hit, const Surface& surface, const Vec3& L);

// Shades the surface seen by `ray` (V = −ray.direction), with shadow rays as lights require.
// The generic path: every light, every term (the reference the specialised paths must equal).
Terms shade(const RenderPlan& plan, const Ray& ray, const Hit& hit, const Surface& surface);

// The shading path for this plan, chosen once per render: specialised to plan.features
// (no specular, attenuation or shadow code where the scene has none) and visiting only the
// lights in range when plan.cull_lights. Bit-identical to shade() for every sample.
using ShadeFunction = Terms (*)(const RenderPlan& plan, const Ray& ray, const Hit& hit, const Surface& surface);
ShadeFunction shade_function(const RenderPlan& plan);

}  // namespace phong
