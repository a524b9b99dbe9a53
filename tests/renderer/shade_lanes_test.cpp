// The shading in lanes (shade_in_lanes, renderer/shade_lanes.h) gives each sample the bits of
// the generic shade() (shading.h): every term, every component, bit for bit, in groups of one to
// four samples and in runs that end in a part group. The samples are the adversary's, on a
// plane under occluding spheres: surfaces the camera's rays hit, and surfaces moved to where a
// double takes each branch of add_light: exactly at a point light (d = 0), a hair's breadth from
// one (|P − c| ≈ 1e-200, safe_length's rescaled path), beside a light 1e200 away (its squares
// overflow), behind a light (N·L < 0), grazing it (N·L = 0), beyond a windowed light's radius
// (f_att = 0), in shadow and lit; with exponents whole and not (0, 1, 7, 40, 1024, 1025, 2.5,
// 1e6), ks = 0 beside ks > 0, and every attenuation model. Each scene is compiled with the
// features specialised and the windowed light culled, and with the generic path's (specialise
// and culling off), and with occluder hints and light buffers on and off. Without AVX2 there is
// no shading in lanes, and the test is skipped.
#include <cstring>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "renderer/shade_lanes.h"
#include "renderer/simd.h"
#include "renderer/trace.h"
#include "scene_builder.h"

