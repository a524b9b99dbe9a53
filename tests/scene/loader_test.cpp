// The scene loader on valid documents: the example of the format reference lands in Scene as
// written, defaults are scene.h's, directions are normalised, transforms compose in document
// order; and the forms of the diagnostics that the invalid-scene catalogue cannot show (syntax
// error positions, the error cap, sorting, pointer escaping).
#include "scene/loader.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <glm/geometric.hpp>
#include <set>
#include <stdexcept>
#include <string>
#include <variant>

namespace phong {
namespace {

// Exact geometry in double: values that are computed with at most a few roundings.
constexpr double tight = 1e-12;

const std::filesystem::path test_dir = PHONG_SCENE_TEST_DIR;

Vec3 apply(const Mat4& m, const Vec3& p) {
  const glm::dvec4 q = m * glm::dvec4(p, 1.0);
  return Vec3(q);
}

void expect_near(const Vec3& actual, const Vec3& expected, double tolerance = tight) {
  EXPECT_NEAR(actual.x, expected.x, tolerance) << "x";
  EXPECT_NEAR(actual.y, expected.y, tolerance) << "y";
  EXPECT_NEAR(actual.z, expected.z, tolerance) << "z";
}

LoadResult load(const std::string& body, const std::filesystem::path& path = "test.json") {
  return load_scene_text("{\"format\": \"phong-scene\", \"version\": 1" + body + "}", path);
}

std::string errors_of(const std::string& body) {
  return format(load(body).errors);
}

const Mat4 identity{1.0};

// The shape of object i, which must be a Kind (the test stops where it is not).
template <class Kind>
const Kind& shape(const Scene& scene, std::size_t i) {
  if (i >= scene.objects.size()) throw std::out_of_range("no object " + std::to_string(i));
  const Kind* kind = std::get_if<Kind>(&scene.objects[i].shape);
  if (kind == nullptr)
    throw std::runtime_error("object " + std::to_string(i) + " is a " + kind_name(scene.objects[i].shape) +
                             ", not a " + Kind::kName);
  return *kind;
}

class ExampleScene : public testing::Test {
 protected:
  void SetUp() override {
    result = load_scene_file(test_dir / "data" / "example.json");
    ASSERT_TRUE(result.ok()) << format(result.errors);
  }
  LoadResult result;
  const Scene& scene() const { return result.scene; }
};

TEST_F(ExampleScene, SourceIsThePathGiven) {
  EXPECT_EQ(scene().source, test_dir / "data" / "example.json");
}

TEST_F(ExampleScene, OutputCameraAndAmbientAreAsWritten) {
  EXPECT_EQ(scene().output.width, 640);
  EXPECT_EQ(scene().output.height, 480);
  EXPECT_EQ(scene().output.samples, 1);
  EXPECT_EQ(scene().camera.type, CameraType::perspective);
  EXPECT_EQ(scene().camera.position, Vec3(0, 1, 6));
  EXPECT_EQ(scene().camera.look_at, Vec3(0, 0, 0));
  EXPECT_EQ(scene().camera.up, Vec3(0, 1, 0));
  EXPECT_EQ(scene().camera.fov, 45.0);
  EXPECT_EQ(scene().ambient, Color(1, 1, 1));
  EXPECT_EQ(scene().background, Color(0, 0, 0));  // not given: scene.h's default
}

TEST_F(ExampleScene, EveryObjectUsesTheOneNamedMaterial) {
  ASSERT_EQ(scene().materials.size(), 1u);
  const Material& red = scene().materials[0];
  EXPECT_EQ(red.name, "red");
  EXPECT_EQ(red.color, Color(1, 0.2, 0.2));
  EXPECT_EQ(red.ka, 0.1);
  EXPECT_EQ(red.kd, 0.7);
  EXPECT_EQ(red.ks, 0.5);
  EXPECT_EQ(red.n, 40.0);
  ASSERT_EQ(scene().objects.size(), 6u);
  for (const Object& o : scene().objects) EXPECT_EQ(o.material, 0) << kind_name(o.shape);
}

TEST_F(ExampleScene, LightsAreAsWrittenWithTheDirectionNormalised) {
  ASSERT_EQ(scene().lights.size(), 2u);
  const Light& point = scene().lights[0];
  EXPECT_EQ(point.type, LightType::point);
  EXPECT_EQ(point.position, Vec3(5, 5, 5));
  EXPECT_EQ(point.intensity, Color(1, 1, 1));
  ASSERT_TRUE(std::holds_alternative<Windowed>(point.attenuation));
  EXPECT_EQ(std::get<Windowed>(point.attenuation).radius, 20.0);
  EXPECT_EQ(std::get<Windowed>(point.attenuation).exponent, 2.0);
  EXPECT_TRUE(point.shadows);

  const Light& sun = scene().lights[1];
  EXPECT_EQ(sun.type, LightType::directional);
  // [-1, -1, -1] / |[-1, -1, -1]| = -[1, 1, 1] / sqrt(3)
  const double c = 1 / std::sqrt(3.0);
  expect_near(sun.direction, Vec3(-c, -c, -c));
  EXPECT_EQ(sun.intensity, Color(0.3, 0.3, 0.3));
  EXPECT_TRUE(sun.shadows);  // default
  EXPECT_TRUE(std::holds_alternative<NoAttenuation>(sun.attenuation));
}

TEST_F(ExampleScene, ObjectsFollowDocumentOrder) {
  // The example's "objects" array, in order: its index is the object id.
  const std::string kinds[] = {"sphere", "plane", "box", "triangle", "mesh", "mesh"};
  ASSERT_EQ(scene().objects.size(), 6u);
  for (std::size_t i = 0; i < 6; ++i) {
    const Object& object = scene().objects[i];
    EXPECT_EQ(kind_name(object.shape), kinds[i]) << "object " << i;
    EXPECT_EQ(object.name, "");
  }
}

TEST_F(ExampleScene, PrimitivesHaveTheirValues) {
  const Sphere& sphere = shape<Sphere>(scene(), 0);
  EXPECT_EQ(sphere.center, Vec3(0, 0, 0));
  EXPECT_EQ(sphere.radius, 1.0);
  EXPECT_EQ(scene().objects[0].transform, identity);
  const Plane& plane = shape<Plane>(scene(), 1);
  EXPECT_EQ(plane.point, Vec3(0, -1, 0));
  EXPECT_EQ(plane.normal, Vec3(0, 1, 0));
  const Box& box = shape<Box>(scene(), 2);
  EXPECT_EQ(box.min, Vec3(-1, -1, -1));
  EXPECT_EQ(box.max, Vec3(1, 1, 1));
  const Triangle& triangle = shape<Triangle>(scene(), 3);
  EXPECT_EQ(triangle.vertices[0], Vec3(0, 0, 0));
  EXPECT_EQ(triangle.vertices[1], Vec3(1, 0, 0));
  EXPECT_EQ(triangle.vertices[2], Vec3(0, 1, 0));
}

TEST_F(ExampleScene, BoxTransformAppliesTranslateThenRotateThenScale) {
  const Mat4& m = scene().objects[2].transform;  // the box
  // Origin: translate [2,0,0] → (2,0,0); rotate 30° about +y, (x,y,z) → (x·c + z·s, y,
  // −x·s + z·c) with c = cos 30° = √3/2, s = 1/2 → (√3, 0, −1); scale [1,2,1] → (√3, 0, −1).
  const double r3 = std::sqrt(3.0);
  expect_near(apply(m, Vec3(0, 0, 0)), Vec3(r3, 0, -1));
  // (0,1,0) → (2,1,0) → (√3, 1, −1) → (√3, 2, −1): only the scale touches y.
  expect_near(apply(m, Vec3(0, 1, 0)), Vec3(r3, 2, -1));
  // (0,0,1) → (2,0,1) → (√3 + 1/2, 0, −1 + √3/2) → unchanged by the scale.
  expect_near(apply(m, Vec3(0, 0, 1)), Vec3(r3 + 0.5, 0, -1 + r3 / 2));
}

TEST_F(ExampleScene, MeshFileIsTriangulatedWithUnitNormals) {
  const Mesh& bunny = shape<Mesh>(scene(), 4);
  // data/models/bunny.obj: a square pyramid; the base quad → 2 triangles, plus 4 sides.
  EXPECT_EQ(bunny.indices.size(), 6u);
  // Unified (v, vn) pairs: the 4 base corners with vn 1, and 5 corners with vn 2.
  EXPECT_EQ(bunny.positions.size(), 9u);
  ASSERT_EQ(bunny.normals.size(), bunny.positions.size());
  for (const Vec3& n : bunny.normals) EXPECT_NEAR(glm::length(n), 1.0, tight);
  EXPECT_TRUE(bunny.file.is_absolute());
  EXPECT_EQ(bunny.file.filename(), "bunny.obj");
  EXPECT_TRUE(std::filesystem::equivalent(bunny.file, test_dir / "data" / "models" / "bunny.obj"));
}

TEST_F(ExampleScene, InlineMeshKeepsItsArrays) {
  const Mesh& m = shape<Mesh>(scene(), 5);
  ASSERT_EQ(m.positions.size(), 3u);
  EXPECT_EQ(m.positions[1], Vec3(1, 0, 0));
  ASSERT_EQ(m.indices.size(), 1u);
  EXPECT_EQ(m.indices[0], glm::ivec3(0, 1, 2));
  ASSERT_EQ(m.normals.size(), 3u);
  EXPECT_EQ(m.normals[2], Vec3(0, 0, 1));
  EXPECT_TRUE(m.file.empty());
}

TEST(Loader, OneMeshFileUsedThriceGivesEveryMeshItsGeometry) {
  // The file is read once; the last mesh takes the arrays, the others copy them, and a mesh
  // between them with inline geometry keeps its own.
  const std::string file = "{\"type\": \"mesh\", \"file\": \"models/bunny.obj\", \"material\": {}}";
  const std::string inline_mesh =
      "{\"type\": \"mesh\", \"positions\": [[0,0,0],[1,0,0],[0,1,0]], \"indices\": [[0,1,2]], \"material\": {}}";
  const LoadResult r =
      load(", \"objects\": [" + file + ", " + inline_mesh + ", " + file + ", " + file + "]", test_dir / "data" / "t.json");
  ASSERT_TRUE(r.ok()) << format(r.errors);
  ASSERT_EQ(r.scene.objects.size(), 4u);
  const Mesh& first = shape<Mesh>(r.scene, 0);
  EXPECT_EQ(first.indices.size(), 6u);  // data/models/bunny.obj, as in MeshFileIsTriangulatedWithUnitNormals
  EXPECT_EQ(first.positions.size(), 9u);
  for (std::size_t i : {2u, 3u}) {
    EXPECT_EQ(shape<Mesh>(r.scene, i).positions, first.positions) << i;
    EXPECT_EQ(shape<Mesh>(r.scene, i).normals, first.normals) << i;
    EXPECT_EQ(shape<Mesh>(r.scene, i).indices, first.indices) << i;
  }
  EXPECT_EQ(shape<Mesh>(r.scene, 1).positions.size(), 3u);
  EXPECT_TRUE(shape<Mesh>(r.scene, 1).file.empty());
}

TEST(Loader, MinimalDocumentGetsEverySceneDefault) {
  const LoadResult result = load("");
  ASSERT_TRUE(result.ok()) << format(result.errors);
  const Scene defaults;
  const Scene& s = result.scene;
  EXPECT_EQ(s.output.width, defaults.output.width);
  EXPECT_EQ(s.output.height, defaults.output.height);
  EXPECT_EQ(s.output.samples, defaults.output.samples);
  EXPECT_EQ(s.camera.type, defaults.camera.type);
  EXPECT_EQ(s.camera.position, defaults.camera.position);
  EXPECT_EQ(s.camera.look_at, defaults.camera.look_at);
  EXPECT_EQ(s.camera.up, defaults.camera.up);
  EXPECT_EQ(s.camera.fov, defaults.camera.fov);
  EXPECT_EQ(s.ambient, defaults.ambient);
  EXPECT_EQ(s.background, defaults.background);
  EXPECT_TRUE(s.materials.empty());
  EXPECT_TRUE(s.lights.empty());
  EXPECT_TRUE(s.objects.empty());
}

TEST(Loader, OmittedKeysTakeSceneDefaults) {
  const LoadResult result = load(R"(, "materials": {"m": {}},
      "lights": [{"type": "point", "position": [1, 2, 3]}],
      "objects": [{"type": "sphere", "radius": 2, "material": "m"}])");
  ASSERT_TRUE(result.ok()) << format(result.errors);
  const Material m_default;
  const Material& m = result.scene.materials[0];
  EXPECT_EQ(m.color, m_default.color);
  EXPECT_EQ(m.ka, m_default.ka);
  EXPECT_EQ(m.kd, m_default.kd);
  EXPECT_EQ(m.ks, m_default.ks);
  EXPECT_EQ(m.n, m_default.n);
  const Light& l = result.scene.lights[0];
  EXPECT_EQ(l.intensity, Color(1, 1, 1));
  EXPECT_TRUE(l.shadows);
  EXPECT_TRUE(std::holds_alternative<NoAttenuation>(l.attenuation));
  EXPECT_EQ(shape<Sphere>(result.scene, 0).center, Vec3(0, 0, 0));
}

TEST(Loader, NamedMaterialsComeFirstThenInlineOnesInObjectOrder) {
  const LoadResult result = load(R"(,
      "objects": [
        {"type": "sphere", "radius": 1, "material": {"kd": 0.25}},
        {"type": "sphere", "radius": 1, "material": "b"},
        {"type": "sphere", "radius": 1, "material": {"kd": 0.75}},
        {"type": "sphere", "radius": 1, "material": "a"}],
      "materials": {"b": {"kd": 0.1}, "a": {"kd": 0.2}})");
  ASSERT_TRUE(result.ok()) << format(result.errors);
  const auto& mats = result.scene.materials;
  ASSERT_EQ(mats.size(), 4u);
  // Document order of "materials", not alphabetical: b, a; then the inline ones.
  EXPECT_EQ(mats[0].name, "b");
  EXPECT_EQ(mats[1].name, "a");
  EXPECT_EQ(mats[2].name, "");
  EXPECT_EQ(mats[2].kd, 0.25);
  EXPECT_EQ(mats[3].name, "");
  EXPECT_EQ(mats[3].kd, 0.75);
  const auto& objects = result.scene.objects;
  EXPECT_EQ(objects[0].material, 2);
  EXPECT_EQ(objects[1].material, 0);
  EXPECT_EQ(objects[2].material, 3);
  EXPECT_EQ(objects[3].material, 1);
}

TEST(Loader, NamesAndOrthographicHeightAreRead) {
  const LoadResult result = load(R"(, "materials": {"m": {}},
      "camera": {"type": "orthographic", "height": 7},
      "objects": [{"type": "plane", "normal": [0, 0, 3], "material": "m", "name": "floor"}])");
  ASSERT_TRUE(result.ok()) << format(result.errors);
  EXPECT_EQ(result.scene.camera.type, CameraType::orthographic);
  EXPECT_EQ(result.scene.camera.height, 7.0);
  EXPECT_EQ(result.scene.objects[0].name, "floor");
  EXPECT_EQ(shape<Plane>(result.scene, 0).normal, Vec3(0, 0, 1));  // [0,0,3] / 3
}

TEST(Loader, InlineMeshNormalsAreNormalised) {
  const LoadResult result = load(R"(, "materials": {"m": {}}, "objects": [{"type": "mesh",
      "positions": [[0,0,0], [1,0,0], [0,1,0]], "indices": [[0,1,2]],
      "normals": [[0,0,2], [3,0,4], [0,-0.5,0]], "material": "m"}])");
  ASSERT_TRUE(result.ok()) << format(result.errors);
  const auto& n = shape<Mesh>(result.scene, 0).normals;
  expect_near(n[0], Vec3(0, 0, 1));
  expect_near(n[1], Vec3(0.6, 0, 0.8));  // [3,0,4] / 5
  expect_near(n[2], Vec3(0, -1, 0));
}

