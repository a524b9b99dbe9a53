// Every compile-time skip gives the identical image: each scene is rendered through the
// generic path (CompileOptions all off: every light, every term) and through every
// combination of the specialisations, and every float of every layer must be equal.
#include <random>

#include <gtest/gtest.h>

#include "renderer/render.h"
#include "scene_builder.h"

namespace phong {
namespace {

ImageLayers render_with(const Scene& s, const CompileOptions& options, int threads = 2) {
  return render(compile(s, s.output, options), {.threads = threads, .layers = true});
}

void expect_identical_to_generic(const Scene& s) {
  const ImageLayers generic = render_with(s, {.specialise = false, .cull_lights = false});
  for (bool specialise : {false, true}) {
    for (bool cull : {false, true}) {
      const ImageLayers im = render_with(s, {.specialise = specialise, .cull_lights = cull});
      const std::string what = std::string("specialise ") + (specialise ? "on" : "off") + ", cull " + (cull ? "on" : "off");
      // EXPECT_EQ on vectors of float: exact equality of every element.
      EXPECT_EQ(generic.color, im.color) << what;
      EXPECT_EQ(generic.ambient, im.ambient) << what;
      EXPECT_EQ(generic.diffuse, im.diffuse) << what;
      EXPECT_EQ(generic.specular, im.specular) << what;
      EXPECT_EQ(generic.normal, im.normal) << what;
      EXPECT_EQ(generic.depth, im.depth) << what;
    }
  }
}

// A field of spheres on a plane, seen from above at an angle; `offset` moves the whole scene
// (camera and lights too) to large coordinates, where rounding of |P − c| is coarsest.
Scene field(int lights, AttenuationModel model, bool shadows, double ks, Vec3 offset = Vec3(0), double radius = 1.2) {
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
    l.attenuation.model = model;
    l.attenuation.radius = radius;
    l.attenuation.exponent = 1 + 2 * c(rng);
  }
  return s;
}

TEST(Specialisation, NoSpecularAnywhereGivesTheGenericImage) {
  expect_identical_to_generic(field(3, AttenuationModel::none, true, 0.0));
}

TEST(Specialisation, NoAttenuationAndNoShadowsGiveTheGenericImage) {
  expect_identical_to_generic(field(3, AttenuationModel::none, false, 0.5));
}

TEST(Specialisation, EveryAttenuationModelGivesTheGenericImage) {
  for (AttenuationModel m : {AttenuationModel::inverse_square, AttenuationModel::windowed, AttenuationModel::pov_fade})
    expect_identical_to_generic(field(4, m, true, 0.4));
}

TEST(Specialisation, CulledWindowedLightsGiveTheGenericImage) {
  // Many small windowed lights mixed with unbounded ones (a directional and an
  // inverse-square light): culling must keep the sum's order and drop only zeros.
  Scene s = field(200, AttenuationModel::windowed, true, 0.3);
  test::add_directional_light(s, {-1, -2, -1}, Color(0.2));
  Light& l = test::add_point_light(s, {0, 6, 0}, Color(3));
  l.attenuation.model = AttenuationModel::inverse_square;
  std::swap(s.lights.front(), s.lights.back());  // an unbounded light first, one last
  expect_identical_to_generic(s);
}

TEST(Specialisation, CulledWindowedLightsAtLargeCoordinatesGiveTheGenericImage) {
  // Far from the origin |P − c| rounds coarsest relative to a small radius: the culling box's
  // padding must cover it.
  expect_identical_to_generic(field(120, AttenuationModel::windowed, true, 0.3, Vec3(3e4, -2e4, 5e4), 0.9));
}

TEST(Specialisation, CullingRendersBitIdenticalForAnyThreadCount) {
  const Scene s = field(150, AttenuationModel::windowed, true, 0.3);
  const ImageLayers one = render_with(s, {}, 1);
  EXPECT_EQ(one.color, render_with(s, {}, 3).color);
}

TEST(Specialisation, FeaturesReflectTheScene) {
  const RenderPlan a = compile(field(2, AttenuationModel::none, false, 0.0), {8, 8, 1});
  EXPECT_FALSE(a.features.specular);
  EXPECT_FALSE(a.features.attenuation);
  EXPECT_FALSE(a.features.shadows);
  EXPECT_FALSE(a.cull_lights);
  const RenderPlan b = compile(field(2, AttenuationModel::windowed, true, 0.2), {8, 8, 1});
  EXPECT_TRUE(b.features.specular);
  EXPECT_TRUE(b.features.attenuation);
  EXPECT_TRUE(b.features.shadows);
  EXPECT_TRUE(b.cull_lights);
  EXPECT_TRUE(b.always_lit.empty());
  EXPECT_EQ(b.culled_lights.size(), 2u);
}

}  // namespace
}  // namespace phong
