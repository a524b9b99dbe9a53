// lint/scene_warnings.h: each warning on a scene built to have the mistake, the same scene
// without it (no warning), and the claims behind the warnings checked with the renderer
// (an object or light said to affect no pixel changes no pixel when removed). Every bundled
// scene is free of warnings but the one that has the mistake on purpose.
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include "lint/scene_warnings.h"
#include "renderer/render.h"
#include "scene/loader.h"
#include "support/scene_builder.h"

namespace phong {
namespace {

using test::add_box;
using test::add_directional_light;
using test::add_material;
using test::add_mesh;
using test::add_object;
using test::add_plane;
using test::add_point_light;
using test::add_sphere;

// A unit sphere at the origin on a floor at y = −1, seen from (0, 1, 6), one light above.
Scene base_scene() {
  Scene s;
  s.source = "t.json";
  s.output = {64, 48, 1};
  s.camera.position = {0, 1, 6};
  s.camera.look_at = {0, 0, 0};
  s.camera.fov = 40;
  const int m = add_material(s, {0.8, 0.5, 0.3}, 0.2, 0.6, 0.3, 20);
  add_sphere(s, {0, 0, 0}, 1, m);
  add_plane(s, {0, -1, 0}, {0, 1, 0}, m);
  add_point_light(s, {3, 5, 4});
  return s;
}

std::vector<SceneWarning> warnings_of(const Scene& s) { return scene_warnings(s, s.output); }

std::vector<std::string> codes(const Scene& s) {
  std::vector<std::string> c;
  for (const SceneWarning& w : warnings_of(s)) c.push_back(w.code);
  return c;
}

// The one warning of the scene, which must have that code and location.
SceneWarning only(const Scene& s, const std::string& code, const std::string& location) {
  const std::vector<SceneWarning> w = warnings_of(s);
  EXPECT_EQ(w.size(), 1u);
  if (w.empty()) return {};
  EXPECT_EQ(w[0].code, code) << w[0].format();
  EXPECT_EQ(w[0].location, location) << w[0].format();
  return w[0];
}

FloatBuffer colour(const Scene& s) { return render(compile(s, s.output), {.threads = 1}).color; }

// A closed unit cube mesh, [−1, 1]³, with its 8 corners shared by 12 triangles.
void add_cube_mesh(Scene& s, double half, int material) {
  std::vector<Vec3> p;
  for (int i = 0; i < 8; ++i) p.push_back({(i & 1) ? half : -half, (i & 2) ? half : -half, (i & 4) ? half : -half});
  const std::vector<glm::ivec3> t = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                                     {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  add_mesh(s, p, {}, t, material);
}

TEST(SceneWarnings, TheBaseSceneHasNone) { EXPECT_TRUE(warnings_of(base_scene()).empty()); }

TEST(SceneWarnings, FovUnderOneDegree) {
  Scene s = base_scene();
  s.camera.fov = 0.7;
  const SceneWarning w = only(s, kWarningFovInDegrees, "t.json#/camera/fov");
  EXPECT_NE(w.message.find("fov is in degrees"), std::string::npos) << w.message;
  EXPECT_NE(w.message.find("40.1"), std::string::npos) << w.message;  // 0.7 rad = 40.1°
  s.camera.fov = 1;  // the threshold itself is fine
  EXPECT_TRUE(warnings_of(s).empty());
  s.camera.type = CameraType::orthographic;  // fov does not apply
  s.camera.fov = 0.5;
  EXPECT_TRUE(warnings_of(s).empty());
}

TEST(SceneWarnings, CameraInsideEachClosedKind) {
  const auto with = [](auto shape) {
    Scene s = base_scene();
    add_object(s, shape, 0);
    return s;
  };
  // The camera at (0, 1, 6) inside each kind of closed solid around it.
  for (const Scene& s : {with(Sphere{{0, 1, 6}, 0.5}), with(Box{{-1, 0, 5}, {1, 2, 7}}),
                         with(Cylinder{{0, 1, 5}, {0, 1, 7}, 0.5, false}), with(Cone{{0, 1, 5}, 1, {0, 1, 7}, 0, false})}) {
    const SceneWarning w = only(s, kWarningCameraInside, "t.json#/camera/position");
    EXPECT_NE(w.message.find("objects/2"), std::string::npos) << w.message;
  }
  Scene mesh = base_scene();
  add_cube_mesh(mesh, 0.5, 0);
  mesh.objects.back().transform = glm::translate(Mat4(1.0), Vec3(0, 1, 6));
  only(mesh, kWarningCameraInside, "t.json#/camera/position");
  // Open or flat kinds have no inside, and a mesh with a hole is not closed.
  EXPECT_TRUE(warnings_of(with(Cylinder{{0, 1, 5}, {0, 1, 7}, 0.5, true})).empty());
  EXPECT_TRUE(warnings_of(with(Disc{{0, 1, 6}, {0, 0, 1}, 1, 0})).empty());
  Scene holed = mesh;
  std::get<Mesh>(holed.objects.back().shape).indices.pop_back();
  EXPECT_TRUE(warnings_of(holed).empty());
  // Near but outside, and on the surface: nothing.
  EXPECT_TRUE(warnings_of(with(Sphere{{0, 1, 5.4}, 0.5})).empty());
  EXPECT_TRUE(warnings_of(with(Sphere{{0, 1, 5.5}, 0.5})).empty());
}

TEST(SceneWarnings, InsideTestsAreInObjectSpace) {
  // A box [−1, 1]³ scaled by (1, 1, 0.1), turned 45° about y and moved to (0, 1, 6): a thin
  // slab across the diagonal of its world bounding box (|x|, |z| ≤ 0.78 about the centre).
  Scene s = base_scene();
  add_box(s, {-1, -1, -1}, {1, 1, 1}, 0);
  s.objects.back().transform = glm::translate(Mat4(1.0), Vec3(0, 1, 6)) *
                               glm::rotate(Mat4(1.0), glm::radians(45.0), Vec3(0, 1, 0)) *
                               glm::scale(Mat4(1.0), Vec3(1, 1, 0.1));
  // Offset (0.5, 0, −0.5) lies along the slab (local x = 0.71 ≤ 1, local z = 0): inside.
  s.camera.position = {0.5, 1, 5.5};
  only(s, kWarningCameraInside, "t.json#/camera/position");
  // Offset (0.5, 0, 0.5) is across it (local z = 7.1 > 1), though inside its bounding box.
  s.camera.position = {0.5, 1, 6.5};
  EXPECT_TRUE(warnings_of(s).empty());
}

TEST(SceneWarnings, LightInsideAClosedObject) {
  Scene s = base_scene();
  add_point_light(s, {0, 0.2, 0}).name = "bulb";  // inside the unit sphere
  const SceneWarning w = only(s, kWarningLightInside, "t.json#/lights/1");
  EXPECT_NE(w.message.find("\"bulb\""), std::string::npos) << w.message;
  // The claim: the light adds nothing to the image.
  Scene without = s;
  without.lights.pop_back();
  EXPECT_EQ(colour(s), colour(without));
  // Without shadows it shines through: no warning, and the image changes.
  s.lights.back().shadows = false;
  EXPECT_TRUE(warnings_of(s).empty());
  EXPECT_NE(colour(s), colour(without));
  // With the camera inside the same sphere the light is seen: only the camera warns.
  s.lights.back().shadows = true;
  s.camera.position = {0, 0, 0.5};
  s.camera.look_at = {0, 0, -1};
  EXPECT_EQ(codes(s), std::vector<std::string>{kWarningCameraInside});
  // Inside a closed mesh (the cube, around the sphere).
  Scene m = base_scene();
  add_cube_mesh(m, 0.4, 0);
  m.objects.erase(m.objects.begin());  // the cube alone on the floor
  add_point_light(m, {0.1, 0.2, -0.1});
  only(m, kWarningLightInside, "t.json#/lights/1");
}

TEST(SceneWarnings, LightsThatAddNothing) {
  Scene s = base_scene();
  add_point_light(s, {-3, 4, 2}, Color(0));
  EXPECT_NE(only(s, kWarningLightAddsNothing, "t.json#/lights/1").message.find("intensity is 0"), std::string::npos);

  // A windowed light whose radius reaches no surface: the nearest is the sphere, 5 − 1 = 4
  // away from (0, 5, 0)... and the floor 6 away. Radius 3.9: nothing; 4.1: the sphere's top.
  Scene w = base_scene();
  Light& l = add_point_light(w, {0, 5, 0});
  l.attenuation = Windowed{3.9, 2};
  only(w, kWarningLightAddsNothing, "t.json#/lights/1");
  Scene without = w;
  without.lights.pop_back();
  EXPECT_EQ(colour(w), colour(without));
  std::get<Windowed>(w.lights.back().attenuation).radius = 4.1;
  EXPECT_TRUE(warnings_of(w).empty());
  EXPECT_NE(colour(w), colour(without));
}

TEST(SceneWarnings, LightBeyondAPlaneFromTheCamera) {
  Scene s = base_scene();
  add_point_light(s, {1, -3, 2});  // below the floor; the camera is above it
  const SceneWarning w = only(s, kWarningLightAddsNothing, "t.json#/lights/1");
  EXPECT_NE(w.message.find("objects/1"), std::string::npos) << w.message;
  Scene without = s;
  without.lights.pop_back();
  EXPECT_EQ(colour(s), colour(without));
  // Without shadows it lights the sphere's underside through the floor.
  s.lights.back().shadows = false;
  EXPECT_TRUE(warnings_of(s).empty());
  EXPECT_NE(colour(s), colour(without));
  // A directional light shining up through the floor, and one shining down.
  Scene d = base_scene();
  add_directional_light(d, glm::normalize(Vec3(0.2, 1, 0.1)));
  only(d, kWarningLightAddsNothing, "t.json#/lights/1");
  d.lights.back().direction = glm::normalize(Vec3(0.2, -1, 0.1));
  EXPECT_TRUE(warnings_of(d).empty());
}

TEST(SceneWarnings, ObjectOutOfViewWithoutShadowInView) {
  // A sphere behind the camera, the light in front of it: its shadow falls away from the view.
  Scene s = base_scene();
  add_sphere(s, {0, 1, 9}, 0.5, 0);
  const SceneWarning w = only(s, kWarningObjectUnseen, "t.json#/objects/2");
  Scene without = s;
  without.objects.pop_back();
  EXPECT_EQ(colour(s), colour(without));
  // Moved to the light's far side so that it shadows the floor in view: no warning, and the
  // image does change.
  Scene shadowing = base_scene();
  shadowing.lights[0].position = {0, 3, 12};
  add_sphere(shadowing, {0, 2.5, 9}, 0.8, 0);
  Scene bare = shadowing;
  bare.objects.pop_back();
  EXPECT_NE(colour(shadowing), colour(bare));
  EXPECT_TRUE(warnings_of(shadowing).empty());
  // Off to the side under a directional light that throws its shadow into the view.
  Scene side = base_scene();
  side.lights[0] = Light{};
  side.lights[0].type = LightType::directional;
  side.lights[0].direction = glm::normalize(Vec3(-1, -0.4, 0));
  add_box(side, {6, 0, -1}, {7, 3, 1}, 0);
  Scene side_bare = side;
  side_bare.objects.pop_back();
  EXPECT_NE(colour(side), colour(side_bare));
  EXPECT_TRUE(warnings_of(side).empty());
  side.lights[0].direction = glm::normalize(Vec3(1, -0.4, 0));  // throws it away from the view
  side_bare.lights = side.lights;
  only(side, kWarningObjectUnseen, "t.json#/objects/2");
  EXPECT_EQ(colour(side), colour(side_bare));
  // A light that casts no shadows: nothing out of view shows.
  Scene noshadow = shadowing;
  noshadow.lights[0].shadows = false;
  only(noshadow, kWarningObjectUnseen, "t.json#/objects/2");
  EXPECT_EQ(colour(noshadow), [&] {
    Scene b = noshadow;
    b.objects.pop_back();
    return colour(b);
  }());
}

TEST(SceneWarnings, PlaneOutOfView) {
  // A wall behind the camera facing it: unseen, and the light is on the view's side.
  Scene s = base_scene();
  add_plane(s, {0, 0, 8}, {0, 0, 1}, 0);
  only(s, kWarningObjectUnseen, "t.json#/objects/2");
  // The light behind that wall: then the wall shadows everything (and the light warns).
  s.lights[0].position = {0, 3, 9};
  EXPECT_EQ(codes(s), std::vector<std::string>{kWarningLightAddsNothing});
}

TEST(SceneWarnings, OrthographicView) {
  Scene s = base_scene();
  s.camera = test::orthographic_camera({0, 1, 6}, {0, 0, 0}, 4);
  EXPECT_TRUE(warnings_of(s).empty());
  add_sphere(s, {5, 0, 0}, 0.5, 0);  // beside the view (it is 4 high, 16/3 wide at 64x48)
  s.lights[0].shadows = false;
  only(s, kWarningObjectUnseen, "t.json#/objects/2");
  s.objects.back().shape = Sphere{{2, 0, 0}, 0.5};  // inside it
  EXPECT_TRUE(warnings_of(s).empty());
}

TEST(SceneWarnings, MeshScale) {
  Scene s = base_scene();
  add_cube_mesh(s, 150, 0);  // diagonal 520 against the sphere's 3.46: 150×
  s.objects.back().transform = glm::translate(Mat4(1.0), Vec3(0, 0, -400));
  const SceneWarning w = only(s, kWarningMeshScale, "t.json#/objects/2");
  EXPECT_NE(w.message.find("150× larger"), std::string::npos) << w.message;
  Scene ok = base_scene();
  add_cube_mesh(ok, 20, 0);  // 20×: fine
  ok.objects.back().transform = glm::translate(Mat4(1.0), Vec3(0, 0, -60));
  EXPECT_TRUE(warnings_of(ok).empty());
  Scene tiny = base_scene();
  add_cube_mesh(tiny, 0.005, 0);  // diagonal 0.0173: 200× smaller than 3.46
  tiny.objects.back().transform = glm::translate(Mat4(1.0), Vec3(2, 0, 0));
  only(tiny, kWarningMeshScale, "t.json#/objects/2");
  // A mesh alone is measured against its distance from the camera (about 6 here).
  Scene alone;
  alone.source = "t.json";
  alone.output = {64, 48, 1};
  alone.camera.position = {0, 1, 6};
  add_material(alone, Color(1), 0.1, 0.6, 0, 1);
  add_point_light(alone, {3, 5, 4});
  add_cube_mesh(alone, 0.5, 0);
  EXPECT_TRUE(warnings_of(alone).empty());
  alone.objects.back().transform = glm::scale(Mat4(1.0), Vec3(0.01));
  only(alone, kWarningMeshScale, "t.json#/objects/0");
}

// Random scenes: whatever the analysis says affects no pixel must change no pixel when removed.
TEST(SceneWarnings, NoWrongClaimOnRandomScenes) {
  std::mt19937 rng(14);
  std::uniform_real_distribution<double> u(-1, 1);
  int object_claims = 0, light_claims = 0;
  for (int n = 0; n < 60; ++n) {
    Scene s;
    s.source = "r.json";
    s.output = {48, 36, 1};
    s.camera.position = {u(rng) * 2, 1 + u(rng), 6};
    s.camera.look_at = {u(rng), u(rng), 0};
    s.camera.fov = 30 + 20 * (u(rng) + 1);
    const int m = add_material(s, {0.8, 0.5, 0.3}, 0.2, 0.6, 0.3, 20);
    if (n % 2) add_plane(s, {0, -1.5, 0}, {0, 1, 0}, m);
    for (int k = 0; k < 6; ++k) {
      const Vec3 c(u(rng) * 8, u(rng) * 3, u(rng) * 10);
      if (k % 2) add_sphere(s, c, 0.3 + 0.5 * (u(rng) + 1), m);
      else add_box(s, c - Vec3(0.5), c + Vec3(0.5, 0.8, 0.5), m);
    }
    for (int k = 0; k < 2; ++k) {
      if ((n + k) % 3) add_point_light(s, {u(rng) * 8, u(rng) * 5, u(rng) * 10}, Color(0.6), (n + k) % 4 != 0);
      else add_directional_light(s, glm::normalize(Vec3(u(rng), u(rng), u(rng))), Color(0.5));
    }
    const FloatBuffer full = colour(s);
    for (const SceneWarning& w : warnings_of(s)) {
      Scene reduced = s;
      const std::string objects = "r.json#/objects/", lights = "r.json#/lights/";
      if (w.code == kWarningObjectUnseen) {
        reduced.objects.erase(reduced.objects.begin() + std::stoi(w.location.substr(objects.size())));
      } else if (w.code == kWarningLightAddsNothing || w.code == kWarningLightInside) {
        reduced.lights.erase(reduced.lights.begin() + std::stoi(w.location.substr(lights.size())));
      } else {
        continue;
      }
      ++(w.code == kWarningObjectUnseen ? object_claims : light_claims);
      EXPECT_EQ(colour(reduced), full) << "scene " << n << ": " << w.format();
    }
  }
  // The test exercises the claims (128 objects and 18 lights with this seed).
  EXPECT_GT(object_claims, 50);
  EXPECT_GT(light_claims, 5);
}

// The bundled scenes: none has a likely mistake, except scene 10, whose first light is below
// the floor on purpose (it tests that such a light adds nothing).
TEST(SceneWarnings, BundledScenes) {
  int scenes = 0;
  for (const char* folder : {PHONG_SCENES_DIR, PHONG_SCENES_DIR "/validation"}) {
    for (const auto& entry : std::filesystem::directory_iterator(folder)) {
      if (entry.path().extension() != ".json" || entry.path().filename() == "phong-scene.schema.json") continue;
      const LoadResult loaded = load_scene_file(entry.path());
      ASSERT_TRUE(loaded.ok()) << format(loaded.errors);
      ++scenes;
      std::vector<std::string> found;
      for (const SceneWarning& w : scene_warnings(loaded.scene, loaded.scene.output))
        found.push_back(w.code + " " + w.location.substr(w.location.find('#')));
      std::vector<std::string> expected;
      if (entry.path().filename() == "10-light-behind-surface.json")
        expected = {std::string(kWarningLightAddsNothing) + " #/lights/0"};
      EXPECT_EQ(found, expected) << entry.path();
    }
  }
  EXPECT_GE(scenes, 33);
}

}  // namespace
}  // namespace phong
