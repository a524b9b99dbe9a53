// Phong shading of one surface sample. Symbols follow docs/model.md.
#include "renderer/shading.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

#include <glm/geometric.hpp>

#include "renderer/shade_lanes.h"
#include "scene/vector_math.h"

namespace phong {

namespace {

// One light's contribution, added to `terms`. The k* flags drop code a scene cannot use;
// with every flag true this is the generic path. Each dropped branch is one whose result is
// fixed for the scene: ks = 0 skips the specular term anyway, f_att = 1 multiplies exactly,
// and a light without shadows never traces one.
//
// kRecord (the generic path only, for explain_pixel): also writes every decision and each
// contribution to *rec. Each recorded value is the very one the shading uses; without kRecord
// the code is exactly the unrecorded form.
//
// `hint` (the fast paths, where plan.occluder_hints): the light's last occluder, tried first by
// its shadow ray (exact: trace.h); null on the generic path. kCells (the fast paths, where some
// light has a light buffer): the shadow ray tests its cell's subtrees (exact: light_buffer.h).
// kAnswered (the fast paths, where plan.shadow_packets): `answer` is the light's shadow answer
// for this sample, traced ahead with the row's (render.cpp); where it is null or no ray was
// asked for, the ray is traced here (the same answer either way).
template <bool kSpecular, bool kAttenuation, bool kShadows, bool kRecord = false, bool kCells = false,
          bool kAnswered = false>
inline void add_light(const RenderPlan& plan, const LightPlan& light, const Material& m, const Vec3& P,
                      const Vec3& N, const Vec3& V, const Hit& hit, const Surface& surface, Terms& terms,
                      [[maybe_unused]] LightRecord* rec = nullptr, [[maybe_unused]] OccluderHint* hint = nullptr,
                      [[maybe_unused]] const std::uint8_t* answer = nullptr) {
  const Color& O = m.color;
  Vec3 L;
  double d;
  if (!toward_light(light, P, L, d)) {  // the light sits on the surface: no direction to it
    if constexpr (kRecord) {
      rec->d = 0;
      rec->outcome = LightOutcome::on_surface;
    }
    return;
  }
  const double NdotL = n_dot_l(N, L);
  if constexpr (kRecord) {
    rec->L = L;
    rec->d = d;
    rec->n_dot_l = NdotL;
    const Vec3 R = 2.0 * NdotL * N - L;  // as below, for the record even where unused
    rec->v_dot_r = std::clamp(glm::dot(V, R), 0.0, 1.0);
  }
  if (NdotL <= 0) {  // light behind the surface: no diffuse, no specular, no shadow ray
    if constexpr (kRecord) rec->outcome = LightOutcome::behind;
    return;
  }
  double f_att = 1.0;
  if constexpr (kAttenuation) {
    f_att = attenuation_of(light, d);
    if constexpr (kRecord) {
      rec->f_att = f_att;
      rec->f_att_known = true;
    }
    if (f_att == 0) {  // beyond a windowed light's radius: no shadow ray either
      if constexpr (kRecord) rec->outcome = LightOutcome::out_of_range;
      return;
    }
  }
  if constexpr (kShadows) {
    if (light.shadows) {
      ShadowRay shadow;
      shadow_ray_along(plan, light, L, d, hit, surface, shadow);
      if constexpr (kRecord) {
        rec->shadow_traced = true;
        rec->shadow_t_max = shadow.t_max;
        rec->shadow_origin = shadow.origin;
      }
      const LightBuffer* cells = nullptr;
      if constexpr (kCells || kAnswered) cells = light.cells.empty() ? nullptr : &light.cells;
      bool shadowed;
      if constexpr (kAnswered) {
        assert(answer == nullptr || *answer != kNoShadowRay);  // shadow_ray() decides as above
        shadowed = answer != nullptr && *answer != kNoShadowRay
                       ? *answer != 0
                       : occluded(plan, shadow.ray, plan.epsilon, shadow.t_max, shadow.origin, nullptr, cells);
      } else {
        shadowed = occluded(plan, shadow.ray, plan.epsilon, shadow.t_max, shadow.origin, hint, cells);
      }
      if (shadowed) {  // S_i = 0
        if constexpr (kRecord) rec->outcome = LightOutcome::shadowed;
        return;
      }
    }
  }
  const Color Ip = kAttenuation ? light.intensity * f_att : light.intensity;
  const Color diffuse = Ip * (m.kd * NdotL) * O;  // Ip·f_att·Kd·O·(L·N)
  terms.diffuse += diffuse;
  if constexpr (kRecord) {
    rec->outcome = LightOutcome::lit;
    rec->diffuse = diffuse;
  }
  if constexpr (kSpecular) {
    if (m.ks > 0) {
      const Vec3 R = 2.0 * NdotL * N - L;                          // L mirrored about N
      const double VdotR = std::clamp(glm::dot(V, R), 0.0, 1.0);  // clamped before pow
      const Color specular = Ip * (m.ks * highlight_power(VdotR, m.n));  // Ip·f_att·Ks·max(V·R,0)^n
      terms.specular += specular;
      if constexpr (kRecord) {
        rec->v_dot_r = VdotR;
        rec->specular = specular;
      }
    }
  }
}

template <bool kSpecular, bool kAttenuation, bool kShadows, bool kCull, bool kRecord, bool kHints = false,
          bool kCells = false, bool kAnswered = false>
inline Terms shade_impl(const RenderPlan& plan, const Ray& ray, const Hit& hit, const Surface& surface,
                        [[maybe_unused]] ShadeScratch* scratch, [[maybe_unused]] std::vector<LightRecord>* records) {
  const Material& m = plan.materials[static_cast<std::size_t>(surface.material)];
  const Vec3& N = surface.normal;
  const Vec3 V = -ray.direction;
  const Vec3& P = surface.point;

  Terms terms;
  terms.ambient = plan.ambient * m.ka * m.color;  // Ia·Ka·O
  [[maybe_unused]] OccluderHint* hints = nullptr;
  if constexpr (kHints) hints = scratch->hints.data();
  if constexpr (kCull) {
    for (int i : lights_in_range(plan, P, scratch->lights))
      add_light<kSpecular, kAttenuation, kShadows, false, kCells>(plan, plan.lights[static_cast<std::size_t>(i)], m, P,
                                                                  N, V, hit, surface, terms, nullptr,
                                                                  kHints ? hints + i : nullptr);
  } else if constexpr (kRecord) {
    static_assert(kSpecular && kAttenuation && kShadows, "only the generic path records");
    records->assign(plan.lights.size(), LightRecord{});
    for (std::size_t i = 0; i < plan.lights.size(); ++i) {
      LightRecord& rec = (*records)[i];
      rec.index = static_cast<int>(i);
      add_light<true, true, true, true>(plan, plan.lights[i], m, P, N, V, hit, surface, terms, &rec);
    }
  } else {
    [[maybe_unused]] const std::uint8_t* answers = nullptr;
    if constexpr (kAnswered) answers = scratch->shadowed;
    for (std::size_t i = 0; i < plan.lights.size(); ++i)
      add_light<kSpecular, kAttenuation, kShadows, false, kCells, kAnswered>(
          plan, plan.lights[i], m, P, N, V, hit, surface, terms, nullptr, kHints ? hints + i : nullptr,
          kAnswered && answers != nullptr ? answers + i : nullptr);
  }
  return terms;
}

// The ShadeFunction of each path (no recording).
template <bool kSpecular, bool kAttenuation, bool kShadows, bool kCull, bool kHints = false, bool kCells = false,
          bool kAnswered = false>
Terms shade_with(const RenderPlan& plan, const Ray& ray, const Hit& hit, const Surface& surface,
                 ShadeScratch& scratch) {
  return shade_impl<kSpecular, kAttenuation, kShadows, kCull, false, kHints, kCells, kAnswered>(plan, ray, hit, surface,
                                                                                                &scratch, nullptr);
}

// Occluder hints and light buffers only where there are shadow rays to use them; answers
// traced ahead (plan.shadow_packets, never with culled lights) take the place of both.
template <bool kSpecular, bool kAttenuation, bool kShadows, bool kCull>
ShadeFunction pick_shadow_paths(bool hints, bool cells, bool answered) {
  if constexpr (kShadows && !kCull) {
    if (answered) return &shade_with<kSpecular, kAttenuation, kShadows, kCull, false, false, true>;
  }
  if constexpr (kShadows) {
    if (hints && cells) return &shade_with<kSpecular, kAttenuation, kShadows, kCull, true, true>;
    if (hints) return &shade_with<kSpecular, kAttenuation, kShadows, kCull, true, false>;
    if (cells) return &shade_with<kSpecular, kAttenuation, kShadows, kCull, false, true>;
  }
  return &shade_with<kSpecular, kAttenuation, kShadows, kCull, false, false>;
}

template <bool kSpecular, bool kAttenuation, bool kShadows>
ShadeFunction pick(bool cull, bool hints, bool cells, bool answered) {
  return cull ? pick_shadow_paths<kSpecular, kAttenuation, kShadows, true>(hints, cells, answered)
              : pick_shadow_paths<kSpecular, kAttenuation, kShadows, false>(hints, cells, answered);
}

template <bool kSpecular, bool kAttenuation>
ShadeFunction pick(bool shadows, bool cull, bool hints, bool cells, bool answered) {
  return shadows ? pick<kSpecular, kAttenuation, true>(cull, hints, cells, answered)
                 : pick<kSpecular, kAttenuation, false>(cull, hints, cells, answered);
}

template <bool kSpecular>
ShadeFunction pick(bool attenuation, bool shadows, bool cull, bool hints, bool cells, bool answered) {
  return attenuation ? pick<kSpecular, true>(shadows, cull, hints, cells, answered)
                     : pick<kSpecular, false>(shadows, cull, hints, cells, answered);
}

}  // namespace

const std::vector<int>& lights_in_range(const RenderPlan& plan, const Vec3& P, std::vector<int>& lights) {
  lights.clear();
  const std::size_t always = plan.always_lit.size();
  lights.insert(lights.end(), plan.always_lit.begin(), plan.always_lit.end());
  visit_containing(plan.light_bvh, P, [&](std::int32_t item) {
    lights.push_back(plan.culled_lights[static_cast<std::size_t>(item)]);
  });
  if (lights.size() > always + 1) std::sort(lights.begin() + static_cast<std::ptrdiff_t>(always), lights.end());
  if (always > 0 && lights.size() > always)
    std::inplace_merge(lights.begin(), lights.begin() + static_cast<std::ptrdiff_t>(always), lights.end());
  return lights;
}

ShadeScratch::ShadeScratch(const RenderPlan& plan) : hints(plan.lights.size()) {
  lights.reserve(plan.lights.size());
  if (!plan.shade_lanes) return;
  light_lanes.resize(plan.lights.size());
  if (plan.cull_lights) {
    group_lights.reserve(plan.lights.size());
    group_lanes.assign(plan.lights.size(), 0);
  }
}
ShadeScratch::~ShadeScratch() = default;

Terms shade(const RenderPlan& plan, const Ray& ray, const Hit& hit, const Surface& surface) {
  return shade_impl<true, true, true, false, false>(plan, ray, hit, surface, nullptr, nullptr);
}

Terms shade_recorded(const RenderPlan& plan, const Ray& ray, const Hit& hit, const Surface& surface,
                     std::vector<LightRecord>& lights) {
  return shade_impl<true, true, true, false, true>(plan, ray, hit, surface, nullptr, &lights);
}

const char* to_string(LightOutcome outcome) {
  switch (outcome) {
    case LightOutcome::lit: return "lit";
    case LightOutcome::on_surface: return "on_surface";
    case LightOutcome::behind: return "behind";
    case LightOutcome::out_of_range: return "out_of_range";
    case LightOutcome::shadowed: return "shadowed";
  }
  return "?";
}

ShadeFunction shade_function(const RenderPlan& plan) {
  const SceneFeatures& f = plan.features;
  const bool cells =
      std::any_of(plan.lights.begin(), plan.lights.end(), [](const LightPlan& l) { return !l.cells.empty(); });
  return f.specular
             ? pick<true>(f.attenuation, f.shadows, plan.cull_lights, plan.occluder_hints, cells, plan.shadow_packets)
             : pick<false>(f.attenuation, f.shadows, plan.cull_lights, plan.occluder_hints, cells, plan.shadow_packets);
}

}  // namespace phong