namespace phong {
namespace {

struct Sample {
  Ray ray;
  Hit hit;
  Surface surface;
};

Scene adversary_scene() {
  Scene s;
  s.ambient = {0.3, 0.2, 0.1};
  const double exponents[] = {0, 1, 7, 40, 1024, 1025, 2.5, 1e6};
  std::vector<int> materials;
  for (int k = 0; k < 8; ++k)
    materials.push_back(test::add_material(s, Color(0.9 - 0.1 * k, 0.2 + 0.05 * k, 0.5), 0.1 + 0.01 * k, 0.7,
                                           k % 3 == 0 ? 0.0 : 0.4, exponents[k]));
  test::add_plane(s, {0, 0, 0}, {0, 0, 1}, materials[0]);
  for (int k = 0; k < 6; ++k) test::add_sphere(s, {-2.0 + 0.8 * k, 0.3 * k - 1, 1.2}, 0.35, materials[k + 1]);
  test::add_point_light(s, {3, 0, 4}, Color(0.6, 0.5, 0.4));
  test::add_point_light(s, {-1, 2, 3}, Color(0.3), false).attenuation = InverseSquare{};
  test::add_point_light(s, {0.5, -0.5, 2}, Color(0.4)).attenuation = Windowed{.radius = 2.5, .exponent = 3};
  test::add_point_light(s, {1, 1, 0.5}, Color(0.2, 0.3, 0.4)).attenuation = PovFade{.distance = 2, .power = 1.5};
  test::add_point_light(s, {0.25, 0.75, 0}, Color(0.5));  // on the plane
  test::add_point_light(s, {0, 0, 1e200}, Color(0.1));
  test::add_directional_light(s, {0.3, -0.2, -1}, Color(0.25));
  test::add_directional_light(s, {-0.5, 0.1, -0.7}, Color(0.15), false);
  s.camera = test::orthographic_camera({0, 0, 6}, {0, 0, 0}, 7);
  s.output = {32, 24, 1};
  return s;
}

// Surfaces the camera's rays hit, then each one moved as the header says (its hit, and so its
// shadow ray's own primitive, kept).
std::vector<Sample> adversary_samples(const RenderPlan& plan, std::mt19937_64& rng) {
  std::vector<Sample> out;
  std::uniform_real_distribution<double> u(-3, 3);
  for (int k = 0; k < 400; ++k) {
    Ray ray{{u(rng), u(rng), 6}, glm::normalize(Vec3(0.1 * u(rng), 0.1 * u(rng), -1))};
    const Hit hit = closest_hit(plan, ray, plan.epsilon);
    if (!hit.found()) continue;
    out.push_back({ray, hit, surface_at(plan, ray, hit)});
  }
  const std::size_t hits = out.size();
  std::uniform_int_distribution<std::size_t> any(0, hits - 1);
  std::uniform_int_distribution<int> material(0, static_cast<int>(plan.materials.size()) - 1);
  const auto moved = [&](Vec3 point, Vec3 normal) {
    Sample m = out[any(rng)];
    m.surface.point = point;
    m.surface.normal = m.surface.outward = glm::normalize(normal);
    m.surface.material = material(rng);
    out.push_back(m);
  };
  for (const LightPlan& l : plan.lights) {
    if (l.type != LightType::point) continue;
    const Vec3 c = l.position;
    moved(c, {0, 0, 1});                                 // d = 0
    moved(c + Vec3(1e-200, -2e-200, 3e-200), {0, 0, 1});  // |P − c| ≈ 4e-200
    moved(c - Vec3(0, 0, 1), {0, 0, -1});                // the light behind the surface
    moved(c - Vec3(1, 0, 0), {0, 0, 1});                 // N·L = 0
    moved(c - Vec3(0, 0, 1e-3), {0, 0, 1});              // in front, very near
    moved(c + Vec3(0.6, 0, -0.8) * 2.5, {-0.6, 0, 0.8});  // at a windowed light's radius
  }
  for (int k = 0; k < 40; ++k) moved({u(rng), u(rng), 0}, {u(rng), u(rng), 3});  // random normals
  std::shuffle(out.begin(), out.end(), rng);
  for (Sample& s : out) s.surface.material = material(rng);  // every material on every surface
  return out;
}

void expect_lanes_equal_generic(const RenderPlan& plan, const std::vector<Sample>& samples,
                                const std::string& what) {
  ShadeScratch scratch(plan);
  ShadedTerms shaded;
  std::vector<SampleToShade> to_shade;
  // Runs of 1 … 9 samples: whole groups, part groups and both.
  for (std::size_t first = 0, run = 1; first < samples.size(); first += run, run = run % 9 + 1) {
    const std::size_t count = std::min(run, samples.size() - first);
    to_shade.clear();
    for (std::size_t k = first; k < first + count; ++k)
      to_shade.push_back({&samples[k].ray, &samples[k].hit, &samples[k].surface, nullptr});
    shaded.resize(count);
    shade_in_lanes(plan, to_shade.data(), count, scratch, shaded);
    for (std::size_t k = 0; k < count; ++k) {
      const Sample& s = samples[first + k];
      const Terms expected = shade(plan, s.ray, s.hit, s.surface);
      const Terms got = shaded.at(k);
      const Color* e[3] = {&expected.ambient, &expected.diffuse, &expected.specular};
      const Color* g[3] = {&got.ambient, &got.diffuse, &got.specular};
      for (int t = 0; t < 3; ++t)
        for (int c = 0; c < 3; ++c)
          ASSERT_EQ(std::memcmp(&(*e[t])[c], &(*g[t])[c], sizeof(double)), 0)
              << what << ": sample " << first + k << " at (" << s.surface.point.x << ", " << s.surface.point.y
              << ", " << s.surface.point.z << "), material " << s.surface.material << ", term " << t
              << ", component " << c << ": lanes " << (*g[t])[c] << ", generic " << (*e[t])[c];
    }
  }
}

TEST(ShadeLanes, EachSampleHasTheGenericPathsBits) {
  if (!cpu_has_avx2()) GTEST_SKIP() << "no AVX2: no shading in lanes";
  const Scene s = adversary_scene();
  std::mt19937_64 rng(20261224);
  for (const bool specialise : {true, false}) {
    for (const bool hints : {true, false}) {
      // The windowed light culled (each lane visiting the lights in range of it) with the
      // specialised shading, and not culled with the generic path's.
      const RenderPlan plan = compile(s, s.output,
                                      {.specialise = specialise, .cull_lights = specialise, .occluder_hints = hints,
                                       .light_buffers = hints});
      ASSERT_TRUE(plan.shade_lanes);
      ASSERT_EQ(plan.cull_lights, specialise);
      const std::vector<Sample> samples = adversary_samples(plan, rng);
      ASSERT_GT(samples.size(), 300u);
      // The samples take every branch, or the comparison proves little: some terms lit, some
      // lights on a surface, behind it, out of reach or shadowed (the generic path's record).
      int outcomes[5] = {};
      std::vector<LightRecord> record;
      for (const Sample& x : samples) {
        shade_recorded(plan, x.ray, x.hit, x.surface, record);
        for (const LightRecord& r : record) ++outcomes[static_cast<int>(r.outcome)];
      }
      for (int o = 0; o < 5; ++o)
        EXPECT_GT(outcomes[o], 0) << "no sample's light is " << to_string(static_cast<LightOutcome>(o));
      expect_lanes_equal_generic(plan, samples, std::string("specialise and culling ") + (specialise ? "on" : "off") +
                                                    ", hints and light buffers " + (hints ? "on" : "off"));
    }
  }
}

TEST(ShadeLanes, RefusesAPlanWithoutLanesAndAnotherPlansScratch) {
  const Scene s = adversary_scene();
  const RenderPlan without = compile(s, s.output, {.cull_lights = false, .shade_lanes = false});
  ShadeScratch scratch(without);
  ShadedTerms shaded;
  shaded.resize(4);
  EXPECT_THROW(shade_in_lanes(without, nullptr, 0, scratch, shaded), std::invalid_argument);
  if (!cpu_has_avx2()) return;
  const RenderPlan with = compile(s, s.output);
  ASSERT_TRUE(with.shade_lanes && with.cull_lights);
  EXPECT_THROW(shade_in_lanes(with, nullptr, 0, scratch, shaded), std::invalid_argument);  // no lanes' state
  ShadeScratch own(with);
  shaded.resize(3);
  EXPECT_THROW(shade_in_lanes(with, nullptr, 5, own, shaded), std::invalid_argument);  // room for 4
}

}  // namespace
}  // namespace phong