TEST(Loader, AttenuationModelsReadTheirParameters) {
  const LoadResult result = load(R"(, "lights": [
      {"type": "point", "position": [0,0,0], "attenuation": {"model": "inverse_square", "min_distance": 0.5}},
      {"type": "point", "position": [0,0,0], "attenuation": {"model": "pov_fade", "distance": 3, "power": 0}},
      {"type": "point", "position": [0,0,0], "attenuation": {"model": "windowed", "radius": 4}},
      {"type": "point", "position": [0,0,0], "attenuation": {}, "shadows": false}])");
  ASSERT_TRUE(result.ok()) << format(result.errors);
  const auto& l = result.scene.lights;
  ASSERT_TRUE(std::holds_alternative<InverseSquare>(l[0].attenuation));
  EXPECT_EQ(std::get<InverseSquare>(l[0].attenuation).min_distance, 0.5);
  ASSERT_TRUE(std::holds_alternative<PovFade>(l[1].attenuation));
  EXPECT_EQ(std::get<PovFade>(l[1].attenuation).distance, 3.0);
  EXPECT_EQ(std::get<PovFade>(l[1].attenuation).power, 0.0);
  ASSERT_TRUE(std::holds_alternative<Windowed>(l[2].attenuation));
  EXPECT_EQ(std::get<Windowed>(l[2].attenuation).radius, 4.0);
  EXPECT_EQ(std::get<Windowed>(l[2].attenuation).exponent, 2.0);  // default
  EXPECT_TRUE(std::holds_alternative<NoAttenuation>(l[3].attenuation));
  EXPECT_FALSE(l[3].shadows);
}

