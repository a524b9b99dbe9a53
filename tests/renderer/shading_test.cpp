// Closed-form checks of every term of the Phong model and every attenuation model, on a
// single camera ray, each expected value derived beside its assertion from
//   I = Ia·Ka·O + Σ Ip·f_att·S·(Kd·O·max(L·N,0) + Ks·max(V·R,0)^n)   (docs/model.md).
//
// The common set-up (docs/model.md, "A worked example"): the ray starts at (0,0,5) heading
// −z and hits the plane z = 0 at P = (0,0,0), N = (0,0,1), V = (0,0,1). A light at (3,0,4)
// gives d = 5, L = (0.6, 0, 0.8), L·N = 0.8, R = 2(L·N)N − L = (−0.6, 0, 0.8), V·R = 0.8.
#include <algorithm>
#include <cmath>

#include <glm/trigonometric.hpp>
#include <gtest/gtest.h>

#include "renderer/shading.h"
#include "scene_builder.h"

namespace phong {
namespace {

// Images are float32: a value near 1 carries ~6e-8 of rounding.
constexpr double kFloat = 1e-6;

struct E0 {
  Scene scene;
  int material = 0;
  E0(double ka, double kd, double ks, double n, Color O = Color(0.5)) {
    test::one_ray_camera(scene, {0, 0, 5}, {0, 0, -1});
    material = test::add_material(scene, O, ka, kd, ks, n);
    test::add_plane(scene, {0, 0, 0}, {0, 0, 1}, material);
  }
  Light& light(Vec3 p = {3, 0, 4}, Color I = Color(1)) { return test::add_point_light(scene, p, I); }
  ImageLayers image() const { return test::render_layers(scene); }
};

TEST(Phong, AmbientOnlyIsIaKaO) {
  E0 e(0.1, 0, 0, 1, Color(0.5, 0.25, 1));
  e.scene.ambient = {1, 0.5, 2};
  e.light();
  const ImageLayers im = e.image();
  // Ia·Ka·O = (1·0.1·0.5, 0.5·0.1·0.25, 2·0.1·1) = (0.05, 0.0125, 0.2); Kd = Ks = 0.
  EXPECT_NEAR(im.color[0], 0.05, kFloat);
  EXPECT_NEAR(im.color[1], 0.0125, kFloat);
  EXPECT_NEAR(im.color[2], 0.2, kFloat);
  EXPECT_EQ(im.diffuse[0], 0.0f);
  EXPECT_EQ(im.specular[0], 0.0f);
}

TEST(Phong, DiffuseOnlyIsIpKdOCosine) {
  E0 e(0, 0.6, 0, 1);
  e.light({3, 0, 4}, Color(1, 2, 0.5));
  const ImageLayers im = e.image();
  // Ip·Kd·O·(L·N) = Ip·0.6·0.5·0.8 = 0.24·Ip.
  EXPECT_NEAR(im.color[0], 0.24, kFloat);
  EXPECT_NEAR(im.color[1], 0.48, kFloat);
  EXPECT_NEAR(im.color[2], 0.12, kFloat);
  EXPECT_NEAR(im.diffuse[0], 0.24, kFloat);
}

TEST(Phong, SpecularOnlyTakesTheLightColourNotTheObjects) {
  E0 e(0, 0, 0.5, 10, Color(1, 0, 0));
  e.light({3, 0, 4}, Color(0.2, 1, 1));
  const ImageLayers im = e.image();
  // Ip·Ks·(V·R)^n = Ip·0.5·0.8^10 = Ip·0.0536870912, whatever O is (O has no green here).
  EXPECT_NEAR(im.color[0], 0.2 * 0.0536870912, kFloat);
  EXPECT_NEAR(im.color[1], 0.0536870912, kFloat);
  EXPECT_NEAR(im.specular[2], 0.0536870912, kFloat);
}

// The highlight's power (shading.h): whole exponents 0…1024 by squaring, within (n − 1)·2^−53
// relative of the exact power (each squaring doubles the relative error it is given; a long
// double powl is the reference, its own error ~1e-19), and bit for bit pow elsewhere.
TEST(Phong, HighlightPowerIsThePowerToItsBound) {
  const double u = std::ldexp(1.0, -53);
  for (int n = 0; n <= 1024; ++n)
    for (double base : {0.0, 1e-3, 0.1, 0.3, 0.5, 0.8, 0.9, 0.987654321, 0.999999, 1 - u, 1.0}) {
      const long double exact = std::pow(static_cast<long double>(base), static_cast<long double>(n));
      const double got = highlight_power(base, n);
      if (exact < 1e-290L) {  // where the exact power underflows, an absolute bound
        EXPECT_LE(got, 1e-289) << base << "^" << n;
        continue;
      }
      const double bound = std::max(n - 1, 1) * u;
      const double error = static_cast<double>(std::abs((got - exact) / exact));
      EXPECT_LE(error, bound) << base << "^" << n;
    }
  EXPECT_EQ(highlight_power(0, 0), 1.0);
  for (double n : {0.5, 12.25, 1024.5, 1025.0, 4096.0, 1e9})
    for (double base : {0.0, 0.3, 0.8, 1.0}) EXPECT_EQ(highlight_power(base, n), std::pow(base, n)) << base << "^" << n;
}

TEST(Phong, AllTermsAddUp) {
  E0 e(0.1, 0.6, 0.5, 10);
  e.light();
  const ImageLayers im = e.image();
  // 0.05 (ambient) + 0.24 (diffuse) + 0.0536870912 (specular) = 0.3436870912.
  EXPECT_NEAR(im.color[0], 0.3436870912, kFloat);
  EXPECT_NEAR(im.ambient[0] + im.diffuse[0] + im.specular[0], im.color[0], kFloat);
}

TEST(Phong, InverseSquareAttenuation) {
  E0 e(0, 0.6, 0.5, 10);
  e.light().attenuation = InverseSquare{};
  // f = 1/d² = 1/25: (0.24 + 0.0536870912)/25 = 0.011747483648.
  EXPECT_NEAR(e.image().color[0], 0.011747483648, kFloat);
}

TEST(Phong, InverseSquareGuardKeepsALightOnTheSurfaceFinite) {
  E0 e(0, 0.6, 0, 1);
  Light& l = e.light({0, 0, 1e-9});
  l.attenuation = InverseSquare{.min_distance = 1e-3};
  // d = 1e-9 < min_distance: f = 1/(1e-3)² = 1e6; L = N, L·N = 1: 1e6·0.6·0.5 = 3e5.
  const float v = e.image().color[0];
  EXPECT_TRUE(std::isfinite(v));
  EXPECT_NEAR(v, 3e5, 3e5 * 1e-6);
}

TEST(Phong, WindowedAttenuation) {
  E0 e(0, 0.6, 0.5, 10);
  Light& l = e.light();
  l.attenuation = Windowed{.radius = 10, .exponent = 2};
  // f = max(1 − (5/10)², 0) = 0.75: 0.75·0.2936870912 = 0.2202653184.
  EXPECT_NEAR(e.image().color[0], 0.2202653184, kFloat);
}

TEST(Phong, WindowedLightIsExactlyZeroAtAndBeyondItsRadius) {
  E0 e(0, 0.6, 0.5, 10);
  Light& l = e.light();
  l.attenuation = Windowed{.radius = 5, .exponent = 3};  // d = r0 exactly: f = 1 − 1 = 0
  EXPECT_EQ(e.image().color[0], 0.0f);
  std::get<Windowed>(l.attenuation).radius = 4.999;
  EXPECT_EQ(e.image().color[0], 0.0f);
}

TEST(Phong, PovFadeAttenuation) {
  E0 e(0, 0.6, 0.5, 10);
  Light& l = e.light();
  l.attenuation = PovFade{.distance = 2.5, .power = 2};
  // f = 2/(1 + (5/2.5)²) = 0.4: 0.4·0.2936870912 = 0.11747483648.
  EXPECT_NEAR(e.image().color[0], 0.11747483648, kFloat);
}

TEST(Phong, AttenuationFunctionsMatchTheirFormulas) {
  // The shading's f_att is the scene's attenuation_factor (scene/scene.h).
  EXPECT_EQ(attenuation_factor(Attenuation{}, 123.0), 1.0);  // none
  EXPECT_DOUBLE_EQ(attenuation_factor(InverseSquare{}, 4.0), 1.0 / 16);
  EXPECT_DOUBLE_EQ(attenuation_factor(Windowed{.radius = 8, .exponent = 1}, 2.0), 0.75);  // 1 − 2/8
  const Attenuation fade = PovFade{.distance = 3, .power = 1};
  EXPECT_DOUBLE_EQ(attenuation_factor(fade, 3.0), 1.0);  // 2/(1 + 1)
  EXPECT_DOUBLE_EQ(attenuation_factor(fade, 0.0), 2.0);  // 2/(1 + 0): up to twice the light at d = 0
}

TEST(Phong, LightBehindTheSurfaceGivesAmbientOnly) {
  E0 e(0.1, 0.6, 0.5, 10);
  e.light({3, 0, -4});  // below the plane: L·N = −0.8
  const ImageLayers im = e.image();
  EXPECT_NEAR(im.color[0], 0.05, kFloat);  // Ia·Ka·O only
  EXPECT_EQ(im.diffuse[0], 0.0f);
  EXPECT_EQ(im.specular[0], 0.0f);
}

TEST(Phong, SpecularAbsentWhereLightIsBelowEvenIfMirrorDirectionSeesIt) {
  // An oblique view V = (1,0,1)/√2 onto the plane z = 0, and a directional light arriving
  // from just below the horizon: L = normalize(−1, 0, −0.1), so L·N = −0.0995 < 0 but
  // V·R = 2(L·N)(V·N) − V·L = 2(−0.0995)(0.7071) + 0.7739 ≈ 0.633 > 0. A renderer that only
  // clamps V·R would add a highlight; the model adds none.
  Scene s;
  test::one_ray_camera(s, {1, 0, 1}, {-1, 0, -1});
  const int m = test::add_material(s, Color(1), 0, 0.6, 1, 1);
  test::add_plane(s, {0, 0, 0}, {0, 0, 1}, m);
  test::add_directional_light(s, {1, 0, 0.1});
  const ImageLayers im = test::render_layers(s);
  EXPECT_EQ(im.specular[0], 0.0f);
  EXPECT_EQ(im.color[0], 0.0f);
}

TEST(Phong, FaceForwardLightsAPlaneWhoseNormalPointsAway) {
  E0 e(0.1, 0.6, 0.5, 10);
  std::get<Plane>(e.scene.objects[0].shape).normal = {0, 0, -1};  // pointing away from the camera
  e.light();
  // Face-forwarding turns N to (0,0,1): the same 0.3436870912 as AllTermsAddUp.
  EXPECT_NEAR(e.image().color[0], 0.3436870912, kFloat);
}

TEST(Phong, DirectionalLightIsNotAttenuated) {
  E0 e(0, 0.6, 0.5, 10);
  // Travelling along (−3, 0, −4)/5: L = (0.6, 0, 0.8), the geometry of the point light.
  test::add_directional_light(e.scene, {-3, 0, -4});
  EXPECT_NEAR(e.image().color[0], 0.2936870912, kFloat);
}

TEST(Phong, SeveralLightsAdd) {
  E0 e(0, 0.6, 0, 1);
  e.light({3, 0, 4}, Color(1, 0, 0));   // L·N = 0.8: red 0.24
  e.light({0, 0, 2}, Color(0, 1, 0));   // L·N = 1:   green 0.6·0.5 = 0.3
  e.light({0, -4, 3}, Color(0, 0, 1));  // L = (0,−0.8,0.6): blue 0.6·0.5·0.6 = 0.18
  const ImageLayers im = e.image();
  EXPECT_NEAR(im.color[0], 0.24, kFloat);
  EXPECT_NEAR(im.color[1], 0.3, kFloat);
  EXPECT_NEAR(im.color[2], 0.18, kFloat);
}

TEST(Shadows, OccluderBlocksDiffuseAndSpecularWhenOn) {
  E0 e(0.1, 0.6, 0.5, 10);
  e.light();
  // A sphere of radius 0.5 at (1.5, 0, 2) sits on the segment from P to the light.
  test::add_sphere(e.scene, {1.5, 0, 2}, 0.5, e.material);
  EXPECT_NEAR(e.image().color[0], 0.05, kFloat);  // ambient only
}

TEST(Shadows, OccluderIsIgnoredWhenTheLightCastsNoShadows) {
  E0 e(0.1, 0.6, 0.5, 10);
  e.light().shadows = false;
  test::add_sphere(e.scene, {1.5, 0, 2}, 0.5, e.material);
  EXPECT_NEAR(e.image().color[0], 0.3436870912, kFloat);
}

TEST(Shadows, ObjectBeyondThePointLightCastsNoShadow) {
  // The ray from (0.5,0,5) hits P = (0.5,0,0). The light at (0,0,2) gives d = √4.25 and
  // L·N = 2/√4.25. A sphere at (−0.25,0,3) lies on the line from P through the light, but
  // beyond it (at 1.5× the light's distance): P stays lit, 0.6·0.5·2/√4.25.
  Scene s;
  test::one_ray_camera(s, {0.5, 0, 5}, {0, 0, -1});
  const int m = test::add_material(s, Color(0.5), 0, 0.6, 0, 1);
  test::add_plane(s, {0, 0, 0}, {0, 0, 1}, m);
  test::add_point_light(s, {0, 0, 2});
  test::add_sphere(s, {-0.25, 0, 3}, 0.1, m);
  EXPECT_NEAR(test::render_layers(s).color[0], 0.6 / std::sqrt(4.25), kFloat);
}

TEST(Shadows, SphereDoesNotShadowItselfAtAGrazingLight) {
  // Camera ray hits a unit sphere at its top-front; a directional light skims it at 89.9°
  // from the normal. A lit point must stay lit: diffuse = Kd·O·cos(89.9°).
  Scene s;
  test::one_ray_camera(s, {0, 0, 5}, {0, 0, -1});
  const int m = test::add_material(s, Color(1), 0, 1, 0, 1);
  test::add_sphere(s, {0, 0, 0}, 1, m);
  const double a = glm::radians(89.9);
  test::add_directional_light(s, {-std::sin(a), 0, -std::cos(a)});  // L = (sin a, 0, cos a)
  // N = (0,0,1) at P = (0,0,1): L·N = cos(89.9°) = 1.745e-3.
  EXPECT_NEAR(test::render_layers(s).color[0], std::cos(a), kFloat);
}

}  // namespace
}  // namespace phong
