// Every compile-time skip gives the identical image: each scene is rendered through the
// generic path (CompileOptions{.specialise = false, .cull_lights = false}: every light, every
// term) and through the specialised paths (the default options, and each switch on alone), and
// every layer, id included, must be equal bit for bit. Each scene is first checked to take the
// specialisation it is named for, so a test cannot pass by comparing the generic path with
// itself.
#include <algorithm>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "renderer/render.h"
#include "scene_builder.h"

namespace phong {
namespace {

constexpr CompileOptions kGeneric{.specialise = false, .cull_lights = false};

ImageLayers render_with(const Scene& s, const CompileOptions& options, int threads = 2) {
  return render(compile(s, s.output, options), {.threads = threads, .layers = true});
}

// Bit for bit (so −0 against +0 counts, and a NaN would not compare equal to itself), with the
// first differing value named.
void expect_bits_equal(const FloatBuffer& generic, const FloatBuffer& specialised, const char* layer,
                       const std::string& what) {
  ASSERT_FALSE(generic.empty()) << layer << " layer not rendered";
  ASSERT_EQ(generic.size(), specialised.size()) << layer << ", " << what;
  if (std::memcmp(generic.data(), specialised.data(), generic.size() * sizeof(float)) == 0) return;
  std::size_t k = 0;
  while (std::memcmp(&generic[k], &specialised[k], sizeof(float)) == 0) ++k;
  ADD_FAILURE() << layer << " layer differs, " << what << ": value " << k << " is " << specialised[k]
                << ", the generic path gives " << generic[k];
}

// Which specialisation a scene must take under the default options (checked, so that the
// comparison is between two different shading paths).
struct Expect {
  bool specular = true, attenuation = true, shadows = true, cull_lights = false;
};

void expect_identical_to_generic(const Scene& s, const Expect& expect) {
  const RenderPlan generic_plan = compile(s, s.output, kGeneric);
  ASSERT_TRUE(generic_plan.features.specular && generic_plan.features.attenuation && generic_plan.features.shadows);
  ASSERT_FALSE(generic_plan.cull_lights);
  const RenderPlan plan = compile(s, s.output);
  ASSERT_EQ(plan.features.specular, expect.specular) << "the scene does not take the path under test";
  ASSERT_EQ(plan.features.attenuation, expect.attenuation) << "the scene does not take the path under test";
  ASSERT_EQ(plan.features.shadows, expect.shadows) << "the scene does not take the path under test";
  ASSERT_EQ(plan.cull_lights, expect.cull_lights) << "the scene does not take the path under test";

  const ImageLayers generic = render(generic_plan, {.threads = 2, .layers = true});
  // The scene must show something of every layer, or equal layers prove little.
  ASSERT_TRUE(std::any_of(generic.id.begin(), generic.id.end(), [](float id) { return id >= 0; }));
  ASSERT_TRUE(std::any_of(generic.diffuse.begin(), generic.diffuse.end(), [](float v) { return v > 0; }));
  if (expect.specular) {
    ASSERT_TRUE(std::any_of(generic.specular.begin(), generic.specular.end(), [](float v) { return v > 0; }));
  }
  // The default options; where the scene culls, also each switch on alone (without windowed
  // lights, culling on or off is the same path; with every feature present, specialising alone
  // picks the generic path itself, so that pair is not compared).
  const bool specialised_shading = !(expect.specular && expect.attenuation && expect.shadows);
  ASSERT_TRUE(specialised_shading || expect.cull_lights) << "the default options would take the generic path";
  std::vector<CompileOptions> specialised{CompileOptions{}};
  if (expect.cull_lights) {
    if (specialised_shading) specialised.push_back({.specialise = true, .cull_lights = false});
    specialised.push_back({.specialise = false, .cull_lights = true});
  }
  for (const CompileOptions& options : specialised) {
    const ImageLayers im = render_with(s, options);
    const std::string what = std::string("specialise ") + (options.specialise ? "on" : "off") + ", cull " +
                             (options.cull_lights ? "on" : "off");
    expect_bits_equal(generic.color, im.color, "color", what);
    expect_bits_equal(generic.ambient, im.ambient, "ambient", what);
    expect_bits_equal(generic.diffuse, im.diffuse, "diffuse", what);
    expect_bits_equal(generic.specular, im.specular, "specular", what);
    expect_bits_equal(generic.normal, im.normal, "normal", what);
    expect_bits_equal(generic.depth, im.depth, "depth", what);
    expect_bits_equal(generic.id, im.id, "id", what);
  }
}

// A field of spheres on a plane, seen from above at an angle; `offset` moves the whole scene
// (camera and lights too) to large coordinates, where rounding of |P − c| is coarsest. Every
// light has `model`'s attenuation; windowed ones get `radius` and a random exponent.
Scene field(int lights, const Attenuation& model, bool shadows, double ks, Vec3 offset = Vec3(0), double radius = 1.2) {
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> u(-4, 4), c(0.2, 1);
  Scene s;
  s.output = {48, 32, 2};
  s.camera.position = offset + Vec3(0, 5, 8);
  s.camera.look_at = offset + Vec3(0, -1, 0);
  s.ambient = Color(0.1);
  const int floor = test::add_material(s, Color(0.7), 0.2, 0.7, ks * 0.5, 5);
  const int shiny = test::add_material(s, Color(0.9, 0.3, 0.2), 0.1, 0.6, ks, 60);
  test::add_plane(s, offset + Vec3(0, -1, 0), {0, 1, 0}, floor);
  for (int i = 0; i < 30; ++i) test::add_sphere(s, offset + Vec3(u(rng), -0.6, u(rng)), 0.4, shiny);
  for (int i = 0; i < lights; ++i) {
    Light& l = test::add_point_light(s, offset + Vec3(u(rng), 0.2 + 0.2 * c(rng), u(rng)), Color(c(rng), c(rng), c(rng)));
    l.shadows = shadows && i % 3 != 2;
    l.attenuation = model;
    const double exponent = 1 + 2 * c(rng);
    if (Windowed* w = std::get_if<Windowed>(&l.attenuation)) *w = {.radius = radius, .exponent = exponent};
  }
  return s;
}

TEST(Specialisation, NoSpecularAnywhereGivesTheGenericImage) {
  // Every ks = 0: the specular code is dropped; attenuation none: so is the attenuation code.
  expect_identical_to_generic(field(3, NoAttenuation{}, true, 0.0),
                              {.specular = false, .attenuation = false, .shadows = true});
}

TEST(Specialisation, NoSpecularWithAttenuationGivesTheGenericImage) {
  // Only the specular code dropped (pov_fade keeps the attenuation code).
  expect_identical_to_generic(field(3, PovFade{}, true, 0.0),
                              {.specular = false, .attenuation = true, .shadows = true});
}

TEST(Specialisation, NoAttenuationGivesTheGenericImage) {
  expect_identical_to_generic(field(3, NoAttenuation{}, true, 0.5),
                              {.specular = true, .attenuation = false, .shadows = true});
}

TEST(Specialisation, NoShadowsGiveTheGenericImage) {
  // No light casts shadows: the shadow code is dropped; inverse-square keeps attenuation.
  expect_identical_to_generic(field(3, InverseSquare{}, false, 0.5),
                              {.specular = true, .attenuation = true, .shadows = false});
}

TEST(Specialisation, NoAttenuationAndNoShadowsGiveTheGenericImage) {
  expect_identical_to_generic(field(3, NoAttenuation{}, false, 0.5),
                              {.specular = true, .attenuation = false, .shadows = false});
}

TEST(Specialisation, NothingButDiffuseGivesTheGenericImage) {
  // Every skip at once: no specular, no attenuation, no shadows.
  expect_identical_to_generic(field(3, NoAttenuation{}, false, 0.0),
                              {.specular = false, .attenuation = false, .shadows = false});
}

TEST(Specialisation, EveryAttenuationModelGivesTheGenericImage) {
  // Each model through the path without specular code (with specular, a scene that uses every
  // feature takes the generic path itself); windowed lights are culled too.
  for (const Attenuation& m : {Attenuation{InverseSquare{}}, Attenuation{Windowed{}}, Attenuation{PovFade{}}})
    expect_identical_to_generic(field(4, m, true, 0.0),
                                {.specular = false, .cull_lights = std::holds_alternative<Windowed>(m)});
}

TEST(Specialisation, CulledWindowedLightsGiveTheGenericImage) {
  // Many small windowed lights mixed with unbounded ones (a directional and an
  // inverse-square light): culling must keep the sum's order and drop only zeros.
  Scene s = field(200, Windowed{}, true, 0.3);
  test::add_directional_light(s, {-1, -2, -1}, Color(0.2));
  Light& l = test::add_point_light(s, {0, 6, 0}, Color(3));
  l.attenuation = InverseSquare{};
  std::swap(s.lights.front(), s.lights.back());  // an unbounded light first, one last
  expect_identical_to_generic(s, {.cull_lights = true});
}

TEST(Specialisation, CulledWindowedLightsWithoutSpecularOrShadowsGiveTheGenericImage) {
  // Culling together with the other skips.
  expect_identical_to_generic(field(150, Windowed{}, false, 0.0),
                              {.specular = false, .attenuation = true, .shadows = false, .cull_lights = true});
}

TEST(Specialisation, CulledWindowedLightsAtLargeCoordinatesGiveTheGenericImage) {
  // Far from the origin |P − c| rounds coarsest relative to a small radius: the culling box's
  // padding must cover it.
  expect_identical_to_generic(field(120, Windowed{}, true, 0.3, Vec3(3e4, -2e4, 5e4), 0.9),
                              {.cull_lights = true});
}

TEST(Specialisation, CullingRendersBitIdenticalForAnyThreadCount) {
  const Scene s = field(150, Windowed{}, true, 0.3);
  const ImageLayers one = render_with(s, {}, 1);
  EXPECT_EQ(one.color, render_with(s, {}, 3).color);
}

TEST(Specialisation, FeaturesReflectTheScene) {
  const RenderPlan a = compile(field(2, NoAttenuation{}, false, 0.0), {8, 8, 1});
  EXPECT_FALSE(a.features.specular);
  EXPECT_FALSE(a.features.attenuation);
  EXPECT_FALSE(a.features.shadows);
  EXPECT_FALSE(a.cull_lights);
  const RenderPlan b = compile(field(2, Windowed{}, true, 0.2), {8, 8, 1});
  EXPECT_TRUE(b.features.specular);
  EXPECT_TRUE(b.features.attenuation);
  EXPECT_TRUE(b.features.shadows);
  EXPECT_TRUE(b.cull_lights);
  EXPECT_TRUE(b.always_lit.empty());
  EXPECT_EQ(b.culled_lights.size(), 2u);
}

}  // namespace
}  // namespace phong