TEST(Loader, SchemaDescriptionAndIntegralFloatsAreAccepted) {
  const LoadResult result = load(R"(, "$schema": "../../scenes/phong-scene.schema.json",
      "description": "anything", "output": {"width": 320.0, "height": 2e2})");
  ASSERT_TRUE(result.ok()) << format(result.errors);
  EXPECT_EQ(result.scene.output.width, 320);
  EXPECT_EQ(result.scene.output.height, 200);
}

// Cylinder, cone and disc (data/cylinder_cone_disc.json): values as written, scene.h's defaults
// where a key is left out, the disc's normal normalised.

class NewKinds : public testing::Test {
 protected:
  void SetUp() override {
    result = load_scene_file(test_dir / "data" / "cylinder_cone_disc.json");
    ASSERT_TRUE(result.ok()) << format(result.errors);
    ASSERT_EQ(result.scene.objects.size(), 6u);
  }
  LoadResult result;
  const Scene& scene() const { return result.scene; }
};

TEST_F(NewKinds, CylindersAreAsWrittenAndClosedByDefault) {
  const Cylinder& closed = shape<Cylinder>(scene(), 0);
  EXPECT_EQ(closed.base, Vec3(1, 2, 3));
  EXPECT_EQ(closed.cap, Vec3(1, 5, 3));
  EXPECT_EQ(closed.radius, 0.5);
  EXPECT_FALSE(closed.open);  // not given: capped, as POV-Ray's cylinder without "open"
  const Cylinder& tube = shape<Cylinder>(scene(), 1);
  EXPECT_EQ(tube.base, Vec3(0, 0, 0));
  EXPECT_EQ(tube.cap, Vec3(0, 0, -2));  // the axis may point any way; it is stored as given
  EXPECT_EQ(tube.radius, 2.0);
  EXPECT_TRUE(tube.open);
  EXPECT_EQ(scene().objects[1].name, "tube");
  // translate [0, 1, 0]: the origin goes to (0, 1, 0).
  EXPECT_EQ(apply(scene().objects[1].transform, Vec3(0, 0, 0)), Vec3(0, 1, 0));
}

