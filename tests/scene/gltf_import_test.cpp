// `phong import` (scene/gltf_import.h): a glTF scene written here (a quad under a TRS node with
// a matrix parent, a two-material mesh, two perspective cameras and an orthographic one, a
// directional and a point light) imports to the values derived beside each assertion; its
// render lands the quad where the perspective camera puts it and has the closed-form Phong
// value under the orthographic one. Also: mesh and primitive picking in the loader, the package's
// glTF samples (cameras, binary, embedded buffers) import and render, and broken or
// unimportable files are errors at the file or the element.
#include "scene/gltf_import.h"

#include "mesh_test_files.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <variant>
#include <vector>

#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

#include "renderer/render.h"
#include "scene/loader.h"
#include "scene/mesh_file.h"

namespace phong {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

constexpr double kPi = 3.14159265358979323846;
const fs::path kModels = test::kAssimpModels / "glTF2";

using test::base64;

template <class T>
std::string bytes_of(std::initializer_list<T> values) {
  std::string b;
  for (T v : values) {
    char c[sizeof v];
    std::memcpy(c, &v, sizeof v);  // little-endian, as glTF is (x86, ARM)
    b.append(c, sizeof v);
  }
  return b;
}

// The buffer of the test scene: a unit quad in z = 0 facing +z (4 positions, 4 normals, 6
// indices: two triangles), as accessors 0 (POSITION), 1 (NORMAL), 2 (indices) and 3 (the first
// triangle's indices).
Json quad_buffer_parts() {
  const std::string positions = bytes_of<float>({-0.5f, -0.5f, 0, 0.5f, -0.5f, 0, 0.5f, 0.5f, 0, -0.5f, 0.5f, 0});
  const std::string normals = bytes_of<float>({0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1});
  const std::string indices = bytes_of<std::uint16_t>({0, 1, 2, 0, 2, 3});
  const std::string buffer = positions + normals + indices;
  Json g;
  g["buffers"] = {{{"byteLength", buffer.size()}, {"uri", "data:application/octet-stream;base64," + base64(buffer)}}};
  g["bufferViews"] = {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", 48}},
                      {{"buffer", 0}, {"byteOffset", 48}, {"byteLength", 48}},
                      {{"buffer", 0}, {"byteOffset", 96}, {"byteLength", 12}}};
  g["accessors"] = {
      {{"bufferView", 0}, {"componentType", 5126}, {"count", 4}, {"type", "VEC3"}, {"min", {-0.5, -0.5, 0}}, {"max", {0.5, 0.5, 0}}},
      {{"bufferView", 1}, {"componentType", 5126}, {"count", 4}, {"type", "VEC3"}},
      {{"bufferView", 2}, {"componentType", 5123}, {"count", 6}, {"type", "SCALAR"}},
      {{"bufferView", 2}, {"componentType", 5123}, {"count", 3}, {"type", "SCALAR"}}};
  return g;
}

const double kSin15 = std::sin(15 * kPi / 180), kCos15 = std::cos(15 * kPi / 180);
const double kHalf = std::sqrt(0.5);  // sin 45° = cos 45°
const double kYfov = 2 * std::atan(0.5);  // tan(yfov/2) = 1/2

// The test scene. World placement, derived:
// * node 1 "quad" = parent matrix (translate z −1, column-major) · T(0.25, 0, −1) · R(90° about z)
//   · S(4, 2, 1): the unit quad becomes x ∈ [−0.75, 1.25], y ∈ [−2, 2] at z = −2 (S first: 4 × 2
//   wide; R turns x into y: 2 × 4; T and the parent move it). Were S and R swapped it would be
//   4 wide; were the matrix read by rows its translation would sit in the last row.
// * the cameras look down their local −z: "persp" from (0, 0, 3) along −z; "ortho" from
//   (0.25, 0, 3); "side" at (5, 0, −2) turned 90° about y, so looking along −x.
// * "sun" turned −30° about x: its −z becomes (0, −sin 30°, −cos 30°).
Json test_gltf() {
  Json g = quad_buffer_parts();
  g["asset"] = {{"version", "2.0"}};
  g["extensionsUsed"] = {"KHR_lights_punctual"};
  g["scene"] = 0;
  g["scenes"] = {{{"nodes", {0, 2, 3, 4, 5, 6, 7}}}};
  g["nodes"] = {
      {{"name", "quad parent"}, {"matrix", {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, -1, 1}}, {"children", {1}}},
      {{"name", "quad"}, {"mesh", 0}, {"translation", {0.25, 0, -1}}, {"rotation", {0, 0, kHalf, kHalf}}, {"scale", {4, 2, 1}}},
      {{"name", "cam persp"}, {"camera", 0}, {"translation", {0, 0, 3}}},
      {{"name", "cam ortho"}, {"camera", 1}, {"translation", {0.25, 0, 3}}},
      {{"name", "side"}, {"camera", 2}, {"translation", {5, 0, -2}}, {"rotation", {0, kHalf, 0, kHalf}}},
      {{"name", "sun node"}, {"rotation", {-kSin15, 0, 0, kCos15}}, {"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}},
      {{"name", "bulb node"}, {"translation", {0.25, 0, 1}}, {"extensions", {{"KHR_lights_punctual", {{"light", 1}}}}}},
      {{"name", "pair"}, {"mesh", 1}, {"translation", {100, 0, 0}}}};
  g["meshes"] = {{{"name", "quad"}, {"primitives", {{{"attributes", {{"POSITION", 0}, {"NORMAL", 1}}}, {"indices", 2}, {"material", 0}}}}},
                 {{"name", "pair"},
                  {"primitives", {{{"attributes", {{"POSITION", 0}, {"NORMAL", 1}}}, {"indices", 2}, {"material", 1}},
                                  {{"attributes", {{"POSITION", 0}, {"NORMAL", 1}}}, {"indices", 3}}}}}};
  g["materials"] = {
      {{"name", "paint"}, {"pbrMetallicRoughness", {{"baseColorFactor", {0.8, 0.6, 0.4, 1}}, {"metallicFactor", 0}, {"roughnessFactor", 0.5}}}},
      {{"name", "gold"}, {"pbrMetallicRoughness", {{"baseColorFactor", {1, 0.766, 0.336, 1}}, {"metallicFactor", 1}, {"roughnessFactor", 0.2}}}}};
  g["cameras"] = {{{"name", "persp"}, {"type", "perspective"}, {"perspective", {{"yfov", kYfov}, {"aspectRatio", 1.5}, {"znear", 0.1}}}},
                  {{"name", "ortho"}, {"type", "orthographic"}, {"orthographic", {{"xmag", 1}, {"ymag", 1}, {"znear", 0.1}, {"zfar", 100}}}},
                  {{"type", "perspective"}, {"perspective", {{"yfov", 0.5}, {"aspectRatio", 1}, {"znear", 0.1}}}}};
  g["extensions"] = {{"KHR_lights_punctual",
                      {{"lights", {{{"name", "sun"}, {"type", "directional"}, {"intensity", 3}},
                                   {{"name", "bulb"}, {"type", "point"}, {"intensity", 20}, {"color", {1, 0.5, 0.25}}, {"range", 50}}}}}}};
  return g;
}

class GltfImport : public testing::Test {
 protected:
  void SetUp() override {
    dir = fs::temp_directory_path() /
          ("phong_import_test_" + std::string(testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir);
    fs::create_directories(dir / "models");
    fs::create_directories(dir / "out");
  }
  void TearDown() override { fs::remove_all(dir); }
  fs::path write(const std::string& name, const std::string& bytes) {
    std::ofstream(dir / name, std::ios::binary) << bytes;
    return dir / name;
  }
  // Imports `gltf` as dir/out/scene.json; the result's text parsed.
  ImportResult import(const fs::path& gltf, const std::string& camera = {}) {
    ImportOptions options;
    options.camera = camera;
    return import_gltf(gltf, dir / "out" / "scene.json", options);
  }
  fs::path dir;
};

bool has_note(const ImportResult& r, const std::string& pointer, const std::string& part) {
  for (const ImportNote& n : r.notes)
    if (n.pointer == pointer && n.message.find(part) != std::string::npos) return true;
  return false;
}

std::string notes_of(const ImportResult& r) { return format_notes(r); }

void expect_vec(const Json& j, const Vec3& expected, double tolerance, const std::string& what) {
  ASSERT_TRUE(j.is_array() && j.size() == 3) << what << ": " << j.dump();
  for (std::size_t k = 0; k < 3; ++k) EXPECT_NEAR(j[k].get<double>(), expected[static_cast<int>(k)], tolerance) << what << "[" << k << "]";
}

TEST_F(GltfImport, MapsEveryValueAsDerived) {
  const fs::path gltf = write("models/test.gltf", test_gltf().dump());
  const ImportResult r = import(gltf);
  ASSERT_TRUE(r.ok()) << format(r.errors);
  const Json s = Json::parse(r.text);
  EXPECT_EQ(s["format"], "phong-scene");
  // The glTF file, relative to the output's folder (dir/out): ../models/test.gltf.
  ASSERT_EQ(s["objects"].size(), 3u);
  EXPECT_EQ(s["objects"][0]["file"], "../models/test.gltf");

  // The first camera in node order is "persp" (node 2): position (0, 0, 3), looking down −z, so
  // look_at = position + |position|·(0, 0, −1) = the origin; vertical fov = yfov in degrees
  // (phong's fov is vertical: camera.h, |U| = 1, |D| = 1/(2 tan(fov/2))); aspectRatio 1.5 at
  // height 480 is 720 pixels wide, exactly.
  const Json& c = s["camera"];
  EXPECT_EQ(c["type"], "perspective");
  EXPECT_DOUBLE_EQ(c["fov"].get<double>(), kYfov * 180 / kPi);  // 53.130102354155978°
  expect_vec(c["position"], {0, 0, 3}, 0, "position");
  expect_vec(c["look_at"], {0, 0, 0}, 0, "look_at");
  expect_vec(c["up"], {0, 1, 0}, 0, "up");
  EXPECT_EQ(s["output"], (Json{{"width", 720}, {"height", 480}}));

  // The quad's matrix: rows [0, −2, 0, 0.25], [4, 0, 0, 0], [0, 0, 1, −2], [0, 0, 0, 1]
  // (R·S maps x to 4·y and y to −2·x; translations 0.25 in x and −1 − 1 in z). The quaternion's
  // √½ in doubles leaves 1 − 2·(√½)² a rounding away from 0.
  const Json& quad = s["objects"][0];
  EXPECT_EQ(quad["name"], "quad");
  EXPECT_EQ(quad["mesh"], 0);
  EXPECT_FALSE(quad.contains("primitive"));  // one primitive: the whole mesh
  EXPECT_EQ(quad["material"], "paint");
  const double expected[4][4] = {{0, -2, 0, 0.25}, {4, 0, 0, 0}, {0, 0, 1, -2}, {0, 0, 0, 1}};
  const Json& m = quad["transform"][0]["matrix"];
  for (std::size_t row = 0; row < 4; ++row)
    for (std::size_t col = 0; col < 4; ++col)
      EXPECT_NEAR(m[row][col].get<double>(), expected[row][col], 1e-15) << "row " << row << " col " << col;
  for (std::size_t col = 0; col < 4; ++col) EXPECT_EQ(m[3][col].get<double>(), col == 3 ? 1.0 : 0.0);  // exact

  // "pair" has two primitives with different materials: one object each, by "primitive"; the
  // second has no material: glTF's default (every factor at its default: white, metallic 1,
  // roughness 1).
  EXPECT_EQ(s["objects"][1]["mesh"], 1);
  EXPECT_EQ(s["objects"][1]["primitive"], 0);
  EXPECT_EQ(s["objects"][1]["material"], "gold");
  EXPECT_EQ(s["objects"][2]["primitive"], 1);
  EXPECT_EQ(s["objects"][2]["material"], "glTF default");

  // Materials, with light and view along the normal (scenes/README.md, "Importing glTF"):
  // kd = (1 − metallic)·(1 − 0.04)/π, ka = kd, ks = F0/(4π·α²), α = roughness², n = 1/α² − 1,
  // F0 = 0.04 for a dielectric, the base colour's luminance for a metal.
  const Json& paint = s["materials"]["paint"];
  expect_vec(paint["color"], {0.8, 0.6, 0.4}, 0, "paint color");
  EXPECT_DOUBLE_EQ(paint["kd"].get<double>(), 0.96 / kPi);
  EXPECT_DOUBLE_EQ(paint["ka"].get<double>(), 0.96 / kPi);
  EXPECT_DOUBLE_EQ(paint["ks"].get<double>(), 0.04 / (4 * kPi * 0.0625));  // α = 0.25, α² = 1/16
  EXPECT_DOUBLE_EQ(paint["n"].get<double>(), 15);                            // 16 − 1
  const Json& gold = s["materials"]["gold"];
  const double y_gold = 0.2126 * 1 + 0.7152 * 0.766 + 0.0722 * 0.336;
  EXPECT_EQ(gold["kd"].get<double>(), 0);
  EXPECT_NEAR(gold["ks"].get<double>(), y_gold / (4 * kPi * 0.04 * 0.04), 1e-12);  // α = 0.04
  EXPECT_NEAR(gold["n"].get<double>(), 624, 1e-9);                                  // 1/0.0016 − 1
  const Json& fallback = s["materials"]["glTF default"];
  expect_vec(fallback["color"], {1, 1, 1}, 0, "default color");
  EXPECT_EQ(fallback["kd"].get<double>(), 0);
  EXPECT_NEAR(fallback["ks"].get<double>(), 1 / (4 * kPi), 1e-15);  // luminance of white 1, α = 1
  EXPECT_EQ(fallback["n"].get<double>(), 0);

  // Lights: the sun's −z turned −30° about x is (0, −1/2, −√3/2); intensity × colour (white);
  // the bulb at its node's origin, 20 × (1, 0.5, 0.25), falling off as 1/d².
  ASSERT_EQ(s["lights"].size(), 2u);
  const Json& sun = s["lights"][0];
  EXPECT_EQ(sun["type"], "directional");
  EXPECT_EQ(sun["name"], "sun");
  expect_vec(sun["direction"], {0, -0.5, -std::sqrt(3.0) / 2}, 1e-15, "sun direction");
  expect_vec(sun["intensity"], {3, 3, 3}, 0, "sun intensity");
  EXPECT_EQ(sun["shadows"], true);
  const Json& bulb = s["lights"][1];
  EXPECT_EQ(bulb["type"], "point");
  expect_vec(bulb["position"], {0.25, 0, 1}, 0, "bulb position");
  expect_vec(bulb["intensity"], {20, 10, 5}, 0, "bulb intensity");
  EXPECT_EQ(bulb["attenuation"], (Json{{"model", "inverse_square"}}));
  EXPECT_EQ(s["ambient"], Json::array({0, 0, 0}));

  // The approximations, each a note, each also a line of the description.
  EXPECT_TRUE(has_note(r, "/extensions/KHR_lights_punctual/lights/1", "range 50 is ignored")) << notes_of(r);
  EXPECT_TRUE(has_note(r, "", "a metal's coloured reflectance becomes grey")) << notes_of(r);
  EXPECT_TRUE(has_note(r, "", "#/materials/1 \"gold\"")) << notes_of(r);
  EXPECT_TRUE(has_note(r, "/cameras/0/perspective", "znear 0.1 is ignored: phong's camera does not clip")) << notes_of(r);
  EXPECT_TRUE(has_note(r, "", "the scene has 3 cameras; the first in node order, \"persp\" (camera 0) at node 2")) << notes_of(r);
  EXPECT_TRUE(has_note(r, "", "glTF has no ambient light")) << notes_of(r);
  const std::string description = s["description"];
  for (const ImportNote& n : r.notes)
    EXPECT_NE(description.find((n.pointer.empty() ? "" : "#" + n.pointer + ": ") + n.message), std::string::npos)
        << n.message;

  // The scene loads (it did, in import_gltf: r.scene), and its quad is the loader's own reading
  // of the whole file (the bare "file", default scene with node transforms): the same four
  // world positions.
  ASSERT_EQ(r.scene.objects.size(), 3u);
  const Mesh& q = std::get<Mesh>(r.scene.objects[0].shape);
  const MeshLoadResult whole = load_mesh_file(gltf, MeshFormat::gltf);
  ASSERT_TRUE(whole.ok()) << format(whole.errors);
  ASSERT_EQ(q.positions.size(), 4u);
  for (std::size_t v = 0; v < 4; ++v) {
    const Vec3 world = Vec3(r.scene.objects[0].transform * glm::dvec4(q.positions[v], 1.0));
    EXPECT_NEAR(glm::distance(world, whole.mesh.positions[v]), 0, 1e-15) << "vertex " << v;
  }
  EXPECT_NEAR(glm::distance(Vec3(r.scene.objects[0].transform * glm::dvec4(-0.5, -0.5, 0, 1)), Vec3(1.25, -2, -2)), 0, 1e-15);
}

TEST_F(GltfImport, CameraByNameOrNodeNameAndItsOrientation) {
  const fs::path gltf = write("models/test.gltf", test_gltf().dump());
  // The orthographic camera: ymag is half the height (2 × 1), xmag/ymag the aspect (1: 480 × 480).
  const ImportResult o = import(gltf, "ortho");
  ASSERT_TRUE(o.ok()) << format(o.errors);
  const Json so = Json::parse(o.text);
  EXPECT_EQ(so["camera"]["type"], "orthographic");
  EXPECT_EQ(so["camera"]["height"].get<double>(), 2);
  EXPECT_EQ(so["output"], (Json{{"width", 480}, {"height", 480}}));
  // By its node's name, unnamed camera 2: at (5, 0, −2), turned 90° about y, looking along −x
  // (R_y(90°) maps (0, 0, −1) to (−1, 0, 0)); look_at |position| = √29 ahead; up stays +y.
  const ImportResult side = import(gltf, "side");
  ASSERT_TRUE(side.ok()) << format(side.errors);
  const Json c = Json::parse(side.text)["camera"];
  expect_vec(c["position"], {5, 0, -2}, 0, "position");
  expect_vec(c["look_at"], {5 - std::sqrt(29.0), 0, -2}, 1e-14, "look_at");
  expect_vec(c["up"], {0, 1, 0}, 1e-15, "up");
  EXPECT_NEAR(c["fov"].get<double>(), 0.5 * 180 / kPi, 1e-13);
  // By its number, as the list below gives it: camera 2 is "side"'s, camera 1 "ortho".
  EXPECT_EQ(Json::parse(import(gltf, "2").text)["camera"], c);
  EXPECT_EQ(Json::parse(import(gltf, "1").text)["camera"], so["camera"]);
  // An unknown name, or a number no camera has, lists the scene's cameras.
  for (const std::string unknown : {"nope", "3", "-1", "1.0"}) {
    const ImportResult none = import(gltf, unknown);
    ASSERT_EQ(none.errors.size(), 1u) << unknown;
    EXPECT_EQ(none.errors[0].location, gltf.string());
    EXPECT_EQ(none.errors[0].message,
              "no camera or camera node is named \"" + unknown +
                  "\" in scene 0, nor is it a camera's number; its cameras: \"persp\" (camera 0) at node 2 "
                  "\"cam persp\", \"ortho\" (camera 1) at node 3 \"cam ortho\" and camera 2 at node 4 \"side\"");
    EXPECT_TRUE(none.text.empty());
  }
}

// The render of the imported scene: under the perspective camera the quad's edges fall on the
// pixel columns and rows the camera puts them at; under the orthographic one every pixel has
// the closed-form Phong value.
TEST_F(GltfImport, RenderedQuadLandsWherePlacedWithTheClosedFormValue) {
  const fs::path gltf = write("models/test.gltf", test_gltf().dump());
  {
    const ImportResult r = import(gltf);
    ASSERT_TRUE(r.ok()) << format(r.errors);
    const ImageLayers image = render(compile(r.scene, r.scene.output), {.threads = 1, .layers = true});
    // A point (X, Y) at distance d = 5 ahead is at x0 = X/(2·d·tan(yfov/2)·W/H) = X/7.5 and
    // y0 = Y/(2·d·tan(yfov/2)) = Y/5 from the centre (camera.h); pixel i's centre is at
    // x0 = (i + 0.5)/720 − 0.5. The quad x ∈ [−0.75, 1.25]: x0 ∈ [−0.1, 1/6], columns 288 … 479;
    // y ∈ [−2, 2]: y0 ∈ [−0.4, 0.4], rows 48 … 431.
    const auto id = [&](int i, int j) { return image.id[static_cast<std::size_t>(j) * 720 + static_cast<std::size_t>(i)]; };
    ASSERT_EQ(image.width, 720);
    EXPECT_EQ(id(287, 240), -1);
    EXPECT_EQ(id(288, 240), 0);
    EXPECT_EQ(id(479, 240), 0);
    EXPECT_EQ(id(480, 240), -1);
    EXPECT_EQ(id(384, 47), -1);
    EXPECT_EQ(id(384, 48), 0);
    EXPECT_EQ(id(384, 431), 0);
    EXPECT_EQ(id(384, 432), -1);
  }
  const ImportResult r = import(gltf, "ortho");
  ASSERT_TRUE(r.ok()) << format(r.errors);
  const ImageLayers image = render(compile(r.scene, r.scene.output), {.threads = 1});
  // Orthographic from (0.25, 0, 3), height 2, 480 × 480: pixel (i, j) sees the quad point
  // P = (0.25 + 2·x0, 2·y0, −2), x0 = (i + 0.5)/480 − 0.5, y0 = 0.5 − (j + 0.5)/480; V = N = +z.
  // I = Σ Ip·f·(kd·O·(N·L) + ks·(V·R)^n) with R = 2(N·L)N − L, where N·L > 0; no ambient.
  const Color O{0.8, 0.6, 0.4};
  const double kd = 0.96 / kPi, ks = 0.04 / (4 * kPi * 0.0625), n = 15;
  const Vec3 N{0, 0, 1}, V{0, 0, 1};
  const auto term = [&](const Vec3& L) {
    const double nl = glm::dot(N, L);
    const Vec3 R = 2 * nl * N - L;
    return kd * O * nl + Color(ks * std::pow(std::max(glm::dot(V, R), 0.0), n));
  };
  for (const auto& [i, j] : {std::pair{240, 240}, std::pair{10, 10}, std::pair{470, 300}, std::pair{100, 460}}) {
    const double x0 = (i + 0.5) / 480 - 0.5, y0 = 0.5 - (j + 0.5) / 480;
    const Vec3 P{0.25 + 2 * x0, 2 * y0, -2};
    const Color sun = Color(3) * term(Vec3(0, 0.5, std::sqrt(3.0) / 2));
    const Vec3 to_bulb = Vec3(0.25, 0, 1) - P;
    const double d = glm::length(to_bulb);
    const Color bulb = Color(20, 10, 5) * (1 / (d * d)) * term(to_bulb / d);
    const Color expected = sun + bulb;
    for (int k = 0; k < 3; ++k) {
      const float got = image.color[3 * (static_cast<std::size_t>(j) * 480 + static_cast<std::size_t>(i)) + static_cast<std::size_t>(k)];
      EXPECT_NEAR(got, expected[k], 1e-6 * expected[k]) << "pixel (" << i << ", " << j << ") channel " << k;
    }
  }
}

// The loader's "mesh" by index and "primitive": the pair's primitive 1 is its first triangle.
TEST_F(GltfImport, LoaderPicksAMeshByIndexAndOnePrimitive) {
  write("models/test.gltf", test_gltf().dump());
  const fs::path scene = write("s.json", R"({"format": "phong-scene", "version": 1, "materials": {"m": {}}, "objects": [
    {"type": "mesh", "file": "models/test.gltf", "mesh": 1, "material": "m"},
    {"type": "mesh", "file": "models/test.gltf", "mesh": 1, "primitive": 1, "material": "m"},
    {"type": "mesh", "file": "models/test.gltf", "mesh": "pair", "primitive": 0, "material": "m"}]})");
  const LoadResult r = load_scene_file(scene);
  ASSERT_TRUE(r.ok()) << format(r.errors);
  EXPECT_EQ(std::get<Mesh>(r.scene.objects[0].shape).indices.size(), 3u);  // 2 + 1 triangles
  const Mesh& one = std::get<Mesh>(r.scene.objects[1].shape);
  ASSERT_EQ(one.indices.size(), 1u);
  EXPECT_EQ(one.positions[static_cast<std::size_t>(one.indices[0].z)], Vec3(0.5, 0.5, 0));  // vertex 2, untransformed
  EXPECT_EQ(std::get<Mesh>(r.scene.objects[2].shape).indices.size(), 2u);
  // Out of range: at the file's meshes and primitives.
  const fs::path bad = write("b.json", R"({"format": "phong-scene", "version": 1, "materials": {"m": {}}, "objects": [
    {"type": "mesh", "file": "models/test.gltf", "mesh": 2, "material": "m"},
    {"type": "mesh", "file": "models/test.gltf", "mesh": 1, "primitive": 2, "material": "m"}]})");
  const LoadResult b = load_scene_file(bad);
  ASSERT_EQ(b.errors.size(), 2u) << format(b.errors);
  const std::string file = (dir / "models" / "test.gltf").lexically_normal().string();
  EXPECT_EQ(b.errors[0].format(), bad.string() + "#/objects/0/file: error: in mesh file \"models/test.gltf\": " + file +
                                      "#/meshes: mesh 2 does not exist (the file has 2 meshes)");
  EXPECT_EQ(b.errors[1].format(), bad.string() + "#/objects/1/file: error: in mesh file \"models/test.gltf\": " + file +
                                      "#/meshes/1/primitives: primitive 2 does not exist (mesh 1 \"pair\" has 2 primitives)");
}

