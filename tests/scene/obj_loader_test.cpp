// The OBJ loader: triangulation, (v, vn) unification, relative indices and normals on small
// files written here; its errors with their lines; and real files from Debian's
// assimp-testmodels, checked against an independent count of their faces (skipped without the
// package, except under CI=true, where that is a failure).
#include "scene/obj_loader.h"

#include "../support/requirements.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <glm/geometric.hpp>
#include <sstream>
#include <string>
#include <vector>

namespace phong {
namespace {

namespace fs = std::filesystem;

constexpr double tight = 1e-12;  // exact geometry in double, a few roundings
const fs::path debian_models = "/usr/share/assimp/models";

// A file of Debian's assimp-testmodels.
#define REQUIRE_DEBIAN_MODEL(path) PHONG_REQUIRE(fs::exists(path), (path) << " (Debian package assimp-testmodels)")

// A file in a fresh temporary folder, removed with the fixture.
class ObjFile : public testing::Test {
 protected:
  void SetUp() override {
    const auto* info = testing::UnitTest::GetInstance()->current_test_info();
    dir = fs::temp_directory_path() / ("phong_obj_test_" + std::string(info->name()));
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  void TearDown() override { fs::remove_all(dir); }

  ObjLoadResult load(const std::string& text, const std::string& name = "test.obj") {
    const fs::path path = dir / name;
    std::ofstream(path, std::ios::binary) << text;
    return load_obj_file(path);
  }
  // The diagnostics with the temporary folder replaced by "DIR".
  std::string errors(const ObjLoadResult& result) const {
    std::string text = format(result.errors);
    const std::string prefix = dir.string();
    for (std::size_t at = text.find(prefix); at != std::string::npos; at = text.find(prefix))
      text.replace(at, prefix.size(), "DIR");
    return text;
  }
  fs::path dir;
};

TEST_F(ObjFile, QuadBecomesTheFanFromItsFirstCorner) {
  const ObjLoadResult r = load("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n");
  ASSERT_TRUE(r.ok()) << format(r.errors);
  ASSERT_EQ(r.mesh.indices.size(), 2u);
  EXPECT_EQ(r.mesh.indices[0], glm::ivec3(0, 1, 2));
  EXPECT_EQ(r.mesh.indices[1], glm::ivec3(0, 2, 3));
  EXPECT_TRUE(r.mesh.normals.empty());  // no vn at all
}

TEST_F(ObjFile, PolygonOfNCornersBecomesNMinusTwoTrianglesCoveringItsArea) {
  // An L-shaped (concave) hexagon of area 3: a fan from corner 0 would leave the polygon, so
  // this checks the ear clipping: 4 triangles, twice-areas summing to 6, all wound like the
  // polygon (+z).
  const ObjLoadResult r = load(
      "v 0 0 0\nv 2 0 0\nv 2 1 0\nv 1 1 0\nv 1 2 0\nv 0 2 0\n"
      "f 3 4 5 6 1 2\n");
  ASSERT_TRUE(r.ok()) << format(r.errors);
  ASSERT_EQ(r.mesh.indices.size(), 4u);
  double sum = 0;
  for (const glm::ivec3& t : r.mesh.indices) {
    const Vec3& a = r.mesh.positions[static_cast<std::size_t>(t.x)];
    const Vec3 n = glm::cross(r.mesh.positions[static_cast<std::size_t>(t.y)] - a,
                              r.mesh.positions[static_cast<std::size_t>(t.z)] - a);
    EXPECT_GT(n.z, 0) << "triangle wound against the polygon";
    sum += n.z;
  }
  EXPECT_NEAR(sum, 6.0, tight);
}

TEST_F(ObjFile, PolygonOfMoreThan255CornersIsKeptWhole) {
  // tinyobjloader stores corner counts in a byte; a regular 300-gon must still give 298
  // triangles whose twice-areas sum to twice the polygon's area, 300·sin(2π/300).
  std::ostringstream text;
  const double pi = std::acos(-1.0);
  for (int k = 0; k < 300; ++k)
    text << "v " << std::cos(2 * pi * k / 300) << " " << std::sin(2 * pi * k / 300) << " 0\n";
  text << "f";
  for (int k = 1; k <= 300; ++k) text << " " << k;
  text << "\nf 1 2 3\n";
  const ObjLoadResult r = load(text.str());
  ASSERT_TRUE(r.ok()) << format(r.errors);
  ASSERT_EQ(r.mesh.indices.size(), 299u);  // 298 + the triangle after it
  double sum = 0;
  for (std::size_t t = 0; t < 298; ++t) {
    const glm::ivec3 tri = r.mesh.indices[t];
    const Vec3& a = r.mesh.positions[static_cast<std::size_t>(tri.x)];
    sum += glm::cross(r.mesh.positions[static_cast<std::size_t>(tri.y)] - a,
                      r.mesh.positions[static_cast<std::size_t>(tri.z)] - a)
               .z;
  }
  // The stream keeps 6 significant digits, so the vertices are within 1e-6 of the circle.
  EXPECT_NEAR(sum, 300 * std::sin(2 * pi / 300), 1e-4);
  EXPECT_EQ(r.mesh.indices[298], glm::ivec3(0, 1, 2));
}

TEST_F(ObjFile, VertexAndNormalPairsAreUnifiedAndNormalsNormalised) {
  // Two triangles share the edge 1–3, but corner 3 has a different normal in each: (3, 1) and
  // (3, 2) are two vertices, (1, 1) is one. Pairs: (1,1) (2,1) (3,1) (3,2) (4,2) → 5 vertices.
  const ObjLoadResult r = load(
      "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
      "vn 0 0 2\nvn 3 0 4\n"
      "f 1//1 2//1 3//1\nf 1//1 3//2 4//2\n");
  ASSERT_TRUE(r.ok()) << format(r.errors);
  ASSERT_EQ(r.mesh.positions.size(), 5u);
  ASSERT_EQ(r.mesh.normals.size(), 5u);
  EXPECT_EQ(r.mesh.indices[0], glm::ivec3(0, 1, 2));
  EXPECT_EQ(r.mesh.indices[1], glm::ivec3(0, 3, 4));
  EXPECT_EQ(r.mesh.positions[2], r.mesh.positions[3]);  // v 3 twice, with either normal
  EXPECT_EQ(r.mesh.normals[0], Vec3(0, 0, 1));          // [0,0,2] / 2
  EXPECT_NEAR(r.mesh.normals[3].x, 0.6, tight);         // [3,0,4] / 5
  EXPECT_NEAR(r.mesh.normals[3].z, 0.8, tight);
}

TEST_F(ObjFile, RelativeIndicesCountBackFromTheLatestVertex) {
  // At the face, 4 vertices precede it: -1 is v4, -4 is v1. Texture coordinates are ignored.
  const ObjLoadResult r = load(
      "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 5 5 5\nvt 0 0\nvn 0 0 1\n"
      "f -4/1/-1 -3/1/-1 -2/1/-1\nf -4 -2 -1\n");
  ASSERT_TRUE(r.ok()) << format(r.errors);
  ASSERT_EQ(r.mesh.indices.size(), 2u);
  // The second face has no normals, so none are kept: vertices are keyed by v alone.
  EXPECT_TRUE(r.mesh.normals.empty());
  const auto& p = r.mesh.positions;
  const glm::ivec3 t = r.mesh.indices[1];
  EXPECT_EQ(p[static_cast<std::size_t>(t.x)], Vec3(0, 0, 0));
  EXPECT_EQ(p[static_cast<std::size_t>(t.y)], Vec3(1, 1, 0));
  EXPECT_EQ(p[static_cast<std::size_t>(t.z)], Vec3(5, 5, 5));
}

TEST_F(ObjFile, CoordinatesAreReadCorrectlyRounded) {
  // 0.3 and 1e-5 are the doubles nearest to them (tinyobjloader's own parser gives
  // 0.30000000000000004 for 0.3).
  const ObjLoadResult r = load("v 0.3 -1e-5 +2.5\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  ASSERT_TRUE(r.ok()) << format(r.errors);
  EXPECT_EQ(r.mesh.positions[0], Vec3(0.3, -1e-5, 2.5));
}

TEST_F(ObjFile, ZeroNormalIsReplacedByTheFaceNormal) {
  // Triangle in the z = 0 plane wound counter-clockwise about +z; its corner 2 has vn 0 0 0.
  const ObjLoadResult r = load("v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nvn 0 0 0\nf 1//1 2//2 3//1\n");
  ASSERT_TRUE(r.ok()) << format(r.errors);
  ASSERT_EQ(r.mesh.normals.size(), 3u);
  EXPECT_EQ(r.mesh.normals[1], Vec3(0, 0, 1));
}

TEST_F(ObjFile, ErrorsNameTheFileAndLine) {
  EXPECT_EQ(errors(load("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n")),
            "DIR/test.obj:4: error: vertex index 4 is out of range (the file has 3 vertices)\n");
  EXPECT_EQ(errors(load("v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//2 3//1\n")),
            "DIR/test.obj:5: error: normal index 2 is out of range (the file has 1 normals)\n");
  EXPECT_EQ(errors(load("v 0 0\n")),
            "DIR/test.obj:1: error: a vertex (\"v\") needs 3 coordinates, got 2\n");
  EXPECT_EQ(errors(load("v 0 0 inf\nvn 1e400 0 0\n")),
            "DIR/test.obj:1: error: \"inf\" is not a finite number\n"
            "DIR/test.obj:2: error: \"1e400\" is not a finite number\n");
  EXPECT_EQ(errors(load("")),
            "DIR/test.obj: error: the OBJ file has no triangles: it has no faces (\"f\" lines), and phong renders faces only (its points \"p\" and lines \"l\" are ignored)\n");
}

TEST_F(ObjFile, TinyobjloaderParseErrorKeepsItsText) {
  EXPECT_EQ(errors(load("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n")),
            "DIR/test.obj:4: error: tinyobjloader: Failed parse `f' line(e.g. zero value for "
            "face index. line 4.)\n");
}

TEST_F(ObjFile, ErrorsStopAfterTwenty) {
  std::string text = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  for (int i = 0; i < 30; ++i) text += "f 1 2 9\n";
  const ObjLoadResult r = load(text);
  ASSERT_EQ(r.errors.size(), 21u);
  EXPECT_EQ(r.errors[20].format(),
            (dir / "test.obj").string() + ": error: too many errors; stopping");
}

TEST_F(ObjFile, MissingFileSaysWhy) {
  EXPECT_EQ(errors(load_obj_file(dir / "nope.obj")),
            "DIR/nope.obj: error: cannot read file: No such file or directory\n");
}

// ----- real files -----

// Independent of the loader: triangles = Σ (corners − 2) over the "f" lines.
struct FaceCount {
  std::size_t faces = 0;
  std::size_t triangles = 0;
  bool every_corner_has_a_normal = true;
};

FaceCount count_faces(const fs::path& path) {
  std::ifstream in(path);
  FaceCount count;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream words(line);
    std::string word;
    if (!(words >> word) || word != "f") continue;
    std::size_t corners = 0;
    while (words >> word) {
      ++corners;
      // "v//vn" or "v/vt/vn" has a normal: two slashes
      if (std::count(word.begin(), word.end(), '/') != 2) count.every_corner_has_a_normal = false;
    }
    if (corners < 3) continue;  // an empty "f" line is no face
    ++count.faces;
    count.triangles += corners - 2;
  }
  return count;
}

void expect_well_formed(const Mesh& mesh) {
  const int n = static_cast<int>(mesh.positions.size());
  for (const glm::ivec3& t : mesh.indices) {
    for (int c = 0; c < 3; ++c) {
      ASSERT_GE(t[c], 0);
      ASSERT_LT(t[c], n);
    }
  }
  for (const Vec3& p : mesh.positions)
    ASSERT_TRUE(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z));
  if (!mesh.normals.empty()) {
    ASSERT_EQ(mesh.normals.size(), mesh.positions.size());
    for (const Vec3& normal : mesh.normals) ASSERT_NEAR(glm::length(normal), 1.0, tight);
  }
}

void check_debian_model(const std::string& name, bool expect_normals) {
  const fs::path path = debian_models / "OBJ" / name;
  REQUIRE_DEBIAN_MODEL(path);
  const FaceCount count = count_faces(path);
  ASSERT_GT(count.faces, 0u);
  const ObjLoadResult r = load_obj_file(path);
  ASSERT_TRUE(r.ok()) << format(r.errors);
  EXPECT_EQ(r.mesh.indices.size(), count.triangles);
  EXPECT_EQ(count.every_corner_has_a_normal, expect_normals);
  EXPECT_EQ(!r.mesh.normals.empty(), expect_normals);
  expect_well_formed(r.mesh);
}

TEST(DebianModels, SpiderHasOneTrianglePerFaceAndUnitNormals) {
  // spider.obj: v/vt/vn triangles, one of its normals "vn 0 0 0" (replaced, still unit).
  check_debian_model("spider.obj", true);
}

TEST(DebianModels, WusonHasOneTrianglePerFaceAndUnitNormals) {
  check_debian_model("WusonOBJ.obj", true);
}

TEST(DebianModels, BoxQuadsBecomeTwelveTrianglesWithoutNormals) {
  // box.obj: 6 quads, no vn → 12 triangles.
  check_debian_model("box.obj", false);
  if (HasFatalFailure() || IsSkipped()) return;
  EXPECT_EQ(load_obj_file(debian_models / "OBJ" / "box.obj").mesh.indices.size(), 12u);
}

TEST(DebianModels, MalformedFileIsAnErrorNotACrash) {
  const fs::path path = debian_models / "invalid" / "malformed.obj";
  REQUIRE_DEBIAN_MODEL(path);
  const ObjLoadResult r = load_obj_file(path);
  ASSERT_FALSE(r.ok());
  // Its face "f 0 7 8 5" (line 28) uses index 0, which OBJ does not have.
  EXPECT_EQ(r.errors[0].location, path.string() + ":28");
}

TEST(DebianModels, EmptyFileHasNoFaces) {
  const fs::path path = debian_models / "invalid" / "empty.obj";
  REQUIRE_DEBIAN_MODEL(path);
  const ObjLoadResult r = load_obj_file(path);
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_EQ(r.errors[0].message, "the OBJ file has no triangles: it has no faces (\"f\" lines), and phong renders faces only (its points \"p\" and lines \"l\" are ignored)");
}

}  // namespace
}  // namespace phong