TEST_F(NewKinds, ConesAreAsWrittenWithEitherRadiusZero) {
  const Cone& cone = shape<Cone>(scene(), 2);
  EXPECT_EQ(cone.base, Vec3(0, 0, 0));
  EXPECT_EQ(cone.base_radius, 1.0);
  EXPECT_EQ(cone.cap, Vec3(0, 2, 0));
  EXPECT_EQ(cone.cap_radius, 0.0);  // a point at the cap
  EXPECT_FALSE(cone.open);
  const Cone& flipped = shape<Cone>(scene(), 3);
  EXPECT_EQ(flipped.base_radius, 0.0);  // a point at the base
  EXPECT_EQ(flipped.cap, Vec3(3, 0, 0));
  EXPECT_EQ(flipped.cap_radius, 0.25);
  EXPECT_TRUE(flipped.open);
}

TEST_F(NewKinds, DiscsHaveUnitNormalsAndDefaultCentreAndHole) {
  const Disc& plain = shape<Disc>(scene(), 4);
  EXPECT_EQ(plain.center, Vec3(0, 0, 0));  // not given: scene.h's default
  EXPECT_EQ(plain.normal, Vec3(0, 0, 1));  // [0, 0, 2] / 2
  EXPECT_EQ(plain.radius, 1.5);
  EXPECT_EQ(plain.hole_radius, 0.0);       // not given: no hole
  const Disc& ring = shape<Disc>(scene(), 5);
  EXPECT_EQ(ring.center, Vec3(1, 1, 1));
  expect_near(ring.normal, Vec3(0, -0.6, 0.8));  // [0, -3, 4] / 5
  EXPECT_EQ(ring.radius, 2.0);
  EXPECT_EQ(ring.hole_radius, 1.999);  // just below the radius: allowed
}

// The errors of one object of the kinds, each at its key, with what to do.
std::string object_errors(const std::string& object) {
  return errors_of(R"(, "materials": {"m": {}}, "objects": [)" + object + "]");
}

TEST(NewKindErrors, AZeroLengthAxisIsAnErrorAtTheCap) {
  EXPECT_EQ(object_errors(R"({"type": "cylinder", "base": [1, 2, 3], "cap": [1, 2, 3], "radius": 1, "material": "m"})"),
            "test.json#/objects/0/cap: error: cap equals base [1, 2, 3], so the axis is undefined; give a cap "
            "apart from the base\n");
  EXPECT_EQ(object_errors(R"({"type": "cone", "base": [0, 0, 0], "base_radius": 1, "cap": [0, 0, 0], "cap_radius": 0, "material": "m"})"),
            "test.json#/objects/0/cap: error: cap equals base [0, 0, 0], so the axis is undefined; give a cap "
            "apart from the base\n");
  // -0 equals 0: the same point.
  EXPECT_EQ(object_errors(R"({"type": "cylinder", "base": [0, 0, 0], "cap": [-0.0, 0, 0], "radius": 1, "material": "m"})"),
            "test.json#/objects/0/cap: error: cap equals base [0, 0, 0], so the axis is undefined; give a cap "
            "apart from the base\n");
}

TEST(NewKindErrors, AnAxisTooLongForADoubleIsAnError) {
  // 1e308 − (−1e308) = 2e308 > DBL_MAX ≈ 1.8e308: the axis vector itself overflows.
  EXPECT_EQ(object_errors(R"({"type": "cone", "base": [-1e308, 0, 0], "base_radius": 1, "cap": [1e308, 0, 0], "cap_radius": 1, "material": "m"})"),
            "test.json#/objects/0/cap: error: the axis from base to cap overflows (its length exceeds the "
            "largest double); bring base and cap closer\n");
  // Each coordinate 1e308 is fine, and the difference 1e308 too: no error.
  EXPECT_EQ(object_errors(R"({"type": "cylinder", "base": [0, 0, 0], "cap": [1e308, 0, 0], "radius": 1, "material": "m"})"), "");
  // The smallest axis there is (one subnormal step) still has a direction.
  EXPECT_EQ(object_errors(R"({"type": "cylinder", "base": [0, 0, 0], "cap": [0, 5e-324, 0], "radius": 1, "material": "m"})"), "");
}

TEST(NewKindErrors, RadiiOutOfRangeAreErrorsAtTheirKeys) {
  EXPECT_EQ(object_errors(R"({"type": "cylinder", "base": [0, 0, 0], "cap": [0, 1, 0], "radius": 0, "material": "m"})"),
            "test.json#/objects/0/radius: error: expected a number > 0, got 0\n");
  EXPECT_EQ(object_errors(R"({"type": "cylinder", "base": [0, 0, 0], "cap": [0, 1, 0], "radius": -1, "material": "m"})"),
            "test.json#/objects/0/radius: error: expected a number > 0, got -1\n");
  EXPECT_EQ(object_errors(R"({"type": "cone", "base": [0, 0, 0], "base_radius": -1, "cap": [0, 1, 0], "cap_radius": -2, "material": "m"})"),
            "test.json#/objects/0/base_radius: error: expected a number >= 0, got -1\n"
            "test.json#/objects/0/cap_radius: error: expected a number >= 0, got -2\n");
  EXPECT_EQ(object_errors(R"({"type": "disc", "normal": [0, 1, 0], "radius": 0, "material": "m"})"),
            "test.json#/objects/0/radius: error: expected a number > 0, got 0\n");
  EXPECT_EQ(object_errors(R"({"type": "disc", "normal": [0, 1, 0], "radius": 1, "hole_radius": -0.25, "material": "m"})"),
            "test.json#/objects/0/hole_radius: error: expected a number >= 0, got -0.25\n");
}

TEST(NewKindErrors, AConeNeedsOneRadiusAboveZero) {
  EXPECT_EQ(object_errors(R"({"type": "cone", "base": [0, 0, 0], "base_radius": 0, "cap": [0, 1, 0], "cap_radius": 0.0, "material": "m"})"),
            "test.json#/objects/0/cap_radius: error: base_radius and cap_radius are both 0, so the cone is a "
            "line and has no surface; give one of them a radius > 0\n");
  // The smallest positive radius is enough.
  EXPECT_EQ(object_errors(R"({"type": "cone", "base": [0, 0, 0], "base_radius": 5e-324, "cap": [0, 1, 0], "cap_radius": 0, "material": "m"})"), "");
}

TEST(NewKindErrors, AHoleAsLargeAsTheDiscIsAnError) {
  const std::string message =
      " is not below radius 1, so nothing of the disc is left; give a hole_radius below the radius\n";
  EXPECT_EQ(object_errors(R"({"type": "disc", "normal": [0, 1, 0], "radius": 1, "hole_radius": 1, "material": "m"})"),
            "test.json#/objects/0/hole_radius: error: hole_radius 1" + message);
  EXPECT_EQ(object_errors(R"({"type": "disc", "normal": [0, 1, 0], "radius": 1, "hole_radius": 3.5, "material": "m"})"),
            "test.json#/objects/0/hole_radius: error: hole_radius 3.5" + message);
  // With the radius itself wrong, only the radius is reported.
  EXPECT_EQ(object_errors(R"({"type": "disc", "normal": [0, 1, 0], "radius": -1, "hole_radius": 3.5, "material": "m"})"),
            "test.json#/objects/0/radius: error: expected a number > 0, got -1\n");
}