TEST_F(GltfImport, NoCameraFramesTheBoundsAndNoLightGivesAHeadlight) {
  Json g = quad_buffer_parts();
  g["asset"] = {{"version", "2.0"}};
  g["scenes"] = {{{"nodes", {0}}}};
  g["nodes"] = {{{"mesh", 0}, {"scale", {2, 2, 2}}}};
  g["meshes"] = {{{"primitives", {{{"attributes", {{"POSITION", 0}}}, {"indices", 2}}}}}};
  const ImportResult r = import(write("models/bare.gltf", g.dump()));
  ASSERT_TRUE(r.ok()) << format(r.errors);
  const Json s = Json::parse(r.text);
  // Bounds [−1, 1] × [−1, 1] × [0, 0]: centre 0, bounding-sphere radius √2; seen from
  // normalize(0, 0.5, 1) at √2 / sin(22.5°), so the sphere spans the 45° vertical fov.
  const double distance = std::sqrt(2.0) / std::sin(22.5 * kPi / 180);
  const Vec3 from = glm::normalize(Vec3(0, 0.5, 1));
  expect_vec(s["camera"]["position"], from * distance, 1e-14, "position");
  expect_vec(s["camera"]["look_at"], {0, 0, 0}, 0, "look_at");
  EXPECT_EQ(s["camera"]["fov"].get<double>(), 45);
  EXPECT_EQ(s["output"], (Json{{"width", 640}, {"height", 480}}));
  ASSERT_EQ(s["lights"].size(), 1u);
  expect_vec(s["lights"][0]["direction"], -from, 1e-15, "headlight");
  expect_vec(s["lights"][0]["intensity"], {kPi, kPi, kPi}, 0, "headlight");
  EXPECT_TRUE(has_note(r, "", "the scene has no camera")) << notes_of(r);
  EXPECT_TRUE(has_note(r, "", "the file has no lights")) << notes_of(r);
  // The default material (no material): white, metallic 1, roughness 1 — and lit: the image
  // centre shows the quad at the headlight's ks · π · (V·R)^0 = π/(4π) = 1/4.
  const ImageLayers image = render(compile(r.scene, {65, 49, 1}), {.threads = 1});
  EXPECT_NEAR(image.color[3 * (24 * 65 + 32)], 0.25, 1e-6);
}

