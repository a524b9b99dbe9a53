// Unit tests of the POV model conversion: camera vectors, finishes, attenuation compensation,
// rescaling, id encoding. No POV-Ray needed.
#include <cfloat>
#include <cmath>

#include <gtest/gtest.h>

#include "povexport/pov_model.h"
#include "test_scenes.h"

namespace phong::pov {
namespace {

using test::add_material;

// The camera's vectors, derived by hand from the camera definition (docs/model.md, "Camera rays
// and sampling", and scene/camera.h): D̂ = normalize(look_at − position), R̂ = normalize(D̂ × up),
// Û = R̂ × D̂; perspective |U| = 1, |D| = 1/(2·tan(fov/2)), |R| = W/H; orthographic |U| = height,
// |R| = height·W/H, |D| = 1. The exporter writes them as direction/right/up (docs/model.md,
// "POV-Ray 3.7 semantics", Camera), with lengths × scale only where they are lengths.
constexpr double kCameraTolerance = 1e-15;  // a few roundings of numbers of size ~1

void expect_near(const Vec3& actual, const Vec3& expected, const char* what) {
  for (int a = 0; a < 3; ++a)
    EXPECT_NEAR(actual[a], expected[a], kCameraTolerance) << what << ", component " << a;
}

TEST(PovModel, PerspectiveCameraVectorsAreTheDerivedFrame) {
  // Looking from (1, 2, 3) towards (4, 2, −1): the view vector is (3, 0, −4), length 5, so
  // D̂ = (0.6, 0, −0.8). With up = (0, 1, 0):
  //   D̂ × up = (0·0 − (−0.8)·1, (−0.8)·0 − 0.6·0, 0.6·1 − 0·0) = (0.8, 0, 0.6) = R̂ (unit already),
  //   Û = R̂ × D̂ = (0·(−0.8) − 0.6·0, 0.6·0.6 − 0.8·(−0.8), 0.8·0 − 0·0.6) = (0, 1, 0).
  // fov = 90°: |D| = 1/(2·tan 45°) = 0.5; 8×6 pixels: |R| = 8/6 = 4/3; |U| = 1.
  //   D = (0.3, 0, −0.4), R = (16/15, 0, 0.8), U = (0, 1, 0).
  Camera cam;
  cam.position = {1, 2, 3};
  cam.look_at = {4, 2, -1};
  cam.up = {0, 1, 0};
  cam.fov = 90;
  const PovCamera c = convert_camera(cam, Output{8, 6, 1}, 1);
  EXPECT_FALSE(c.orthographic);
  EXPECT_EQ(c.location, Vec3(1, 2, 3));
  expect_near(c.direction, Vec3(0.3, 0, -0.4), "direction");
  expect_near(c.right, Vec3(16.0 / 15.0, 0, 0.8), "right");
  expect_near(c.up, Vec3(0, 1, 0), "up");
}

TEST(PovModel, PerspectiveCameraRollsWithUpAndIgnoresItsComponentAlongTheView) {
  // From (0, 0, 5) towards the origin: D̂ = (0, 0, −1). up = (1, 1, 7) leans 45° to the right and
  // has a component along the view, which the cross products drop:
  //   D̂ × up = (0·7 − (−1)·1, (−1)·1 − 0·7, 0·1 − 0·1) = (1, −1, 0), R̂ = (1, −1, 0)/√2,
  //   Û = R̂ × D̂ = ((−1)·(−1) − 0·0, 0·0 − 1·(−1), 1·0 − (−1)·0)/√2 = (1, 1, 0)/√2.
  // fov = 60°: |D| = 1/(2·tan 30°) = √3/2; 4×2 pixels: |R| = 2; |U| = 1.
  Camera cam;
  cam.position = {0, 0, 5};
  cam.look_at = {0, 0, 0};
  cam.up = {1, 1, 7};
  cam.fov = 60;
  const PovCamera c = convert_camera(cam, Output{4, 2, 1}, 1);
  const double r2 = 1 / std::sqrt(2.0);
  EXPECT_EQ(c.location, Vec3(0, 0, 5));
  expect_near(c.direction, Vec3(0, 0, -std::sqrt(3.0) / 2), "direction");
  expect_near(c.right, Vec3(2 * r2, -2 * r2, 0), "right");
  expect_near(c.up, Vec3(r2, r2, 0), "up");
  // The vertical field of view follows: the ray through the top edge's middle, D + U/2, makes
  // fov/2 = 30° with D (tan = |U/2|/|D| = 0.5/(√3/2) = 1/√3).
  const Vec3 top = c.direction + 0.5 * c.up;
  EXPECT_NEAR(std::acos(glm::dot(glm::normalize(top), glm::normalize(c.direction))), M_PI / 6, 1e-14);
}

TEST(PovModel, PerspectiveCameraKeepsItsAnglesUnderRescale) {
  // The default camera, (0, 0, 5) looking at the origin with up (0, 1, 0) and fov 45°, 4×3:
  // D̂ = (0, 0, −1), R̂ = (0, 0, −1) × (0, 1, 0) = (0·0 − (−1)·1, (−1)·0 − 0·0, 0) = (1, 0, 0),
  // Û = (1, 0, 0) × (0, 0, −1) = (0·(−1) − 0·0, 0·0 − 1·(−1), 0) = (0, 1, 0);
  // |D| = 1/(2·tan 22.5°) = 1/(2(√2 − 1)) = (√2 + 1)/2, |R| = 4/3, |U| = 1.
  // Only the location is a length: × 8; D, R, U fix the field of view and stay.
  Camera cam;
  cam.position = {0, 0, 5};
  const PovCamera c = convert_camera(cam, Output{4, 3, 1}, 8);
  EXPECT_EQ(c.location, Vec3(0, 0, 40));
  expect_near(c.direction, Vec3(0, 0, -(std::sqrt(2.0) + 1) / 2), "direction");
  expect_near(c.right, Vec3(4.0 / 3.0, 0, 0), "right");
  expect_near(c.up, Vec3(0, 1, 0), "up");
}

TEST(PovModel, OrthographicCameraScalesLocationRightAndUp) {
  // From (0, 1, −5) towards (0, 1, 0): D̂ = (0, 0, 1); with up = (0, 1, 0),
  //   R̂ = (0, 0, 1) × (0, 1, 0) = (0·0 − 1·1, 1·0 − 0·0, 0·1 − 0·0) = (−1, 0, 0)
  //   (looking along +z with y up, the image's right is −x), Û = (−1, 0, 0) × (0, 0, 1) =
  //   (0·1 − 0·0, 0·0 − (−1)·1, 0) = (0, 1, 0).
  // height 2, 4×2 pixels: |U| = 2, |R| = 2·4/2 = 4, |D| = 1. Scale 4 multiplies the lengths
  // (location, R, U) but not the unit direction: location (0, 4, −20), right (−16, 0, 0),
  // up (0, 8, 0), direction (0, 0, 1).
  const Camera cam = test::orthographic_camera({0, 1, -5}, {0, 1, 0}, 2);
  const PovCamera c = convert_camera(cam, Output{4, 2, 1}, 4);
  EXPECT_TRUE(c.orthographic);
  EXPECT_EQ(c.location, Vec3(0, 4, -20));
  expect_near(c.direction, Vec3(0, 0, 1), "direction");
  expect_near(c.right, Vec3(-16, 0, 0), "right");
  expect_near(c.up, Vec3(0, 8, 0), "up");
}

TEST(PovModel, FinishCarriesEveryCoefficientOfTheMaterial) {
  Material m;
  m.ka = 0.1;
  m.kd = 0.6;
  m.ks = 0.5;
  m.n = 10;
  const PovFinish f = convert_finish(m, true, true, TermSelection::all);
  EXPECT_EQ(f.ambient, 0.1);
  EXPECT_EQ(f.diffuse, 0.6);
  EXPECT_EQ(f.phong, 0.5);
  EXPECT_EQ(f.phong_size, 10);
  EXPECT_EQ(f.specular, 0);
}

TEST(PovModel, FinishKeepsOnlyTheSelectedTermsOfAPass) {
  Material m;
  m.ka = 0.1;
  m.kd = 0.6;
  m.ks = 0.5;
  m.n = 10;
  const PovFinish ambient_only = convert_finish(m, true, false, TermSelection::all);
  EXPECT_EQ(ambient_only.ambient, 0.1);
  EXPECT_EQ(ambient_only.diffuse, 0);
  EXPECT_EQ(ambient_only.phong, 0);
  const PovFinish diffuse = convert_finish(m, false, true, TermSelection::diffuse);
  EXPECT_EQ(diffuse.ambient, 0);
  EXPECT_EQ(diffuse.diffuse, 0.6);
  EXPECT_EQ(diffuse.phong, 0);
  const PovFinish specular = convert_finish(m, false, true, TermSelection::specular);
  EXPECT_EQ(specular.diffuse, 0);
  EXPECT_EQ(specular.phong, 0.5);
}

TEST(PovModel, ZeroExponentSpecularIsBlinnWithExponentThatPowMakesOne) {
  Material m;
  m.ks = 0.25;
  m.n = 0;
  const PovFinish f = convert_finish(m, false, true, TermSelection::all);
  EXPECT_EQ(f.phong, 0);
  EXPECT_EQ(f.specular, 0.25);
  EXPECT_EQ(f.roughness, zero_exponent_roughness);
  // POV-Ray stores roughness in float32 and keeps 1/roughness (float32 again) as the exponent.
  const auto exponent = static_cast<float>(1.0 / static_cast<double>(static_cast<float>(f.roughness)));
  EXPECT_GT(exponent, 0.0f);
  // pow(c, 1e-30) = exp(1e-30·ln c) with |ln c| <= 745 for every positive double: exactly 1.
  for (double c : {4.9e-324, 1e-300, 1e-10, 0.5, 1.0})
    EXPECT_EQ(std::pow(c, static_cast<double>(exponent)), 1.0) << c;
}

TEST(PovModel, InverseSquareFadeCompensationGivesInverseSquareWithinEpsilonBound) {
  Scene s = test::e0_scene();
  s.lights[0].attenuation = InverseSquare{};
  s.lights[0].intensity = {3, 3, 3};
  const ScenePlan plan = plan_scene(s);
  const PovLight l = convert_light(s, plan, 0, 1.0);
  const double eps = l.fade_distance;
  EXPECT_EQ(l.fade_power, 2);
  int e = 0;
  EXPECT_EQ(std::frexp(eps, &e), 0.5) << "epsilon is a power of two";
  for (double d : {1.0, 5.0, 40.0}) {
    // POV-Ray: colour·2/(1 + (d_pov/ε)²) with d_pov = scale·d; ours: Ip/d².
    const double d_pov = plan.scale * d;
    const double pov = l.color.x * 2 / (1 + std::pow(d_pov / eps, 2));
    const double ours = 3 / (d * d);
    EXPECT_LE(std::abs(pov - ours) / ours, (eps / d_pov) * (eps / d_pov) + 1e-15) << d;
  }
}

TEST(PovModel, InverseSquareEpsilonIsPowerOfTwoAtMostAHundredThousandthOfTheClearance) {
  for (double clearance : {1e-3, 0.7, 5.0, 300.0}) {
    const double eps = inverse_square_epsilon(clearance, 100);
    int e = 0;
    EXPECT_EQ(std::frexp(eps, &e), 0.5);
    EXPECT_LE(eps, 1e-5 * clearance);
    EXPECT_GT(eps, 0.5e-5 * clearance);
  }
  // No clearance known (no objects): the extent decides.
  EXPECT_LE(inverse_square_epsilon(std::numeric_limits<double>::infinity(), 100), 1e-3);
}

TEST(PovModel, ScaleIsOneInsideTheComfortableRange) {
  for (double extent : {64.0, 100.0, 4096.0}) EXPECT_EQ(choose_scale(extent), 1.0) << extent;
  EXPECT_EQ(choose_scale(0), 1.0);
}

TEST(PovModel, ScaleIsThePowerOfTwoThatBringsTheExtentIntoRange) {
  for (double extent : {1e-9, 1e-3, 0.5, 63.9, 4097.0, 1e6, 1e12}) {
    const double s = choose_scale(extent);
    int e = 0;
    EXPECT_EQ(std::frexp(s, &e), 0.5) << extent;
    EXPECT_GE(extent * s, comfortable_extent_min) << extent;
    EXPECT_LE(extent * s, comfortable_extent_max) << extent;
  }
}

TEST(PovModel, RescaleMapsLengthsAndInverseSquareIntensityAsDerived) {
  // A scene 1e-3 units across: every length is multiplied by s, inverse-square intensity by s².
  Scene s;
  s.output = {4, 4, 1};
  s.camera = test::orthographic_camera({0, 0, -2e-3}, {0, 0, 0}, 1e-3);
  add_material(s, {1, 1, 1}, 0.1, 0.6, 0, 10);
  const Sphere sph = test::add_sphere(s, {1e-4, 0, 0}, 2e-4, 0);
  test::last_object(s).transform[3] = glm::dvec4(1e-4, 2e-4, 0, 1);  // a translation
  test::last_object(s).transform[0][1] = 0.5;                         // and a shear
  test::add_point_light(s, {0, 1e-3, -1e-3}, {2, 2, 2}).attenuation = InverseSquare{};
  test::add_point_light(s, {0, 0, -1e-3}, {1, 1, 1});
  test::add_point_light(s, {0, 0, -1e-3}, {1, 1, 1});
  Light& win = s.lights[1];  // references taken after the last push_back
  win.attenuation = Windowed{3e-3, 2};
  Light& fade = s.lights[2];
  fade.attenuation = PovFade{1e-3, 2};

  const ScenePlan plan = plan_scene(s);
  ASSERT_TRUE(plan.errors.empty());
  const double k = plan.scale;
  ASSERT_GT(k, 1);
  EXPECT_GE(plan.bounds.extent() * k, comfortable_extent_min);

  const PovScene pov = build_pass(s, plan, {PassContent::Kind::scene, -1, TermSelection::all, 1.0});
  const auto& ps = std::get<PovSphere>(pov.objects.at(0).shape);
  EXPECT_EQ(ps.center, sph.center * k);
  EXPECT_EQ(ps.radius, sph.radius * k);
  // S·M·S⁻¹: linear part unchanged, translation × k.
  const Mat4& m = *pov.objects[0].matrix;
  EXPECT_EQ(m[0][1], 0.5);
  EXPECT_EQ(m[3][0], 1e-4 * k);
  EXPECT_EQ(m[3][1], 2e-4 * k);
  EXPECT_EQ(pov.camera.location, s.camera.position * k);

  const PovLight& sq = pov.lights.at(0);
  EXPECT_EQ(sq.location, s.lights[0].position * k);
  EXPECT_EQ(sq.color.x, 2 * k * k / (2 * sq.fade_distance * sq.fade_distance));
  EXPECT_EQ(pov.lights.at(2).fade_distance, 1e-3 * k);
  EXPECT_EQ(convert_window(win, k).radius, 3e-3 * k);
  EXPECT_EQ(convert_window(win, k).center, win.position * k);
}

TEST(PovModel, DirectionalLightPointsAlongDirectionFromBeyondTheScene) {
  Scene s = test::e0_scene();
  s.lights.clear();
  test::add_sphere(s, {10, 20, 30}, 5, 0);
  const Vec3 dir = glm::normalize(Vec3(-0.6, 0.3, 0.8));
  test::add_directional_light(s, dir, {1, 1, 1});
  const ScenePlan plan = plan_scene(s);
  const PovLight l = convert_light(s, plan, 0, 1.0);
  EXPECT_TRUE(l.parallel);
  // POV-Ray's L = normalize(location − point_at) must be −direction.
  const Vec3 L = glm::normalize(l.location - l.point_at);
  EXPECT_NEAR(glm::length(L + dir), 0, 1e-15);
  // Every bounded point is in front of the light plane by more than POV-Ray's 1e7 limit.
  const Aabb& b = plan.bounds;
  for (int i = 0; i < 8; ++i) {
    const Vec3 corner((i & 1) ? b.hi.x : b.lo.x, (i & 2) ? b.hi.y : b.lo.y, (i & 4) ? b.hi.z : b.lo.z);
    EXPECT_GT(glm::dot(l.location - corner * plan.scale, L), 1e7);
  }
}

TEST(PovModel, ObjectIdRoundTripsThroughFloat32And16BitRounding) {
  for (int k : {0, 1, 2, 1000, 65533, 65534, 65535, 65536, 123456, 4000000}) {
    const Color c = encode_object_id(k);
    // POV-Ray: float32 pigment × ambient 1 × ambient_light 1, then floor(x·65535 + 0.5) in float32.
    const auto q = [](double v) {
      const float x = static_cast<float>(v);
      return static_cast<std::uint16_t>(std::floor(x * 65535.0f + 0.5f));
    };
    EXPECT_EQ(decode_object_id(q(c.x), q(c.y)), k);
    EXPECT_EQ(c.z, 0);
  }
  EXPECT_EQ(decode_object_id(0, 0), -1) << "black background";
}

TEST(PovModel, DistanceLowerBoundIsExactForPlainShapesAndConservativeUnderTransforms) {
  Scene s;
  add_material(s, {1, 1, 1}, 0, 1, 0, 1);
  test::add_sphere(s, {0, 0, 0}, 1, 0);
  test::add_box(s, {-1, -1, -1}, {1, 1, 1}, 0);
  test::add_triangle(s, {0, 0, 0}, {1, 0, 0}, {0, 1, 0}, 0);
  test::add_sphere(s, {0, 0, 0}, 1, 0);
  test::last_object(s).transform[0][0] = 2;  // ellipsoid with semi-axes 2, 1, 1
  const Vec3 p(0, 0, 3);
  EXPECT_DOUBLE_EQ(distance_lower_bound(s.objects[0], p), 2);
  EXPECT_DOUBLE_EQ(distance_lower_bound(s.objects[1], p), 2);
  EXPECT_DOUBLE_EQ(distance_lower_bound(s.objects[1], Vec3(0.5, 0, 0)), 0.5) << "inside the box";
  EXPECT_DOUBLE_EQ(distance_lower_bound(s.objects[2], p), 3);
  const double d = distance_lower_bound(s.objects[3], p);
  EXPECT_GT(d, 0);
  EXPECT_LE(d, 2) << "true distance from (0,0,3) to the ellipsoid is 2";
}

TEST(PovModel, PlanReportsInvalidIndicesAndTransforms) {
  Scene s = test::e0_scene();
  s.objects[0].material = 7;
  test::add_sphere(s, {0, 0, 1}, 1, 0);
  test::last_object(s).transform[0][0] = 0;  // singular
  test::last_object(s).transform[1][1] = 0;
  test::add_sphere(s, {0, 0, 1}, 1, 0);
  test::last_object(s).transform[0][3] = 0.5;  // projective row
  const ScenePlan plan = plan_scene(s);
  ASSERT_EQ(plan.errors.size(), 3u);
  EXPECT_EQ(plan.errors[0].location, "e0.json#/objects/0/material");
  EXPECT_NE(plan.errors[1].message.find("singular"), std::string::npos);
  EXPECT_NE(plan.errors[2].message.find("affine"), std::string::npos);
}

TEST(PovModel, EqualMeshesShareTheFirstObjectsDeclaration) {
  // Objects 2 and 3 hold equal octahedra (different transforms and materials): both use object
  // 2's declaration. Object 4's mesh differs. Non-meshes use none.
  const Scene s = test::multipass_mesh_scene();
  const ScenePlan plan = plan_scene(s);
  EXPECT_EQ(plan.mesh_declaration, (std::vector<int>{-1, -1, 2, 2, 4}));
  const std::vector<PovMeshDeclaration> d = declare_meshes(s, plan);
  ASSERT_EQ(d.size(), 2u);
  EXPECT_EQ(d[0].identifier, "Phong_Mesh_2");
  EXPECT_EQ(d[0].objects, (std::vector<int>{2, 3}));
  EXPECT_EQ(d[1].identifier, "Phong_Mesh_4");
  EXPECT_EQ(d[1].objects, std::vector<int>{4});
  // The declaration holds the mesh in POV units (object space × scale); each object its matrix.
  ASSERT_EQ(d[0].mesh.vertices.size(), 6u);
  EXPECT_EQ(d[0].mesh.vertices[0], Vec3(plan.scale, 0, 0));
  const PovScene pass = build_pass(s, plan, {PassContent::Kind::ambient, -1, TermSelection::all, 1});
  ASSERT_EQ(pass.objects.size(), 5u);
  EXPECT_EQ(std::get<PovDeclared>(pass.objects[2].shape).identifier, "Phong_Mesh_2");
  EXPECT_EQ(std::get<PovDeclared>(pass.objects[3].shape).identifier, "Phong_Mesh_2");
  EXPECT_EQ(std::get<PovDeclared>(pass.objects[4].shape).identifier, "Phong_Mesh_4");
  EXPECT_TRUE(pass.objects[3].matrix.has_value());
  EXPECT_EQ(pass.objects[3].texture, 1);
}

}  // namespace
}  // namespace phong::pov