TEST(NewKindErrors, ADiscNeedsANonZeroNormal) {
  EXPECT_EQ(object_errors(R"({"type": "disc", "normal": [0, 0, 0], "radius": 1, "material": "m"})"),
            "test.json#/objects/0/normal: error: expected a non-zero vector, got [0, 0, 0]\n");
}

TEST(NewKindErrors, RequiredKeysAreRequiredAndTheOthersDefault) {
  EXPECT_EQ(object_errors(R"({"type": "cylinder", "material": "m"})"),
            "test.json#/objects/0: error: missing required key \"base\"\n"
            "test.json#/objects/0: error: missing required key \"cap\"\n"
            "test.json#/objects/0: error: missing required key \"radius\"\n");
  EXPECT_EQ(object_errors(R"({"type": "cone", "material": "m"})"),
            "test.json#/objects/0: error: missing required key \"base\"\n"
            "test.json#/objects/0: error: missing required key \"base_radius\"\n"
            "test.json#/objects/0: error: missing required key \"cap\"\n"
            "test.json#/objects/0: error: missing required key \"cap_radius\"\n");
  EXPECT_EQ(object_errors(R"({"type": "disc", "material": "m"})"),
            "test.json#/objects/0: error: missing required key \"normal\"\n"
            "test.json#/objects/0: error: missing required key \"radius\"\n");
}

TEST(NewKindErrors, KeysOfOtherKindsAndMisspeltKeysAreNamed) {
  EXPECT_EQ(object_errors(R"({"type": "disc", "normal": [0, 1, 0], "radius": 1, "open": true, "material": "m"})"),
            "test.json#/objects/0/open: error: \"open\" does not apply to a disc (a disc takes \"center\", "
            "\"normal\", \"radius\" and \"hole_radius\")\n");
  EXPECT_EQ(object_errors(R"({"type": "disc", "normal": [0, 1, 0], "radius": 1, "hole_raduis": 0.5, "material": "m"})"),
            "test.json#/objects/0: error: unknown key \"hole_raduis\" (did you mean \"hole_radius\"?)\n");
  // A misspelt required key is reported once, as unknown with its hint, not also as missing.
  EXPECT_EQ(object_errors(R"({"type": "cone", "base": [0, 0, 0], "base_radius": 1, "cap": [0, 1, 0], "cap_raduis": 0, "material": "m"})"),
            "test.json#/objects/0: error: unknown key \"cap_raduis\" (did you mean \"cap_radius\"?)\n");
  EXPECT_EQ(object_errors(R"({"type": "cylinder", "base": [0, 0, 0], "cap": [0, 1, 0], "radius": 1, "open": 1, "material": "m"})"),
            "test.json#/objects/0/open: error: expected true or false, got 1\n");
}

TEST(NewKindErrors, TheKindListInMessagesComesFromTheRows) {
  // Every kind of object_kinds(), in order, appears in the messages for a non-object and an
  // unknown type.
  std::string kinds_or;  // "a sphere, plane, …, cone or disc"
  std::string quoted_or;
  const std::vector<FormatVariant> kinds = object_kinds();
  for (std::size_t i = 0; i < kinds.size(); ++i) {
    const std::string join = i == 0 ? "" : i + 1 == kinds.size() ? " or " : ", ";
    kinds_or += join + kinds[i].name;
    quoted_or += join + "\"" + kinds[i].name + "\"";
  }
  EXPECT_EQ(object_errors("42"),
            "test.json#/objects/0: error: expected an object (a " + kinds_or + "), got 42\n");
  EXPECT_EQ(object_errors(R"({"type": "torus", "material": "m"})"),
            "test.json#/objects/0/type: error: unknown object type \"torus\" (expected " + quoted_or + ")\n");
  EXPECT_EQ(object_errors(R"({"type": "cilinder", "material": "m"})"),
            "test.json#/objects/0/type: error: unknown object type \"cilinder\" (did you mean \"cylinder\"?)\n");
}

// Transforms: the first step is applied first, M = step_k · … · step_1.

Mat4 transform_of(const std::string& steps) {
  const LoadResult result = load(R"(, "materials": {"m": {}}, "objects": [{"type": "sphere",
      "radius": 1, "material": "m", "transform": )" +
                                 steps + "}]");
  EXPECT_TRUE(result.ok()) << format(result.errors);
  return result.ok() ? result.scene.objects[0].transform : Mat4{0.0};
}

TEST(Transform, TranslateThenRotateMovesTheTranslatedPoint) {
  // Origin → translate [1,0,0] → (1,0,0) → rotate +90° about +z (x axis to y axis) → (0,1,0).
  // Multiples of 90° are exact, so the comparison is exact.
  const Mat4 m =
      transform_of(R"([{"translate": [1,0,0]}, {"rotate": {"axis": [0,0,1], "degrees": 90}}])");
  EXPECT_EQ(apply(m, Vec3(0, 0, 0)), Vec3(0, 1, 0));
  // (0,1,0) → (1,1,0) → (−1,1,0).
  EXPECT_EQ(apply(m, Vec3(0, 1, 0)), Vec3(-1, 1, 0));
}

TEST(Transform, RotateThenTranslateDiffersFromTheOtherOrder) {
  // Origin → rotate (stays at the origin) → translate → (1,0,0).
  const Mat4 m =
      transform_of(R"([{"rotate": {"axis": [0,0,1], "degrees": 90}}, {"translate": [1,0,0]}])");
  EXPECT_EQ(apply(m, Vec3(0, 0, 0)), Vec3(1, 0, 0));
  // (1,0,0) → (0,1,0) → (1,1,0).
  EXPECT_EQ(apply(m, Vec3(1, 0, 0)), Vec3(1, 1, 0));
}

TEST(Transform, RotationIsRightHandedAboutAnyAxis) {
  // Counter-clockwise seen from the tip of +y: +z goes to +x, +x to −z.
  const Mat4 y90 = transform_of(R"([{"rotate": {"axis": [0,5,0], "degrees": 90}}])");
  EXPECT_EQ(apply(y90, Vec3(0, 0, 1)), Vec3(1, 0, 0));
  EXPECT_EQ(apply(y90, Vec3(1, 0, 0)), Vec3(0, 0, -1));
  // 120° about [1,1,1] cycles the axes x → y → z → x (a rotation by a third of a turn about the
  // diagonal permutes the coordinate axes).
  const Mat4 diag = transform_of(R"([{"rotate": {"axis": [1,1,1], "degrees": 120}}])");
  expect_near(apply(diag, Vec3(1, 0, 0)), Vec3(0, 1, 0));
  expect_near(apply(diag, Vec3(0, 1, 0)), Vec3(0, 0, 1));
  // −90° about +x: +y goes to −z.
  const Mat4 xm90 = transform_of(R"([{"rotate": {"axis": [1,0,0], "degrees": -90}}])");
  EXPECT_EQ(apply(xm90, Vec3(0, 1, 0)), Vec3(0, 0, -1));
}