TEST_F(GltfImport, SpotLightsBecomePointLightsAndOtherApproximationsAreNoted) {
  Json g = quad_buffer_parts();
  g["asset"] = {{"version", "2.0"}};
  g["extensionsUsed"] = {"KHR_lights_punctual", "KHR_materials_emissive_strength"};
  g["scenes"] = {{{"nodes", {0, 1, 2, 3}}}};
  g["nodes"] = {{{"mesh", 0}},
                {{"mesh", 1}},
                {{"mesh", 0}, {"scale", {0, 0, 0}}},
                {{"translation", {0, 0, 2}}, {"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}}};
  g["meshes"] = {{{"primitives", {{{"attributes", {{"POSITION", 0}}}, {"indices", 2}, {"material", 0}}}}},
                 {{"primitives", {{{"attributes", {{"POSITION", 0}}}, {"indices", 2}, {"mode", 1}}}}}};
  g["materials"] = {{{"name", "glow"}, {"emissiveFactor", {1, 1, 1}}, {"alphaMode", "BLEND"}, {"doubleSided", true},
                     {"pbrMetallicRoughness", {{"baseColorFactor", {1, 1, 1, 0.5}}, {"roughnessFactor", 0}, {"baseColorTexture", {{"index", 0}}}}}}};
  g["extensions"] = {{"KHR_lights_punctual", {{"lights", {{{"type", "spot"}, {"spot", {{"outerConeAngle", 0.5}}}}}}}}};
  const ImportResult r = import(write("models/spot.gltf", g.dump()));
  ASSERT_TRUE(r.ok()) << format(r.errors);
  const Json s = Json::parse(r.text);
  EXPECT_EQ(s["lights"][0]["type"], "point");
  expect_vec(s["lights"][0]["position"], {0, 0, 2}, 0, "spot position");
  EXPECT_EQ(s["objects"].size(), 1u);  // the lines mesh and the zero-scale node are left out
  EXPECT_TRUE(has_note(r, "/extensions/KHR_lights_punctual/lights/0", "becomes a point light")) << notes_of(r);
  EXPECT_TRUE(has_note(r, "", "points and lines are left out (phong renders triangles only): #/meshes/1/primitives/0 (mode 1)"))
      << notes_of(r);
  EXPECT_TRUE(has_note(r, "", "nodes whose world transform is singular (a zero scale hides them) are left out: #/nodes/2"))
      << notes_of(r);
  EXPECT_TRUE(has_note(r, "", "textures are ignored")) << notes_of(r);
  EXPECT_TRUE(has_note(r, "", "emission is ignored")) << notes_of(r);
  EXPECT_TRUE(has_note(r, "", "transparency is ignored (surfaces are opaque): #/materials/0 \"glow\" (BLEND, alpha 0.5)"))
      << notes_of(r);
  EXPECT_TRUE(has_note(r, "", "roughness below 0.045 is raised to it")) << notes_of(r);
  EXPECT_TRUE(has_note(r, "/extensionsUsed/1", "KHR_materials_emissive_strength is ignored")) << notes_of(r);
  EXPECT_FALSE(has_note(r, "", "doubleSided false")) << notes_of(r);  // the material is double-sided
  // Roughness 0 is taken as 0.045: α = 0.045², n = 1/α² − 1.
  const double alpha = 0.045 * 0.045;
  EXPECT_NEAR(s["materials"]["glow"]["n"].get<double>(), 1 / (alpha * alpha) - 1, 1e-6);
}

TEST_F(GltfImport, UnimportableFilesAreErrorsAtTheFileOrElement) {
  Json g = quad_buffer_parts();
  g["asset"] = {{"version", "2.0"}};
  g["scenes"] = {{{"nodes", {0}}}};
  g["nodes"] = {{{"name", "empty"}}};
  g["meshes"] = {{{"primitives", {{{"attributes", {{"POSITION", 0}}}}}}}};
  const fs::path no_mesh = write("models/no_mesh.gltf", g.dump());
  ImportResult r = import(no_mesh);
  ASSERT_EQ(r.errors.size(), 1u) << format(r.errors);
  EXPECT_EQ(r.errors[0].format(), no_mesh.string() + "#/scenes/0: error: the scene has no node with a mesh, so there is "
                                                     "nothing to render");
  g.erase("scenes");
  r = import(write("models/no_scene.gltf", g.dump()));
  ASSERT_EQ(r.errors.size(), 1u) << format(r.errors);
  EXPECT_EQ(r.errors[0].location, (dir / "models" / "no_scene.gltf").string() + "#/scenes");
  g["scenes"] = {{{"nodes", {0}}}};
  g["nodes"] = {{{"mesh", 0}, {"extensions", {{"KHR_lights_punctual", {{"light", 3}}}}}}};
  r = import(write("models/bad_light.gltf", g.dump()));
  ASSERT_EQ(r.errors.size(), 1u) << format(r.errors);
  EXPECT_EQ(r.errors[0].location, (dir / "models" / "bad_light.gltf").string() + "#/nodes/0/extensions/KHR_lights_punctual/light");
  g["nodes"] = {{{"mesh", 0}, {"camera", 0}}};
  g["cameras"] = {{{"type", "perspective"}, {"perspective", {{"yfov", 4}, {"znear", 0.1}}}}};
  r = import(write("models/bad_fov.gltf", g.dump()));
  ASSERT_EQ(r.errors.size(), 1u) << format(r.errors);
  EXPECT_EQ(r.errors[0].format(), (dir / "models" / "bad_fov.gltf").string() +
                                      "#/cameras/0/perspective/yfov: error: expected a vertical field of view in (0, π) "
                                      "radians, got 4");
  // A mesh the loader refuses: at its element, before anything is written.
  g.erase("cameras");
  g["nodes"] = {{{"mesh", 0}}};
  g["meshes"] = {{{"primitives", {{{"attributes", {{"POSITION", 0}}}, {"indices", 2}, {"targets", {{{"POSITION", 0}}}}}}}}};
  r = import(write("models/morph.gltf", g.dump()));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.errors[0].location, (dir / "models" / "morph.gltf").string() + "#/meshes/0/primitives/0/targets");
  r = import(write("models/scene.obj", "v 0 0 0\n"));
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_EQ(r.errors[0].message, "phong import reads glTF 2.0 files (.gltf, .glb, by extension in any case)");
  r = import(dir / "models" / "missing.glb");
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_EQ(r.errors[0].format(), (dir / "models" / "missing.glb").string() + ": error: cannot read file: No such file or directory");
}

// The package's samples: Cameras.gltf (two cameras, an external .bin), the binary and the
// embedded-buffer BoxTextured, and 2CylinderEngine.glb (a camera, 29 meshes): each imports, loads
// and renders something in view.
TEST_F(GltfImport, PackageSamplesImportLoadAndRender) {
  const fs::path files[] = {kModels / "cameras" / "Cameras.gltf", kModels / "BoxTextured-glTF-Binary" / "BoxTextured.glb",
                            kModels / "BoxTextured-glTF-Embedded" / "BoxTextured.gltf",
                            kModels / "2CylinderEngine-glTF-Binary" / "2CylinderEngine.glb"};
  for (const fs::path& f : files) {
    SCOPED_TRACE(f.string());
    REQUIRE_DEBIAN_MODEL(f);
    const ImportResult r = import(f);
    ASSERT_TRUE(r.ok()) << format(r.errors);
    const LoadResult loaded = load_scene_text(r.text, dir / "out" / "scene.json");
    ASSERT_TRUE(loaded.ok()) << format(loaded.errors);
    const ImageLayers image = render(compile(loaded.scene, {64, 48, 1}), {.layers = true});
    int covered = 0;
    for (float id : image.id) covered += id >= 0;
    EXPECT_GT(covered, 64 * 48 / 20) << "less than 5 % of the image shows the model";
  }
  // Cameras.gltf: camera 0, perspective yfov 0.7 rad, aspectRatio 1, at (0.5, 0.5, 3); unnamed
  // cameras are listed by index and node.
  const ImportResult r = import(files[0]);
  ASSERT_TRUE(r.ok());
  const Json s = Json::parse(r.text);
  EXPECT_DOUBLE_EQ(s["camera"]["fov"].get<double>(), 0.7 * 180 / kPi);
  expect_vec(s["camera"]["position"], {0.5, 0.5, 3}, 0, "position");
  EXPECT_EQ(s["output"], (Json{{"width", 480}, {"height", 480}}));
  const ImportResult none = import(files[0], "x");
  ASSERT_EQ(none.errors.size(), 1u);
  EXPECT_NE(none.errors[0].message.find("its cameras: camera 0 at node 1 and camera 1 at node 2"), std::string::npos)
      << none.errors[0].message;
}

TEST_F(GltfImport, BrokenPackageFilesAreLocatedErrors) {
  struct Case {
    fs::path file;
    std::string location;  // after the file's path
    std::string says;
  };
  const Case cases[] = {
      {kModels / "MissingBin" / "BoxTextured.gltf", "", "the glTF reader (tinygltf) cannot read it: File not found"},
      {kModels / "IndexOutOfRange" / "IndexOutOfRange.gltf", "#/meshes/0/primitives/0/indices", "1 of its 36 indices are out of range"},
      {kModels / "TestNoRootNode" / "NoScene.gltf", "#/scenes", "the file has no scene"},
      {kModels / "RecursiveNodes" / "RecursiveNodes.gltf", "#/nodes/", "node "},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.file.string());
    REQUIRE_DEBIAN_MODEL(c.file);
    const ImportResult r = import(c.file);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.errors[0].location.rfind(c.file.string() + c.location, 0), 0u) << format(r.errors);
    EXPECT_NE(r.errors[0].message.find(c.says), std::string::npos) << format(r.errors);
    EXPECT_TRUE(r.text.empty());
  }
}

}  // namespace
}  // namespace phong
