// End-to-end tests: export tiny scenes, render them with the real POV-Ray 3.7, and compare the
// 16-bit pixels with values derived in closed form from our model (docs/model.md). Each
// expected value is derived in the comment above it. Skipped when POV-Ray is absent.
#include <cmath>

#include <gtest/gtest.h>

#include "povexport/exporter.h"
#include "povray_runner.h"
#include "scene/camera.h"
#include "test_scenes.h"

namespace phong::pov {
namespace {

using test::quantize16;

std::string test_name() { return ::testing::UnitTest::GetInstance()->current_test_info()->name(); }

// Exports and renders; fails the test (and returns no images) on any error.
test::Renders export_and_render(const Scene& s, const ExportOptions& o, Export& e) {
  e = export_scene(s, o);
  EXPECT_TRUE(e.errors.empty()) << format(e.errors);
  test::Renders r = test::render_passes(e, test_name());
  EXPECT_EQ(r.error, "");
  EXPECT_EQ(r.images.size(), e.passes.size());
  return r;
}

// The grey channel of pixel (0,0) summed over the beauty passes.
int beauty_value(const Export& e, const test::Renders& r) {
  return r.images.size() == e.passes.size() && !r.images.empty() ? test::sum_beauty(e, r, 0, 0, 0) : -1;
}

TEST(PovrayRender, PlaneLitByPointLightMatchesClosedForm) {
  PHONG_REQUIRE_POVRAY();
  // E0 at 20× size, inside the comfortable range, so the export is unscaled:
  // I = Ia·Ka·O + Ip·(Kd·O·N·L + Ks·(V·R)^n) = 0.05 + 0.24 + 0.5·0.8^10 = 0.3436870912.
  Export e;
  const auto r = export_and_render(test::e0_scene(20), {}, e);
  EXPECT_EQ(e.scale, 1);
  EXPECT_NEAR(beauty_value(e, r), quantize16(test::e0_value), kOneLsb16);
}

TEST(PovrayRender, RescaledSceneRendersTheSameImage) {
  PHONG_REQUIRE_POVRAY();
  // E0 as built (3.5 units across) is rescaled by a power of two; the value is unchanged.
  Export e;
  const auto r = export_and_render(test::e0_scene(), {}, e);
  EXPECT_GT(e.scale, 1);
  EXPECT_NEAR(beauty_value(e, r), quantize16(test::e0_value), kOneLsb16);
}

TEST(PovrayRender, PovFadeMatchesClosedForm) {
  PHONG_REQUIRE_POVRAY();
  // f = 2/(1 + (d/D)^p) = 2/(1 + (5/2.5)²) = 0.4: I = 0.05 + 0.4·(0.24 + 0.0536870912).
  Scene s = test::e0_scene();
  s.lights[0].attenuation = PovFade{2.5, 2};
  Export e;
  const auto r = export_and_render(s, {}, e);
  EXPECT_NEAR(beauty_value(e, r), quantize16(0.05 + 0.4 * (test::e0_diffuse + test::e0_specular)), kOneLsb16);
}

TEST(PovrayRender, InverseSquareOnATinySceneMatchesClosedForm) {
  PHONG_REQUIRE_POVRAY();
  // E0 at 1e-3 size (d = 5e-3) with Ip = 25e-6: f·Ip = Ip/d² = 1, so I is E0's 0.3436870912.
  // Unscaled, POV-Ray's 1e-3 shadow tolerance would be a fifth of the light distance.
  Scene s = test::e0_scene(1e-3);
  s.lights[0].attenuation = InverseSquare{};
  s.lights[0].intensity = Color(25e-6);
  Export e;
  const auto r = export_and_render(s, {}, e);
  EXPECT_GE(e.scale, 16384);
  EXPECT_NEAR(beauty_value(e, r), quantize16(test::e0_value), kOneLsb16);
}

TEST(PovrayRender, WindowedLightPassesSumToClosedForm) {
  PHONG_REQUIRE_POVRAY();
  // f = max(1 − (d/r0)^n, 0) = 1 − (5/10)³ = 0.875: ambient pass 0.05, light pass
  // 0.875·(0.24 + 0.0536870912) = 0.2569762048. Each pass rounds once: the sum is within 1 LSB.
  Scene s = test::e0_scene();
  s.lights[0].attenuation = Windowed{10, 3};
  Export e;
  const auto r = export_and_render(s, {}, e);
  ASSERT_EQ(e.passes.size(), 2u);
  ASSERT_EQ(r.images.size(), 2u);
  EXPECT_NEAR(r.images[0].at(0, 0, 0), quantize16(0.05), kOneLsb16);
  EXPECT_NEAR(r.images[1].at(0, 0, 0), quantize16(0.2569762048), kOneLsb16);
  EXPECT_NEAR(beauty_value(e, r), quantize16(0.05 + 0.2569762048), kOneLsb16);
}

TEST(PovrayRender, DirectionalLightMatchesClosedForm) {
  PHONG_REQUIRE_POVRAY();
  // direction (−0.6, 0, 0.8): L = −direction = (0.6, 0, −0.8), as E0's light, never attenuated.
  Scene s = test::e0_scene();
  s.lights.clear();
  test::add_directional_light(s, {-0.6, 0, 0.8}, {1, 1, 1});
  Export e;
  const auto r = export_and_render(s, {}, e);
  EXPECT_NEAR(beauty_value(e, r), quantize16(test::e0_value), kOneLsb16);
}

TEST(PovrayRender, ShadowsFollowEachLightsFlag) {
  PHONG_REQUIRE_POVRAY();
  // Two lights along E0's L = (0.6,0,−0.8), intensity 0.5 each: light 0 directional with shadows,
  // light 1 the point light at (3,0,−4) without. A sphere of radius 0.5 at (1.5,0,−2) = P + 2.5·L
  // blocks both shadow rays (and stays out of the camera ray x = y = 0). So: ambient pass 0.05,
  // light 0 shadowed: 0, light 1 unshadowed: 0.5·(0.24 + 0.0536870912) = 0.1468435456.
  Scene s = test::e0_scene();
  s.lights.clear();
  test::add_directional_light(s, {-0.6, 0, 0.8}, Color(0.5), true);
  test::add_point_light(s, {3, 0, -4}, Color(0.5), false);
  test::add_sphere(s, {1.5, 0, -2}, 0.5, 0);
  Export e;
  const auto r = export_and_render(s, {}, e);
  ASSERT_EQ(r.images.size(), 3u);
  EXPECT_NEAR(r.images[0].at(0, 0, 0), quantize16(0.05), kOneLsb16);
  EXPECT_EQ(r.images[1].at(0, 0, 0), 0);
  EXPECT_NEAR(r.images[2].at(0, 0, 0), quantize16(0.1468435456), kOneLsb16);
}

TEST(PovrayRender, TransformedSphereUsesOurMatrixLayout) {
  PHONG_REQUIRE_POVRAY();
  // Unit sphere, world = A·o + t with A: z' = z + 0.5x (a shear), t = (0.6, 0, 3). The camera ray
  // (0,0,z) meets it where o = A⁻¹((0,0,z) − t) = (−0.6, 0, z − 2.7) has |o| = 1: z = 1.9,
  // o = (−0.6,0,−0.8). World normal ∝ A⁻ᵀo = (−0.6 − 0.5·(−0.8), 0, −0.8) = (−0.2, 0, −0.8).
  // Light from −z (L = (0,0,−1)), Kd = O = 1, nothing else: I = N·L = 0.8/√0.68 = 0.9701425001.
  // A transposed matrix would move the sphere (translation in the ignored 4th column) and shear it the other way.
  Scene s;
  s.output = {1, 1, 1};
  s.camera = test::orthographic_camera({0, 0, -10}, {0, 0, 0}, 1);
  s.ambient = Color(1);
  test::add_material(s, Color(1), 0, 1, 0, 1);
  test::add_sphere(s, {0, 0, 0}, 1, 0);
  test::last_object(s).transform[0][2] = 0.5;  // column x, row z
  test::last_object(s).transform[3] = glm::dvec4(0.6, 0, 3, 1);
  test::add_directional_light(s, {0, 0, 1}, Color(1));
  Export e;
  const auto r = export_and_render(s, {}, e);
  EXPECT_NEAR(beauty_value(e, r), quantize16(0.8 / std::sqrt(0.68)), kOneLsb16);
}

TEST(PovrayRender, WindowedAttenuationUsesWorldDistanceOnTransformedObjects) {
  PHONG_REQUIRE_POVRAY();
  // The transformed sphere above (hit at world (0,0,1.9), N·L = 0.8/√0.68 for L = (0,0,−1)), lit
  // by a windowed point light at (0,0,−10): d = 11.9, r0 = 20, n = 1, f = 1 − 11.9/20 = 0.405.
  // Were the pattern evaluated in object space (o = (−0.6,0,−0.8), d = √85), f would be 0.539.
  Scene s;
  s.output = {1, 1, 1};
  s.camera = test::orthographic_camera({0, 0, -12}, {0, 0, 0}, 1);
  test::add_material(s, Color(1), 0, 1, 0, 1);
  test::add_sphere(s, {0, 0, 0}, 1, 0);
  test::last_object(s).transform[0][2] = 0.5;
  test::last_object(s).transform[3] = glm::dvec4(0.6, 0, 3, 1);
  Light& l = test::add_point_light(s, {0, 0, -10}, Color(1));
  l.attenuation = Windowed{20, 1};
  Export e;
  const auto r = export_and_render(s, {}, e);
  ASSERT_EQ(e.passes.size(), 2u);
  EXPECT_NEAR(beauty_value(e, r), quantize16(0.405 * 0.8 / std::sqrt(0.68)), kOneLsb16);
}

TEST(PovrayRender, SmoothMeshInterpolatesUnitVertexNormals) {
  PHONG_REQUIRE_POVRAY();
  // Triangle (−1,−1,0), (2,−1,0), (−1,2,0): the camera ray x = y = 0 hits its centroid, weights
  // 1/3 each. Normals n1 = (0,0,−1), n2 = (0.6,0,−0.8), n3 = (0,0.6,−0.8): N ∝ (0.6, 0.6, −2.6),
  // |·| = √7.48. Light from −z, Kd = O = 1: I = N·L = 2.6/√7.48 = 0.9506604.
  Scene s;
  s.output = {1, 1, 1};
  s.camera = test::orthographic_camera({0, 0, -5}, {0, 0, 0}, 1);
  test::add_material(s, Color(1), 0, 1, 0, 1);
  test::add_mesh(s, {{-1, -1, 0}, {2, -1, 0}, {-1, 2, 0}}, {{0, 0, -1}, {0.6, 0, -0.8}, {0, 0.6, -0.8}}, {{0, 1, 2}}, 0);
  test::add_directional_light(s, {0, 0, 1}, Color(1));
  Export e;
  const auto r = export_and_render(s, {}, e);
  EXPECT_NEAR(beauty_value(e, r), quantize16(2.6 / std::sqrt(7.48)), kOneLsb16);
}

TEST(PovrayRender, ZeroExponentSpecularIsKsWhereverTheLightIsInFront) {
  PHONG_REQUIRE_POVRAY();
  // Oblique view V = (0.96, 0, −0.28) onto E0's plane, light L = (0.6, 0, −0.8): N·L = 0.8 > 0,
  // R = (−0.6, 0, −0.8), V·R = −0.576 + 0.224 = −0.352 < 0. Ours with n = 0: Ks·max(V·R,0)^0 = Ks
  // = 0.25 (POV-Ray's phong would give 0 here since R·L < 0).
  Scene s;
  s.output = {1, 1, 1};
  s.camera = test::orthographic_camera({4.8, 0, -1.4}, {0, 0, 0}, 1);
  test::add_material(s, Color(1), 0, 0, 0.25, 0);
  test::add_plane(s, {0, 0, 0}, {0, 0, -1}, 0);
  test::add_point_light(s, {3, 0, -4}, Color(1));
  Export e;
  const auto r = export_and_render(s, {}, e);
  EXPECT_NEAR(beauty_value(e, r), quantize16(0.25), kOneLsb16);
}

TEST(PovrayRender, RangeAndTermSelectionScaleEachPass) {
  PHONG_REQUIRE_POVRAY();
  // range 4: every pass value is divided by 4. Diffuse only: ambient 0.05/4, light 0.24/4;
  // specular only: light 0.0536870912/4.
  ExportOptions o;
  o.range = 4;
  o.terms = ExportOptions::Terms::diffuse;
  Export e;
  auto r = export_and_render(test::e0_scene(), o, e);
  ASSERT_EQ(r.images.size(), 2u);
  EXPECT_NEAR(r.images[0].at(0, 0, 0), quantize16(test::e0_ambient / 4), kOneLsb16);
  EXPECT_NEAR(r.images[1].at(0, 0, 0), quantize16(test::e0_diffuse / 4), kOneLsb16);
  o.terms = ExportOptions::Terms::specular;
  r = export_and_render(test::e0_scene(), o, e);
  ASSERT_EQ(r.images.size(), 2u);
  EXPECT_NEAR(r.images[1].at(0, 0, 0), quantize16(test::e0_specular / 4), kOneLsb16);
}

TEST(PovrayRender, BackgroundIsDividedByRange) {
  PHONG_REQUIRE_POVRAY();
  // The camera looks past the plane's edge… simply remove it: every ray sees the background
  // (0.2, 0.4, 0.6), written as background/range with range 2: (0.1, 0.2, 0.3).
  Scene s = test::e0_scene();
  s.objects.clear();
  s.background = {0.2, 0.4, 0.6};
  ExportOptions o;
  o.range = 2;
  Export e;
  const auto r = export_and_render(s, o, e);
  ASSERT_EQ(r.images.size(), 1u);
  EXPECT_NEAR(r.images[0].at(0, 0, 0), quantize16(0.1), kOneLsb16);
  EXPECT_NEAR(r.images[0].at(0, 0, 1), quantize16(0.2), kOneLsb16);
  EXPECT_NEAR(r.images[0].at(0, 0, 2), quantize16(0.3), kOneLsb16);
}

TEST(PovrayRender, SamplesAreThePixelCentresOfALargerRender) {
  PHONG_REQUIRE_POVRAY();
  // 1×1 output, 2×2 samples, orthographic view 1 wide looking +z with up +y: R = forward × up =
  // (−1,0,0), so sample columns k = 0, 1 sit at world x = −(k + 0.5)/2 + 0.5 = 0.25, −0.25. A box
  // covering x ∈ [0.1, 2] is seen by column 0 only; Ka = 0.5, O = Ia = 1: fine pixels 0.5 | 0,
  // box average 0.25.
  Scene s;
  s.output = {1, 1, 2};
  s.camera = test::orthographic_camera({0, 0, -5}, {0, 0, 0}, 1);
  test::add_material(s, Color(1), 0.5, 0, 0, 1);
  test::add_box(s, {0.1, -2, 0}, {2, 2, 1}, 0);
  Export e;
  const auto r = export_and_render(s, {}, e);
  ASSERT_EQ(r.images.size(), 1u);
  const test::Image16& img = r.images[0];
  ASSERT_EQ(img.width, 2);
  ASSERT_EQ(img.height, 2);
  EXPECT_EQ(e.passes[0].downsample, 2);
  for (int y = 0; y < 2; ++y) {
    EXPECT_NEAR(img.at(0, y, 0), quantize16(0.5), kOneLsb16);
    EXPECT_EQ(img.at(1, y, 0), 0);
  }
  const double average = (img.at(0, 0, 0) + img.at(1, 0, 0) + img.at(0, 1, 0) + img.at(1, 1, 0)) / 4.0 / 65535.0;
  EXPECT_NEAR(average, 0.25, 1.0 / 65535);
}

// ---- object ids -------------------------------------------------------------------------------

// Nearest hit of a ray with the test scene's sphere, box and triangle: the object index, or −1.
int nearest_object(const Scene& s, const Vec3& o, const Vec3& d) {
  double best = std::numeric_limits<double>::infinity();
  int id = -1;
  // Objects 0, 1, 2 are the sphere, the box and the triangle.
  const Sphere& sp = std::get<Sphere>(s.objects[0].shape);
  const Vec3 oc = o - sp.center;
  const double b = glm::dot(oc, d), c = glm::dot(oc, oc) - sp.radius * sp.radius, disc = b * b - c;
  if (disc > 0 && -b - std::sqrt(disc) > 0 && -b - std::sqrt(disc) < best) best = -b - std::sqrt(disc), id = 0;
  const Box& bx = std::get<Box>(s.objects[1].shape);
  double t0 = 0, t1 = best;
  for (int a = 0; a < 3; ++a) {
    double lo = (bx.min[a] - o[a]) / d[a], hi = (bx.max[a] - o[a]) / d[a];
    if (lo > hi) std::swap(lo, hi);
    t0 = std::max(t0, lo);
    t1 = std::min(t1, hi);
  }
  if (t0 < t1) best = t0, id = 1;
  const Triangle& tr = std::get<Triangle>(s.objects[2].shape);
  const Vec3 e1 = tr.vertices[1] - tr.vertices[0], e2 = tr.vertices[2] - tr.vertices[0], p = glm::cross(d, e2);
  const double det = glm::dot(e1, p);
  if (std::abs(det) > 1e-12) {
    const Vec3 q = o - tr.vertices[0];
    const double u = glm::dot(q, p) / det, v = glm::dot(d, glm::cross(q, e1)) / det;
    const double t = glm::dot(e2, glm::cross(q, e1)) / det;
    if (u >= 0 && v >= 0 && u + v <= 1 && t > 0 && t < best) id = 2;
  }
  return id;
}

TEST(PovrayRender, IdPassShowsWhichObjectEachSampleSees) {
  PHONG_REQUIRE_POVRAY();
  // Perspective 8×6 view of a sphere, a box and a triangle behind them. The expected id of each
  // pixel is the nearest object along our own ray (make_camera_frame, pixel centres); pixels
  // whose id changes within ±0.02 pixel are silhouette pixels and are not compared.
  Scene s;
  s.output = {8, 6, 1};
  s.camera.position = {0, 0.3, 5};
  s.camera.look_at = {0, 0, 0};
  s.camera.fov = 45;
  test::add_material(s, Color(1), 0.1, 0.6, 0, 1);
  test::add_sphere(s, {-0.8, 0, 0}, 0.6, 0);
  test::add_box(s, {0.3, -0.5, -0.5}, {1.1, 0.5, 0.5}, 0);
  test::add_triangle(s, {-3, -2, -3}, {3, -2, -3}, {0, 2.5, -3}, 0);
  ExportOptions o;
  o.id_pass = true;
  Export e;
  const auto r = export_and_render(s, o, e);
  ASSERT_EQ(r.images.size(), 2u);
  const test::Image16& id = r.images[1];
  const CameraFrame f = make_camera_frame(s.camera, 8, 6);
  int compared = 0;
  std::vector<int> seen(4, 0);
  for (int j = 0; j < 6; ++j)
    for (int i = 0; i < 8; ++i) {
      std::vector<int> ids;
      for (double dx : {0.0, -0.02, 0.02})
        for (double dy : {0.0, -0.02, 0.02}) {
          const double x0 = (i + 0.5 + dx) / 8 - 0.5, y0 = 0.5 - (j + 0.5 + dy) / 6;
          ids.push_back(nearest_object(s, f.origin, glm::normalize(f.D + x0 * f.R + y0 * f.U)));
        }
      if (std::count(ids.begin(), ids.end(), ids[0]) != static_cast<long>(ids.size())) continue;
      ++compared;
      ++seen[static_cast<std::size_t>(ids[0] + 1)];
      EXPECT_EQ(decode_object_id(id.at(i, j, 0), id.at(i, j, 1)), ids[0]) << "pixel " << i << "," << j;
      EXPECT_EQ(id.at(i, j, 2), 0);
    }
  EXPECT_GT(compared, 30);
  for (int k = 0; k < 4; ++k) EXPECT_GT(seen[static_cast<std::size_t>(k)], 0) << "id " << k - 1 << " never seen";
}

}  // namespace
}  // namespace phong::pov