TEST(Transform, UniformAndPerAxisScale) {
  const Mat4 m = transform_of(R"([{"scale": 2}, {"scale": [1, -3, 0.5]}])");
  // (1,1,1) → (2,2,2) → (2,−6,1).
  EXPECT_EQ(apply(m, Vec3(1, 1, 1)), Vec3(2, -6, 1));
}

TEST(Transform, MatrixRowsAreOutputCoordinates) {
  // Row i gives output coordinate i: x' = y + 5, y' = x + 6, z' = 2z + 7.
  const Mat4 m = transform_of(R"([{"matrix": [[0,1,0,5], [1,0,0,6], [0,0,2,7], [0,0,0,1]]}])");
  EXPECT_EQ(apply(m, Vec3(0, 0, 0)), Vec3(5, 6, 7));
  EXPECT_EQ(apply(m, Vec3(1, 2, 3)), Vec3(7, 7, 13));
}

TEST(Transform, EmptyListIsTheIdentity) {
  EXPECT_EQ(transform_of("[]"), identity);
}

// Every kind under one transform, as the repro that found the limits rendered them: each of
// the kinds that phong inverts vanished (or went NaN) beyond 5.6e102 or below 2.8e-103 (the
// cube roots of the largest and smallest normal double; scene/loader.h, kMaxScale).
const char* const kEveryKind[] = {
    R"("type": "sphere", "radius": 1)",
    R"("type": "cylinder", "base": [0, -1, 0], "cap": [0, 1, 0], "radius": 1)",
    R"("type": "cone", "base": [0, -1, 0], "base_radius": 1, "cap": [0, 1, 0], "cap_radius": 0.5)",
    R"("type": "disc", "normal": [0, 0, 1], "radius": 1, "hole_radius": 0.5)",
    R"("type": "box", "min": [-1, -1, -1], "max": [1, 1, 1])",
    R"("type": "plane", "normal": [0, 1, 0])",
    R"("type": "triangle", "vertices": [[-1, -1, 0], [1, -1, 0], [0, 1, 0]])",
    R"("type": "mesh", "positions": [[-1, -1, 0], [1, -1, 0], [0, 1, 0]], "indices": [[0, 1, 2]])",
};

std::string errors_under(const std::string& kind, const std::string& steps) {
  return object_errors("{" + kind + R"(, "material": "m", "transform": )" + steps + "}");
}

TEST(Transform, AScaleTheInverseCannotHoldIsAnErrorAtTheTransformForEveryKind) {
  const std::string why = ": phong inverts a transform, dividing by the product of its three scale factors, so each "
                          "must be at ";
  const std::string too_much = " (a product of three overflows a double beyond 5.6e+102 each); scale the scene down\n";
  const std::string too_little =
      " (a product of three underflows a double below 2.8e-103 each); scale the scene up, or flatten the object less\n";
  const std::string at = "test.json#/objects/0/transform: error: the composite transform scales the ";
  for (const char* kind : kEveryKind) {
    // Each scale alone is a valid step; it is the composite the renderer inverts.
    EXPECT_EQ(errors_under(kind, R"([{"scale": 1e200}])"),
              at + "x axis by 1e+200, too much" + why + "most 1e+100" + too_much)
        << kind;
    EXPECT_EQ(errors_under(kind, R"([{"scale": 1e155}])"),
              at + "x axis by 1e+155, too much" + why + "most 1e+100" + too_much)
        << kind;
    EXPECT_EQ(errors_under(kind, R"([{"scale": [1, 1e101, 1]}])"),
              at + "y axis by 1e+101, too much" + why + "most 1e+100" + too_much)
        << kind;
    EXPECT_EQ(errors_under(kind, R"([{"scale": 1e-200}])"),
              at + "x axis by 1e-200, too little" + why + "least 1e-100" + too_little)
        << kind;
    EXPECT_EQ(errors_under(kind, R"([{"scale": [1, 1, 1e-155]}])"),
              at + "z axis by 1e-155, too little" + why + "least 1e-100" + too_little)
        << kind;
    // Two steps within the limits whose composite is not: 1e80 · 1e40 = 1e120.
    EXPECT_EQ(errors_under(kind, R"([{"scale": [1, 1, 1e80]}, {"scale": [1, 1, 1e40]}])"),
              at + "z axis by 1e+120, too much" + why + "most 1e+100" + too_much)
        << kind;
  }
  // A flattening after a rotation leaves every column long (each object axis keeps a length of
  // about 0.7 or 1) but squeezes the world's x axis: the inverse's column, not A's, says so.
  const std::string rotated =
      errors_under(kEveryKind[0], R"([{"rotate": {"axis": [0, 0, 1], "degrees": 45}}, {"scale": [1e-200, 1, 1]}])");
  EXPECT_EQ(rotated.rfind(at + "x axis by ", 0), 0u) << rotated;
  EXPECT_NE(rotated.find("e-200, too little"), std::string::npos) << rotated;
  // A matrix step's own composite, the same rule.
  EXPECT_EQ(errors_under(kEveryKind[4],
                         R"([{"matrix": [[1e150, 0, 0, 0], [0, 1e-150, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]}])"),
            at + "x axis by 1e+150, too much" + why + "most 1e+100" + too_much);
}

// What stays: every factor from 1e-100 to 1e100, however composed, rotated or mixed, loads for
// every kind (the scene scaled as a whole by either rendered as at scale 1).
TEST(Transform, ScalesFromOneE100DownToOneEMinus100Load) {
  for (const char* kind : kEveryKind) {
    for (const char* steps : {
             R"([{"scale": 1e100}])",
             R"([{"scale": 1e-100}])",
             R"([{"scale": [1e100, 1, 1e-100]}])",
             R"([{"scale": 1e50}, {"scale": 1e50}])",
             // A rotation's unit axes come out a few ULP long: 1e100 after one still loads.
             R"([{"rotate": {"axis": [1, 2, 3], "degrees": 30}}, {"scale": 1e100}])",
             R"([{"scale": 1e-100}, {"rotate": {"axis": [1, 2, 3], "degrees": 30}}])",
             R"([{"matrix": [[1e100, 0, 0, 5], [0, 1e100, 0, 0], [0, 0, 1e100, 0], [0, 0, 0, 1]]}])",
         })
      EXPECT_EQ(errors_under(kind, steps), "") << kind << " under " << steps;
  }
}

