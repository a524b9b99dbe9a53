// The shading in lanes of shade_lanes.h: add_light (shading.cpp) for four samples at once.
#include "renderer/shade_lanes.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <stdexcept>

#include "scene/vector_math.h"

namespace phong {

namespace {

// Every function here is AVX2 code, inlined whole into shade_in_lanes_avx2.

[[gnu::always_inline, gnu::target("avx2")]] inline Lanes4 broadcast(double v) { return Lanes4{v, v, v, v}; }
[[gnu::always_inline, gnu::target("avx2")]] inline bool all_in(LaneMask4 m) { return lane_bits(m) == 0xf; }
// glm::dot's order: (x·x' + y·y') + z·z'.
[[gnu::always_inline, gnu::target("avx2")]] inline Lanes4 dot(const Lanes4 (&a)[3], const Lanes4 (&b)[3]) {
  return (a[0] * b[0] + a[1] * b[1]) + a[2] * b[2];
}
[[gnu::always_inline, gnu::target("avx2")]] inline Lanes4 abs_of(Lanes4 v) { return v < 0.0 ? -v : v; }

// highlight_power of each lane: by repeated squaring where every lane's exponent is a whole
// one up to kSquaredExponentMax (the lanes multiply by base exactly where the double would, and
// by nothing elsewhere), else each lane by highlight_power.
[[gnu::always_inline, gnu::target("avx2")]] inline Lanes4 highlight_power_of(Lanes4 base, Lanes4 n) {
  const LaneMask4 whole = (n >= 0.0) & (n <= kSquaredExponentMax) &
                          (n == __builtin_convertvector(__builtin_convertvector(n, LaneMask4), Lanes4));
  if (!all_in(whole)) {
    Lanes4 r;
    for (int w = 0; w < kLanes4; ++w) r[w] = highlight_power(base[w], n[w]);
    return r;
  }
  LaneMask4 e = __builtin_convertvector(n, LaneMask4);
  Lanes4 result = broadcast(1.0);
  for (;; base *= base) {
    result = (e & 1) != 0 ? result * base : result;
    e >>= 1;
    if (none_of(e != 0)) return result;
  }
}

struct LaneGroup {
  int count;  // real lanes, 1 … 4; the spare lanes repeat lane 0
  const SampleToShade* sample[kLanes4];
  Lanes4 P[3], N[3], V[3];
  Lanes4 ka, kd, ks, n, O[3];
};

// The group's direction, distance, N·L and f_att toward one light, and where it is lit so far
// (add_light's first tests, lane by lane) of the lanes `in_range` (every lane, but where the
// lights are culled).
[[gnu::always_inline, gnu::target("avx2")]] inline void light_lanes(const RenderPlan& plan, const LightPlan& light,
                                                                   const LaneGroup& g, LaneMask4 in_range,
                                                                   LightLanes& out) {
  Lanes4 L[3], d;
  LaneMask4 lit;
  if (light.type == LightType::point) {  // toward_light
    const Lanes4 v[3] = {light.position.x - g.P[0], light.position.y - g.P[1], light.position.z - g.P[2]};
    const Lanes4 a[3] = {abs_of(v[0]), abs_of(v[1]), abs_of(v[2])};
    // safe_length: where every |component| is below kPlainLengthMax and one above
    // kPlainLengthMin, the plain length; elsewhere (and for NaN) safe_length itself.
    const LaneMask4 plain = (a[0] < kPlainLengthMax) & (a[1] < kPlainLengthMax) & (a[2] < kPlainLengthMax) &
                            ((a[0] > kPlainLengthMin) | (a[1] > kPlainLengthMin) | (a[2] > kPlainLengthMin));
    d = lanes_sqrt(dot(v, v));
    if (!all_in(plain))
      for (int w = 0; w < kLanes4; ++w)
        if (!plain[w]) d[w] = safe_length(Vec3{v[0][w], v[1][w], v[2][w]});
    lit = in_range & (d != 0.0);
    for (int c = 0; c < 3; ++c) L[c] = v[c] / d;
  } else {
    for (int c = 0; c < 3; ++c) L[c] = broadcast(light.to_light[c]);
    d = broadcast(std::numeric_limits<double>::infinity());
    lit = in_range;
  }
  Lanes4 NdotL = dot(g.N, L);
  NdotL = 1.0 < NdotL ? broadcast(1.0) : NdotL;  // n_dot_l: std::min(N·L, 1)
  lit &= lanes_not(NdotL <= 0.0);
  Lanes4 f_att = broadcast(1.0);
  if (plan.features.attenuation && !none_of(lit)) {
    for (int w = 0; w < kLanes4; ++w)
      if (lit[w]) f_att[w] = attenuation_of(light, d[w]);
    lit &= lanes_not(f_att == 0.0);
  }
  for (int c = 0; c < 3; ++c) out.L[c] = L[c];
  out.d = d;
  out.NdotL = NdotL;
  out.f_att = f_att;
  out.lit = lit;
}

// The group's shadow rays toward one light, a lane at a time, where it is lit so far.
[[gnu::always_inline, gnu::target("avx2")]] inline void shadow_lanes(const RenderPlan& plan, std::size_t index,
                                                                    const LaneGroup& g, LightLanes& s,
                                                                    ShadeScratch& scratch) {
  const LightPlan& light = plan.lights[index];
  const LightBuffer* cells = light.cells.empty() ? nullptr : &light.cells;
  OccluderHint* hint = plan.occluder_hints ? &scratch.hints[index] : nullptr;
  for (int w = 0; w < g.count; ++w) {
    if (!s.lit[w]) continue;
    const SampleToShade& sample = *g.sample[w];
    const std::uint8_t answer = sample.shadowed != nullptr ? sample.shadowed[index] : kNoShadowRay;
    bool shadowed;
    if (answer != kNoShadowRay) {
      shadowed = answer != 0;
    } else {
      ShadowRay shadow;
      shadow_ray_along(plan, light, Vec3{s.L[0][w], s.L[1][w], s.L[2][w]}, s.d[w], *sample.hit, *sample.surface,
                       shadow);
      shadowed = occluded(plan, shadow.ray, plan.epsilon, shadow.t_max, shadow.origin, hint, cells);
    }
    if (shadowed) s.lit[w] = 0;
  }
}

// One light's contribution to the group's sums where it is lit (add_light's last part).
[[gnu::always_inline, gnu::target("avx2")]] inline void add_light_lanes(const RenderPlan& plan, const LightPlan& light,
                                                                       const LaneGroup& g, const LightLanes& s,
                                                                       Lanes4 (&diffuse)[3], Lanes4 (&specular)[3]) {
  const LaneMask4 lit = s.lit;
  if (none_of(lit)) return;
  Lanes4 Ip[3];
  for (int c = 0; c < 3; ++c)
    Ip[c] = plan.features.attenuation ? light.intensity[c] * s.f_att : broadcast(light.intensity[c]);
  const Lanes4 NdotL = s.NdotL;
  const Lanes4 kd_NdotL = g.kd * NdotL;
  for (int c = 0; c < 3; ++c) diffuse[c] = lit ? diffuse[c] + (Ip[c] * kd_NdotL) * g.O[c] : diffuse[c];
  if (!plan.features.specular) return;
  const LaneMask4 highlit = lit & (g.ks > 0.0);
  if (none_of(highlit)) return;
  const Lanes4 two_NdotL = 2.0 * NdotL;
  const Lanes4 R[3] = {two_NdotL * g.N[0] - s.L[0], two_NdotL * g.N[1] - s.L[1], two_NdotL * g.N[2] - s.L[2]};
  Lanes4 VdotR = dot(g.V, R);
  VdotR = VdotR < 0.0 ? broadcast(0.0) : (1.0 < VdotR ? broadcast(1.0) : VdotR);  // std::clamp(V·R, 0, 1)
  const Lanes4 ks_power = g.ks * highlight_power_of(VdotR, g.n);
  for (int c = 0; c < 3; ++c) specular[c] = highlit ? specular[c] + Ip[c] * ks_power : specular[c];
}

[[gnu::always_inline, gnu::target("avx2")]] inline void shade_group(const RenderPlan& plan, LaneGroup& g,
                                                                   ShadeScratch& scratch, double* out,
                                                                   std::size_t stride) {
  // Each lane's point and normal, view direction and material, read as whole vectors and
  // transposed into lanes (the spare lanes repeat lane 0).
  const SampleToShade* s[kLanes4];
  for (int w = 0; w < kLanes4; ++w) s[w] = g.sample[w < g.count ? w : 0];
  const auto load4 = [](const double* p) {  // p[0 … 3]
    Lanes4 v;
    __builtin_memcpy(&v, p, sizeof v);
    return v;
  };
  const auto load2 = [](const double* p) {  // p[0], p[1]
    Lanes2 v;
    __builtin_memcpy(&v, p, sizeof v);
    return v;
  };
  // Rows r0 … r3 of four, as four columns.
  const auto transpose = [](Lanes4 r0, Lanes4 r1, Lanes4 r2, Lanes4 r3, Lanes4 (&col)[4]) {
    const Lanes4 t0 = __builtin_shufflevector(r0, r1, 0, 4, 2, 6), t1 = __builtin_shufflevector(r0, r1, 1, 5, 3, 7);
    const Lanes4 t2 = __builtin_shufflevector(r2, r3, 0, 4, 2, 6), t3 = __builtin_shufflevector(r2, r3, 1, 5, 3, 7);
    col[0] = __builtin_shufflevector(t0, t2, 0, 1, 4, 5);
    col[1] = __builtin_shufflevector(t1, t3, 0, 1, 4, 5);
    col[2] = __builtin_shufflevector(t0, t2, 2, 3, 6, 7);
    col[3] = __builtin_shufflevector(t1, t3, 2, 3, 6, 7);
  };
  // Pairs p0 … p3, as two columns.
  const auto columns_of_pairs = [](Lanes2 p0, Lanes2 p1, Lanes2 p2, Lanes2 p3, Lanes4 (&col)[2]) {
    const Lanes4 a = __builtin_shufflevector(p0, p1, 0, 1, 2, 3), b = __builtin_shufflevector(p2, p3, 0, 1, 2, 3);
    col[0] = __builtin_shufflevector(a, b, 0, 2, 4, 6);
    col[1] = __builtin_shufflevector(a, b, 1, 3, 5, 7);
  };
  static_assert(offsetof(Surface, normal) == offsetof(Surface, point) + 3 * sizeof(double));
  static_assert(offsetof(Material, ka) == offsetof(Material, color) + 3 * sizeof(double) &&
                offsetof(Material, kd) == offsetof(Material, ka) + sizeof(double) &&
                offsetof(Material, ks) == offsetof(Material, kd) + sizeof(double) &&
                offsetof(Material, n) == offsetof(Material, ks) + sizeof(double));
  Lanes4 col[4], pair[2];
  const auto point = [&](int w) { return &s[w]->surface->point.x; };  // point, then normal
  transpose(load4(point(0)), load4(point(1)), load4(point(2)), load4(point(3)), col);
  g.P[0] = col[0], g.P[1] = col[1], g.P[2] = col[2], g.N[0] = col[3];
  columns_of_pairs(load2(point(0) + 4), load2(point(1) + 4), load2(point(2) + 4), load2(point(3) + 4), pair);
  g.N[1] = pair[0], g.N[2] = pair[1];
  const auto direction = [&](int w) { return &s[w]->ray->direction.x; };
  columns_of_pairs(load2(direction(0)), load2(direction(1)), load2(direction(2)), load2(direction(3)), pair);
  g.V[0] = -pair[0], g.V[1] = -pair[1];
  g.V[2] = -Lanes4{direction(0)[2], direction(1)[2], direction(2)[2], direction(3)[2]};
  const auto material = [&](int w) {  // color, then ka, kd, ks, n
    return &plan.materials[static_cast<std::size_t>(s[w]->surface->material)].color.x;
  };
  transpose(load4(material(0)), load4(material(1)), load4(material(2)), load4(material(3)), col);
  g.O[0] = col[0], g.O[1] = col[1], g.O[2] = col[2], g.ka = col[3];
  columns_of_pairs(load2(material(0) + 4), load2(material(1) + 4), load2(material(2) + 4), load2(material(3) + 4),
                   pair);
  g.kd = pair[0], g.ks = pair[1];
  g.n = Lanes4{material(0)[6], material(1)[6], material(2)[6], material(3)[6]};
  // The lights to visit, ascending: every light, or where they are culled those in range of
  // some lane (lights_in_range), each lit only in the lanes it is in range of; so each lane's
  // sums take its own lights in its own order, as the shading of a lone sample does.
  std::size_t lights = plan.lights.size();
  const int* culled = nullptr;
  if (plan.cull_lights) {
    std::vector<int>& visit = scratch.group_lights;
    visit.clear();
    for (int w = 0; w < g.count; ++w)
      for (int i : lights_in_range(plan, g.sample[w]->surface->point, scratch.lights)) {
        std::uint8_t& lanes = scratch.group_lanes[static_cast<std::size_t>(i)];
        if (lanes == 0) visit.push_back(i);
        lanes |= static_cast<std::uint8_t>(1u << w);
      }
    std::sort(visit.begin(), visit.end());
    lights = visit.size();
    culled = visit.data();
  }
  const auto light_at = [&](std::size_t k) { return culled != nullptr ? static_cast<std::size_t>(culled[k]) : k; };
  // Three phases, each over those lights: the arithmetic up to the shadow ray, the shadow rays
  // (calls, which keep no lanes in registers across them), the terms; each light's sums added
  // in light order as add_light adds them.
  LightLanes* state = scratch.light_lanes.data();
  for (std::size_t k = 0; k < lights; ++k) {
    const std::size_t i = light_at(k);
    LaneMask4 in_range = broadcast(0.0) == 0.0;
    if (culled != nullptr) {
      const unsigned lanes = scratch.group_lanes[i];
      scratch.group_lanes[i] = 0;  // for the next group
      in_range = LaneMask4{-static_cast<long>(lanes & 1u), -static_cast<long>((lanes >> 1) & 1u),
                           -static_cast<long>((lanes >> 2) & 1u), -static_cast<long>((lanes >> 3) & 1u)};
    }
    light_lanes(plan, plan.lights[i], g, in_range, state[k]);
  }
  if (plan.features.shadows)
    for (std::size_t k = 0; k < lights; ++k)
      if (plan.lights[light_at(k)].shadows && !none_of(state[k].lit))
        shadow_lanes(plan, light_at(k), g, state[k], scratch);
  Lanes4 ambient[3], diffuse[3], specular[3];
  for (int c = 0; c < 3; ++c) {
    ambient[c] = (plan.ambient[c] * g.ka) * g.O[c];  // Ia·Ka·O
    diffuse[c] = specular[c] = broadcast(0.0);
  }
  for (std::size_t k = 0; k < lights; ++k)
    add_light_lanes(plan, plan.lights[light_at(k)], g, state[k], diffuse, specular);
  for (int c = 0; c < 3; ++c) {  // ShadedTerms' order; a last group's spare lanes are written and never read
    __builtin_memcpy(out + static_cast<std::size_t>(c) * stride, &ambient[c], sizeof(Lanes4));
    __builtin_memcpy(out + static_cast<std::size_t>(3 + c) * stride, &diffuse[c], sizeof(Lanes4));
    __builtin_memcpy(out + static_cast<std::size_t>(6 + c) * stride, &specular[c], sizeof(Lanes4));
  }
}

[[gnu::target("avx2")]] void shade_in_lanes_avx2(const RenderPlan& plan, const SampleToShade* samples,
                                                 std::size_t count, ShadeScratch& scratch, ShadedTerms& out) {
  LaneGroup g;
  for (std::size_t first = 0; first < count; first += kLanes4) {
    g.count = static_cast<int>(std::min<std::size_t>(kLanes4, count - first));
    for (int w = 0; w < g.count; ++w) g.sample[w] = samples + first + static_cast<std::size_t>(w);
    shade_group(plan, g, scratch, out.values.data() + first, out.stride);
  }
}

}  // namespace

void shade_in_lanes(const RenderPlan& plan, const SampleToShade* samples, std::size_t count, ShadeScratch& scratch,
                    ShadedTerms& out) {
  if (!plan.shade_lanes) throw std::invalid_argument("shade_in_lanes: the plan does not shade in lanes");
  if (out.stride < count) throw std::invalid_argument("shade_in_lanes: ShadedTerms holds fewer samples than given");
  if (scratch.light_lanes.size() != plan.lights.size() ||
      scratch.group_lanes.size() != (plan.cull_lights ? plan.lights.size() : 0))
    throw std::invalid_argument("shade_in_lanes: the ShadeScratch was made for another plan");
  shade_in_lanes_avx2(plan, samples, count, scratch, out);
}

}  // namespace phong
