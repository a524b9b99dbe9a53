// Phong shading of one surface sample. Symbols follow docs/phong-model.md.
#include "renderer/shading.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

namespace phong {

double attenuation(const Attenuation& a, double d) {
  switch (a.model) {
    case AttenuationModel::none: return 1.0;
    case AttenuationModel::inverse_square: {
      const double dd = std::max(d, a.min_distance);
      return 1.0 / (dd * dd);
    }
    case AttenuationModel::windowed:
      if (d >= a.radius) return 0.0;
      return std::max(1.0 - std::pow(d / a.radius, a.exponent), 0.0);
    case AttenuationModel::pov_fade: return 2.0 / (1.0 + std::pow(d / a.distance, a.power));
  }
  return 1.0;
}

namespace {

// A shadow ray leaving a planar primitive, or a convex one outwards, cannot meet it again.
ShadowOrigin shadow_origin(const Hit& hit, const Surface& surface, const Vec3& L) {
  ShadowOrigin o;
  o.kind = hit.kind;
  o.prim = hit.prim;
  switch (hit.kind) {
    case PrimKind::plane:
    case PrimKind::triangle: o.skip = true; break;
    case PrimKind::sphere:
    case PrimKind::ellipsoid:
    case PrimKind::box:
    case PrimKind::oriented_box: o.skip = glm::dot(surface.outward, L) > 0; break;
  }
  return o;
}

}  // namespace

Terms shade(const RenderPlan& plan, const Ray& ray, const Hit& hit, const Surface& surface) {
  const Material& m = plan.materials[static_cast<std::size_t>(surface.material)];
  const Color& O = m.color;
  const Vec3& N = surface.normal;
  const Vec3 V = -ray.direction;
  const Vec3& P = surface.point;

  Terms terms;
  terms.ambient = plan.ambient * m.ka * O;  // Ia·Ka·O

  for (const LightPlan& light : plan.lights) {
    Vec3 L;
    double d;
    if (light.type == LightType::point) {
      const Vec3 to_light = light.position - P;
      d = glm::length(to_light);
      if (d == 0) continue;  // the light sits on the surface: no direction to it
      L = to_light / d;
    } else {
      L = light.to_light;
      d = std::numeric_limits<double>::infinity();
    }
    const double NdotL = std::min(glm::dot(N, L), 1.0);
    if (NdotL <= 0) continue;  // light behind the surface: no diffuse, no specular, no shadow ray
    const double f_att = light.type == LightType::point ? attenuation(light.attenuation, d) : 1.0;
    if (f_att == 0) continue;  // beyond a windowed light's radius
    if (light.shadows) {
      const double t_max = light.type == LightType::point ? d - plan.epsilon : d;
      if (occluded(plan, {P, L}, plan.epsilon, t_max, shadow_origin(hit, surface, L))) continue;  // S_i = 0
    }
    const Color Ip = light.intensity * f_att;
    terms.diffuse += Ip * (m.kd * NdotL) * O;  // Ip·f_att·Kd·O·(L·N)
    if (m.ks > 0) {
      const Vec3 R = 2.0 * NdotL * N - L;    // L mirrored about N
      const double VdotR = std::clamp(glm::dot(V, R), 0.0, 1.0);  // clamped before pow
      terms.specular += Ip * (m.ks * std::pow(VdotR, m.n));  // Ip·f_att·Ks·max(V·R,0)^n
    }
  }
  return terms;
}

}  // namespace phong