// A radius is held to kMaxRadius as its transform scales it, where the radius and the scale are
// each within their own limits: radius 1e100 under {"scale": 1e60} is 1e160 in the world,
// where a sphere vanished. 1e100 · 1e50 rounds to 1.0000000000000002e150, still in.
TEST(Transform, ARadiusIsHeldToItsLimitAsItsTransformScalesIt) {
  const std::string message = ", too large: phong squares a radius, and the distances of its size, so it must be at "
                              "most 1e+150 as placed (a square overflows a double beyond 1.3e+154); scale the scene down\n";
  EXPECT_EQ(errors_under(R"("type": "sphere", "radius": 1e100)", R"([{"scale": 1e60}])"),
            "test.json#/objects/0/radius: error: radius 1e+100 is 1e+160 under its transform (which scales the x axis "
            "by 1e+60)" + message);
  EXPECT_EQ(errors_under(R"("type": "cylinder", "base": [0, 0, 0], "cap": [0, 1, 0], "radius": 1e100)",
                         R"([{"scale": [1, 1, 1e60]}])"),
            "test.json#/objects/0/radius: error: radius 1e+100 is 1e+160 under its transform (which scales the z axis "
            "by 1e+60)" + message);
  // Each of a cone's radii: 1e149 · 20 is over, 1e140 · 20 is not.
  EXPECT_EQ(errors_under(
                R"("type": "cone", "base": [0, 0, 0], "base_radius": 1e140, "cap": [0, 1, 0], "cap_radius": 1e149)",
                R"([{"scale": 20}])"),
            "test.json#/objects/0/cap_radius: error: radius 1e+149 is 2e+150 under its transform (which scales the x "
            "axis by 20)" + message);
  EXPECT_EQ(errors_under(R"("type": "disc", "normal": [0, 1, 0], "radius": 1e100)", R"([{"scale": 1e60}])"),
            "test.json#/objects/0/radius: error: radius 1e+100 is 1e+160 under its transform (which scales the x axis "
            "by 1e+60)" + message);
  EXPECT_EQ(errors_under(R"("type": "sphere", "radius": 1e100)", R"([{"scale": 1e50}])"), "");
  EXPECT_EQ(errors_under(R"("type": "sphere", "radius": 1e150)", R"([{"scale": 1e-100}])"), "");
  // A transform refused itself leaves the radius unjudged: one error, the transform's.
  const std::string refused = errors_under(R"("type": "sphere", "radius": 1e100)", R"([{"scale": 1e200}])");
  EXPECT_EQ(refused.rfind("test.json#/objects/0/transform: error: the composite transform scales the x axis by 1e+200",
                          0),
            0u)
      << refused;
  EXPECT_EQ(std::count(refused.begin(), refused.end(), '\n'), 1) << refused;
}

// Diagnostics.

// A scene's own size may exceed the pixel limit: a command may render it at another (--size,
// --width, --height). The limit holds the size rendered, located at the scene's "output" for
// its own size and at the scene file, naming the options, for theirs.
TEST(Loader, ThePixelLimitHoldsTheSizeRenderedNotTheScenesOwn) {
  const LoadResult r = load(R"(, "output": {"width": 16384, "height": 8192})", "big.json");
  ASSERT_TRUE(r.ok()) << format(r.errors);
  EXPECT_EQ(r.scene.output.width, 16384);
  const std::string too_large =
      "image of 16384×8192 pixels is too large (limit 67108864 pixels; its colour layer alone would need 1536 MiB)";
  EXPECT_EQ(format(image_size_problem(r.scene.source, r.scene.output, "")), "big.json#/output: error: " + too_large + "\n");
  EXPECT_EQ(format(image_size_problem(r.scene.source, r.scene.output, "--width 16384")),
            "big.json: error: --width 16384: " + too_large + "\n");
  EXPECT_TRUE(image_size_problem(r.scene.source, Output{.width = 640, .height = 480}, "--size 640x480").empty());
  EXPECT_TRUE(image_size_problem(r.scene.source, Output{.width = 8192, .height = 8192}, "").empty()) << "2^26 pixels";
  // Each side is still the format's: 1 … 16384.
  EXPECT_NE(errors_of(R"(, "output": {"width": 16385})").find("#/output/width: error: expected an integer in [1, 16384]"),
            std::string::npos);
}

TEST(Loader, SyntaxErrorNamesLineAndColumn) {
  // Line 3 is `  "output": }`: the '}' is its 13th character.
  const std::string text = "{\n  \"format\": \"phong-scene\",\n  \"output\": }\n";
  EXPECT_EQ(format(load_scene_text(text, "s.json").errors),
            "s.json:3:13: error: syntax error: unexpected '}'; expected a value\n");
}

TEST(Loader, ColumnsCountCharactersNotBytes) {
  // "é" is two bytes in UTF-8 but one column: the second "}" is the 10th character of line 1.
  EXPECT_EQ(format(load_scene_text("{\"é\": 1 }}", "s.json").errors),
            "s.json:1:10: error: syntax error: unexpected '}'; expected the end of the document\n");
}

TEST(Loader, NumberOverflowIsASyntaxErrorAtTheNumber) {
  const std::string text = "{\n  \"ambient\": [1, 1e999, 1]\n}";
  EXPECT_EQ(format(load_scene_text(text, "s.json").errors),
            "s.json:2:18: error: number 1e999 is out of range (its magnitude exceeds the largest "
            "double, about 1.8e308)\n");
}

TEST(Loader, DuplicateKeyIsReported) {
  EXPECT_EQ(errors_of(R"(, "materials": {"red": {"kd": 0.5, "kd": 0.6}})"),
            "test.json#/materials/red: error: duplicate key \"kd\"\n");
}

// Duplicates among an object's first members (searched in place) and past its first 16 (found
// through a map of its keys, json_reader.cpp) are both reported, in document order, and a key
// seen once is never taken for a duplicate: 40 materials with "m2" repeated at member 9 and
// "m3" at member 31.
TEST(Loader, DuplicateKeysOfABigObjectAreReportedInDocumentOrder) {
  std::string materials;
  const auto add = [&](int m) {
    materials += (materials.empty() ? "" : ", ") + ("\"m" + std::to_string(m)) + "\": {\"kd\": 0.5}";
  };
  for (int m = 0; m <= 8; ++m) add(m);
  add(2);
  for (int m = 9; m <= 29; ++m) add(m);
  add(3);
  for (int m = 30; m <= 39; ++m) add(m);
  EXPECT_EQ(errors_of(", \"materials\": {" + materials + "}"),
            "test.json#/materials: error: duplicate key \"m2\"\n"
            "test.json#/materials: error: duplicate key \"m3\"\n");
}

TEST(Loader, UnknownKeyGetsAHintOnlyWhenOneIsClose) {
  EXPECT_EQ(errors_of(R"(, "materials": {"m": {"shinyness": 5, "kdd": 1}})"),
            "test.json#/materials/m: error: unknown key \"shinyness\"\n"
            "test.json#/materials/m: error: unknown key \"kdd\" (did you mean \"kd\"?)\n");
}

TEST(Loader, PointerTokensAreEscaped) {
  // RFC 6901: "~" → "~0", "/" → "~1"; then RFC 3986 percent-encoding for the URI fragment.
  EXPECT_EQ(errors_of(R"(, "materials": {"a/b~c d": {"ka": -1}})"),
            "test.json#/materials/a~1b~0c%20d/ka: error: expected a number >= 0, got -1\n");
}

TEST(Loader, ErrorsAreInDocumentOrderNotCheckOrder) {
  // The sphere's radius (checked late) comes before its material in the document.
  EXPECT_EQ(errors_of(R"(, "objects": [{"type": "sphere", "radius": -2, "center": "c",
      "material": "nope"}], "ambient": [-1, 0, 0])"),
            "test.json#/objects/0/radius: error: expected a number > 0, got -2\n"
            "test.json#/objects/0/center: error: expected an array of 3 numbers, got the string \"c\"\n"
            "test.json#/objects/0/material: error: unknown material \"nope\" (\"materials\" "
            "defines none)\n"
            "test.json#/ambient/0: error: expected a number >= 0, got -1\n");
}

// A string where another type is expected is quoted, so the author sees which; a number or a
// boolean in quotes says how to write it; a long one is cut at a character's start.
TEST(Loader, AStringOfTheWrongTypeIsQuotedWithTheFix) {
  const std::string long_text(30, 'a');  // then 'é's (2 bytes each) across the 40-byte cut
  EXPECT_EQ(errors_of(R"(, "materials": {"m": {"color": [1, 1, 1]}}, "objects": [{"type": "cylinder",
      "radius": "1.5", "open": "true", "base": [0, 0, 0], "cap": ")" + long_text + R"(ééééééééé", "material": "m"}])"),
            "test.json#/objects/0/radius: error: expected a number > 0, got the string \"1.5\" (a number in "
            "quotes: write 1.5 without them)\n"
            "test.json#/objects/0/open: error: expected true or false, got the string \"true\" (write true without "
            "quotes)\n"
            "test.json#/objects/0/cap: error: expected an array of 3 numbers, got the string \"" + long_text +
                "ééééé…\"\n");
}

TEST(Loader, ErrorsStopAfterTwentyWithOneLine) {
  std::string objects;
  for (int i = 0; i < 25; ++i)
    objects += std::string(i ? "," : "") + R"({"type": "sphere", "radius": 0, "material": {}})";
  const LoadResult result = load(", \"objects\": [" + objects + "]");
  ASSERT_EQ(result.errors.size(), 21u);
  EXPECT_EQ(result.errors[0].format(),
            "test.json#/objects/0/radius: error: expected a number > 0, got 0");
  EXPECT_EQ(result.errors[19].format(),
            "test.json#/objects/19/radius: error: expected a number > 0, got 0");
  EXPECT_EQ(result.errors[20].format(), "test.json: error: too many errors; stopping");
}

TEST(Loader, MissingFileSaysWhy) {
  EXPECT_EQ(format(load_scene_file("no/such/scene.json").errors),
            "no/such/scene.json: error: cannot read file: No such file or directory\n");
}

TEST(Loader, DirectoryIsNotAScene) {
  EXPECT_EQ(format(load_scene_file(test_dir).errors),
            test_dir.string() + ": error: cannot read file: Is a directory\n");
}

TEST(Loader, MeshPathsAreRelativeToTheSceneFile) {
  // The text claims to be data/inner/s.json, so "../models/bunny.obj" is data/models/bunny.obj.
  const LoadResult result = load(R"(, "materials": {"m": {}},
      "objects": [{"type": "mesh", "file": "../models/bunny.obj", "material": "m"},
                  {"type": "mesh", "file": "../models/bunny.obj", "material": "m"}])",
                                 test_dir / "data" / "inner" / "s.json");
  ASSERT_TRUE(result.ok()) << format(result.errors);
  ASSERT_EQ(result.scene.objects.size(), 2u);
  EXPECT_EQ(shape<Mesh>(result.scene, 0).indices.size(), 6u);
  EXPECT_EQ(shape<Mesh>(result.scene, 1).positions, shape<Mesh>(result.scene, 0).positions);  // loaded once
}

// The bundled scenes (the tutorial steps, the showcase and the validation suite): the folder
// must hold at least these, so the test cannot pass on an empty or misplaced folder. Scenes
// added later are loaded too without being listed here.
const char* const kBundledScenes[] = {
    "01-ambient.json",
    "02-diffuse.json",
    "03-ambient-diffuse.json",
    "04-specular.json",
    "05-all-terms.json",
    "06-attenuation-inverse-square.json",
    "06-attenuation-none.json",
    "06-attenuation-pov-fade.json",
    "06-attenuation-windowed.json",
    "07-several-lights.json",
    "08-cylinder-cone-disc.json",
    "showcase.json",
    "validation/01-sphere-plane.json",
    "validation/02-boxes-transforms.json",
    "validation/03-meshes.json",
    "validation/04-attenuation.json",
    "validation/05-shadows-mixed.json",
    "validation/06-directional.json",
    "validation/07-antialias-3x3.json",
    "validation/08-antialias-2x2.json",
    "validation/09-orthographic.json",
    "validation/10-light-behind-surface.json",
    "validation/11-normal-away-from-camera.json",
    "validation/12-highlight-at-terminator.json",
    "validation/13-scale-tiny.json",
    "validation/14-scale-huge.json",
    "validation/15-smooth-mesh-nonuniform-scale.json",
    "validation/16-wuson-real-model.json",
    "validation/17-spider-nonuniform-scale.json",
    "validation/18-bunny-terminator.json",
};

TEST(BundledScenes, EveryOneLoadsWithoutErrors) {
  const std::filesystem::path scenes = PHONG_SCENES_DIR;
  ASSERT_TRUE(std::filesystem::is_directory(scenes)) << scenes << " is not a folder";
  std::set<std::string> loaded;  // relative to scenes/, with '/' separators
  for (const auto& entry : std::filesystem::recursive_directory_iterator(scenes)) {
    const std::string name = entry.path().filename().string();
    if (!entry.is_regular_file() || entry.path().extension() != ".json" ||
        name.ends_with(".schema.json"))
      continue;
    const LoadResult result = load_scene_file(entry.path());
    EXPECT_TRUE(result.ok()) << format(result.errors);
    loaded.insert(entry.path().lexically_relative(scenes).generic_string());
  }
  for (const char* expected : kBundledScenes)
    EXPECT_TRUE(loaded.contains(expected)) << "scenes/" << expected << " is missing (or was not loaded)";
}

}  // namespace
}  // namespace phong
