// Mesh files by extension (scene/mesh_file.h): the assimp path against our OBJ parser on the
// same file (no post-processing may change a triangle), the Wuson model of Debian's
// assimp-testmodels in OBJ, PLY, OFF and STL (the same triangles), PLY in its three encodings and
// STL in both (small files written here), glTF 2.0 samples of the package (binary, embedded,
// external buffers, node transforms, broken files, Draco, morph targets, points and lines), a
// generated glTF with a node transform, smooth normals against their formula, and the loader's
// "mesh" and "shading" keys. Debian files are skipped without the package, except under CI=true.
#include "scene/mesh_file.h"

#include "mesh_test_files.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <glm/geometric.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "scene/loader.h"
#include "scene/mesh_normals.h"

namespace phong {
namespace {

namespace fs = std::filesystem;

const fs::path models = test::kAssimpModels;

// Whether two meshes have the same triangles up to vertex order and duplication (and which
// corner a triangle starts at), every coordinate within `tolerance`; with the same winding, or
// with every triangle's winding reversed when `reversed`. Each triangle of a is matched with an
// unused one of b near its centroid (a hash grid of cells of 100 × tolerance).
::testing::AssertionResult same_triangles(const Mesh& a, const Mesh& b, double tolerance, bool reversed = false) {
  if (a.indices.size() != b.indices.size())
    return ::testing::AssertionFailure() << a.indices.size() << " triangles against " << b.indices.size();
  using Tri = std::array<Vec3, 3>;
  auto tri = [](const Mesh& m, std::size_t i) {
    const glm::ivec3 t = m.indices[i];
    return Tri{m.positions[static_cast<std::size_t>(t.x)], m.positions[static_cast<std::size_t>(t.y)],
               m.positions[static_cast<std::size_t>(t.z)]};
  };
  const double cell = 100 * tolerance + 1e-12;
  auto key = [&](const Vec3& c) {
    return std::array<long long, 3>{static_cast<long long>(std::floor(c.x / cell)),
                                    static_cast<long long>(std::floor(c.y / cell)),
                                    static_cast<long long>(std::floor(c.z / cell))};
  };
  std::map<std::array<long long, 3>, std::vector<std::size_t>> grid;
  for (std::size_t i = 0; i < b.indices.size(); ++i) {
    const Tri t = tri(b, i);
    grid[key((t[0] + t[1] + t[2]) / 3.0)].push_back(i);
  }
  std::vector<bool> used(b.indices.size(), false);
  auto close = [&](const Vec3& p, const Vec3& q) {
    return std::abs(p.x - q.x) <= tolerance && std::abs(p.y - q.y) <= tolerance && std::abs(p.z - q.z) <= tolerance;
  };
  for (std::size_t i = 0; i < a.indices.size(); ++i) {
    Tri t = tri(a, i);
    if (reversed) std::swap(t[1], t[2]);
    const auto k = key((t[0] + t[1] + t[2]) / 3.0);
    bool found = false;
    for (long long dx = -1; dx <= 1 && !found; ++dx)
      for (long long dy = -1; dy <= 1 && !found; ++dy)
        for (long long dz = -1; dz <= 1 && !found; ++dz) {
          const auto it = grid.find({k[0] + dx, k[1] + dy, k[2] + dz});
          if (it == grid.end()) continue;
          for (std::size_t j : it->second) {
            if (used[j]) continue;
            const Tri u = tri(b, j);
            for (int r = 0; r < 3 && !found; ++r)
              if (close(t[0], u[static_cast<std::size_t>(r)]) && close(t[1], u[static_cast<std::size_t>((r + 1) % 3)]) &&
                  close(t[2], u[static_cast<std::size_t>((r + 2) % 3)]))
                found = used[j] = true;
            if (found) break;
          }
        }
    if (!found)
      return ::testing::AssertionFailure() << "triangle " << i << " (" << t[0].x << ", " << t[0].y << ", " << t[0].z
                                           << ") … has no match";
  }
  return ::testing::AssertionSuccess();
}

MeshLoadResult load(const fs::path& path, const std::string& mesh_name = {}) {
  return load_mesh_file(path, *mesh_format_of(path), mesh_name);
}

std::string errors_of(const MeshLoadResult& r) { return format(r.errors); }

class TempDir : public testing::Test {
 protected:
  void SetUp() override {
    dir = fs::temp_directory_path() /
          ("phong_mesh_test_" + std::string(testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  void TearDown() override { fs::remove_all(dir); }
  fs::path write(const std::string& name, const std::string& bytes) {
    std::ofstream(dir / name, std::ios::binary) << bytes;
    return dir / name;
  }
  fs::path dir;
};

template <class T>
std::string bytes_of(T value, bool big_endian) {
  std::string b(sizeof value, '\0');
  std::memcpy(b.data(), &value, sizeof value);
  if (big_endian) std::reverse(b.begin(), b.end());
  return b;
}

TEST(MeshFormat, ChosenByExtensionInAnyCase) {
  EXPECT_EQ(mesh_format_of("a/b.OBJ"), MeshFormat::obj);
  EXPECT_EQ(mesh_format_of("b.Ply"), MeshFormat::ply);
  EXPECT_EQ(mesh_format_of("b.stl"), MeshFormat::stl);
  EXPECT_EQ(mesh_format_of("b.off"), MeshFormat::off);
  EXPECT_EQ(mesh_format_of("b.gltf"), MeshFormat::gltf);
  EXPECT_EQ(mesh_format_of("b.GLB"), MeshFormat::glb);
  EXPECT_EQ(mesh_format_of("b.fbx"), std::nullopt);
  EXPECT_EQ(mesh_format_of("b"), std::nullopt);
}

// assimp with no post-processing gives exactly our OBJ parser's triangles (and winding) on a
// real file: nothing joined, reordered, dropped or added.
TEST(AssimpPath, WusonObjThroughAssimpHasOurObjParsersTriangles) {
  const fs::path path = models / "OBJ" / "WusonOBJ.obj";
  REQUIRE_DEBIAN_MODEL(path);
  const MeshLoadResult ours = load_obj_file(path);
  const MeshLoadResult theirs = mesh_detail::load_with_assimp(path, MeshFormat::obj, "");
  ASSERT_TRUE(ours.ok()) << errors_of(ours);
  ASSERT_TRUE(theirs.ok()) << errors_of(theirs);
  EXPECT_EQ(theirs.mesh.indices.size(), 3732u);
  // assimp reads coordinates as float (its fast_atof, not always correctly rounded): within
  // 2 float ulps of the model's size.
  EXPECT_TRUE(same_triangles(ours.mesh, theirs.mesh, 3e-7));
  // assimp's reader makes a vertex per face corner and keeps them in face order.
  EXPECT_EQ(theirs.mesh.positions.size(), 3 * 3732u);
}

TEST(AssimpPath, WusonInObjPlyOffAndStlIsTheSameTriangles) {
  const fs::path obj = models / "OBJ" / "WusonOBJ.obj";
  REQUIRE_DEBIAN_MODEL(obj);
  const MeshLoadResult reference = load(obj);
  ASSERT_TRUE(reference.ok()) << errors_of(reference);
  ASSERT_EQ(reference.mesh.indices.size(), 3732u);
  for (const fs::path& file : {models / "PLY" / "Wuson.ply", models / "OFF" / "Wuson.off", models / "STL" / "Wuson.stl"}) {
    SCOPED_TRACE(file.string());
    REQUIRE_DEBIAN_MODEL(file);
    const MeshLoadResult r = load(file);
    ASSERT_TRUE(r.ok()) << errors_of(r);
    // The files print 6 decimals (PLY, OFF) or hold float32 (STL), as the OBJ does. Wuson.off
    // lists every face's corners the other way round (checked on the raw files too).
    EXPECT_TRUE(same_triangles(reference.mesh, r.mesh, 2e-6, file.extension() == ".off"));
    EXPECT_EQ(r.mesh.file, file);
  }
}

TEST(AssimpPath, PlyNormalsAreKeptStlFacetNormalsAreNot) {
  const fs::path ply = models / "PLY" / "Wuson.ply", stl = models / "STL" / "Wuson.stl";
  REQUIRE_DEBIAN_MODEL(ply);
  REQUIRE_DEBIAN_MODEL(stl);
  const MeshLoadResult p = load(ply), s = load(stl);
  ASSERT_TRUE(p.ok() && s.ok());
  ASSERT_EQ(p.mesh.normals.size(), p.mesh.positions.size());
  for (const Vec3& n : p.mesh.normals) ASSERT_NEAR(glm::length(n), 1.0, 1e-12);
  EXPECT_TRUE(s.mesh.normals.empty());
}

TEST(AssimpPath, SpiderStlAsciiAndBinaryAreTheSameTriangles) {
  const fs::path ascii = models / "STL" / "Spider_ascii.stl", binary = models / "STL" / "Spider_binary.stl";
  REQUIRE_DEBIAN_MODEL(ascii);
  REQUIRE_DEBIAN_MODEL(binary);
  const MeshLoadResult a = load(ascii), b = load(binary);
  ASSERT_TRUE(a.ok()) << errors_of(a);
  ASSERT_TRUE(b.ok()) << errors_of(b);
  EXPECT_GT(a.mesh.indices.size(), 1000u);
  EXPECT_TRUE(same_triangles(a.mesh, b.mesh, 1e-6));
}

TEST(AssimpPath, PlyPointCloudIsAnErrorThatSaysSo) {
  const fs::path path = models / "PLY" / "points.ply";
  REQUIRE_DEBIAN_MODEL(path);
  const MeshLoadResult r = load(path);
  ASSERT_EQ(r.errors.size(), 1u) << errors_of(r);
  EXPECT_EQ(r.errors[0].location, path.string());
  EXPECT_NE(r.errors[0].message.find("the PLY file has no triangles"), std::string::npos) << r.errors[0].message;
}

// A unit square as one quad (and a triangle) in PLY's three encodings: the same two + one
// triangles, the quad as the fan from its first corner, as the OBJ loader makes it.
TEST_F(TempDir, PlyAsciiAndBinaryOfBothEndiannessesGiveTheSameTriangles) {
  const float v[5][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}};
  const std::string header_end =
      "element vertex 5\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 2\nproperty list uchar int vertex_indices\nend_header\n";
  std::string ascii = "ply\nformat ascii 1.0\n" + header_end;
  for (const auto& p : v) ascii += std::to_string(p[0]) + " " + std::to_string(p[1]) + " " + std::to_string(p[2]) + "\n";
  ascii += "4 0 1 2 3\n3 0 1 4\n";
  std::vector<MeshLoadResult> results = {load(write("a.ply", ascii))};
  for (bool big : {false, true}) {
    std::string b = std::string("ply\nformat ") + (big ? "binary_big_endian" : "binary_little_endian") + " 1.0\n" + header_end;
    for (const auto& p : v)
      for (float c : p) b += bytes_of(c, big);
    b += bytes_of(std::uint8_t{4}, big);
    for (int i : {0, 1, 2, 3}) b += bytes_of(std::int32_t{i}, big);
    b += bytes_of(std::uint8_t{3}, big);
    for (int i : {0, 1, 4}) b += bytes_of(std::int32_t{i}, big);
    results.push_back(load(write(big ? "big.ply" : "little.ply", b)));
  }
  for (const MeshLoadResult& r : results) {
    ASSERT_TRUE(r.ok()) << errors_of(r);
    ASSERT_EQ(r.mesh.indices.size(), 3u);
    EXPECT_EQ(r.mesh.indices[0], glm::ivec3(0, 1, 2));
    EXPECT_EQ(r.mesh.indices[1], glm::ivec3(0, 2, 3));
    EXPECT_EQ(r.mesh.indices[2], glm::ivec3(0, 1, 4));
    EXPECT_EQ(r.mesh.positions[2], Vec3(1, 1, 0));
    EXPECT_TRUE(r.mesh.normals.empty());
  }
}

TEST_F(TempDir, StlAsciiAndBinaryGiveTheSameTriangle) {
  const fs::path ascii = write("a.stl",
                               "solid t\nfacet normal 0 0 0\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n"
                               "vertex 0 1 0\nendloop\nendfacet\nendsolid t\n");
  std::string b(80, ' ');
  b += bytes_of(std::uint32_t{1}, false);
  for (float c : {0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f}) b += bytes_of(c, false);
  b += std::string(2, '\0');
  const MeshLoadResult a = load(ascii), bin = load(write("b.stl", b));
  ASSERT_TRUE(a.ok()) << errors_of(a);
  ASSERT_TRUE(bin.ok()) << errors_of(bin);
  EXPECT_TRUE(same_triangles(a.mesh, bin.mesh, 0));
  ASSERT_EQ(a.mesh.indices.size(), 1u);
}

TEST_F(TempDir, OffPentagonBecomesTheFanFromItsFirstCorner) {
  const MeshLoadResult r = load(write("p.off", "OFF\n5 1 0\n0 0 0\n2 0 0\n3 1 0\n1 2 0\n-1 1 0\n5 0 1 2 3 4\n"));
  ASSERT_TRUE(r.ok()) << errors_of(r);
  ASSERT_EQ(r.mesh.indices.size(), 3u);
  EXPECT_EQ(r.mesh.indices[0], glm::ivec3(0, 1, 2));
  EXPECT_EQ(r.mesh.indices[1], glm::ivec3(0, 2, 3));
  EXPECT_EQ(r.mesh.indices[2], glm::ivec3(0, 3, 4));
}

// assimp clamps an OFF index out of range to the last vertex, and would keep the face: it is
// an error here, at its line. A PLY one is an error too (assimp keeps it, the builder refuses it).
TEST_F(TempDir, IndexOutOfRangeIsAnErrorNotAClampedTriangle) {
  const fs::path off = write("oor.off", "OFF\n# comment\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 2 3\n3 0 1 9\n");
  EXPECT_EQ(errors_of(load(off)), off.string() + ":9: error: face 1 refers to vertex 9, but the file has 4 vertices\n");
  const fs::path ply = write("oor.ply",
                             "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
                             "property float z\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n"
                             "0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 9\n3 0 2 3\n");
  EXPECT_EQ(errors_of(load(ply)), ply.string() + ": error: mesh 0: face 0 refers to vertex 9, but the mesh has 4 vertices\n");
}

// 30 faces out of range: the first kMaxReportedErrors (20) are reported, then the one cap line,
// as the OBJ and scene loaders do (CappedDiagnostics).
TEST_F(TempDir, ManyBadFacesAreCappedAtTwentyAndTheStopLine) {
  std::string off = "OFF\n3 30 0\n0 0 0\n1 0 0\n0 1 0\n", ply_faces;
  for (int f = 0; f < 30; ++f) {
    off += "3 0 1 " + std::to_string(3 + f) + "\n";
    ply_faces += "3 0 1 " + std::to_string(3 + f) + "\n";
  }
  const fs::path ply = write("many.ply",
                             "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                             "property float z\nelement face 30\nproperty list uchar int vertex_indices\nend_header\n"
                             "0 0 0\n1 0 0\n0 1 0\n" + ply_faces);
  for (const fs::path& path : {write("many.off", off), ply}) {
    const MeshLoadResult r = load(path);
    ASSERT_EQ(r.errors.size(), kMaxReportedErrors + 1) << errors_of(r);
    EXPECT_NE(r.errors[19].message.find("refers to vertex 22"), std::string::npos) << r.errors[19].message;
    EXPECT_EQ(r.errors.back().format(), path.string() + ": error: too many errors; stopping");
  }
}

// assimp 5.2's PLY reader never returns on a header without "end_header" (a fuzzer's find):
// the header is checked first, and the error names the line.
TEST_F(TempDir, PlyHeaderWithoutEndHeaderIsAnErrorNotAHang) {
  const std::string body = "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  const std::string header = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                             "property float z\nelement face 1\nproperty list uchar int vertex_indices\n";
  const std::string says = ": error: the PLY header has no \"end_header\" line (a PLY file is the line \"ply\", "
                           "header lines, \"end_header\", then the data)\n";
  const fs::path typo = write("typo.ply", header + "end_head\n" + body);
  EXPECT_EQ(errors_of(load(typo)), typo.string() + says);
  const fs::path cut = write("cut.ply", header);
  EXPECT_EQ(errors_of(load(cut)), cut.string() + says);
  const fs::path not_ply = write("not.ply", "solid x\n");
  EXPECT_EQ(errors_of(load(not_ply)), not_ply.string() + ":1: error: a PLY file starts with the line \"ply\"\n");
  // The same file with its end_header (and a line of no keyword in the header, as real files
  // have, and CRLF line ends) loads.
  std::string crlf = header + "Created by hand\nend_header\n" + body;
  for (std::size_t at = crlf.find('\n'); at != std::string::npos; at = crlf.find('\n', at + 2)) crlf.insert(at, "\r");
  const MeshLoadResult good = load(write("good.ply", crlf));
  ASSERT_TRUE(good.ok()) << errors_of(good);
  EXPECT_EQ(good.mesh.indices.size(), 1u);
}

TEST_F(TempDir, BrokenFilesAreErrorsNamingTheFileAndTheReader) {
  const fs::path path = write("broken.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nend_header\n1\n");
  const MeshLoadResult r = load(path);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.errors[0].location, path.string());
  const MeshLoadResult missing = load(dir / "nope.stl");
  ASSERT_EQ(missing.errors.size(), 1u);
  EXPECT_EQ(missing.errors[0].message.rfind("cannot read file: ", 0), 0u) << missing.errors[0].message;
}

// A file of 0 bytes is said to be empty, by phong, in every format but OBJ (whose empty file
// is one without faces): assimp said "Invalid parameters passed to ReadFileFromMemory()" (STL,
// OFF), tinygltf "JSON string too short" (glTF).
TEST_F(TempDir, EmptyFilesAreSaidToBeEmpty) {
  for (const char* name : {"empty.ply", "empty.stl", "empty.off", "empty.gltf", "empty.glb"}) {
    const fs::path path = write(name, "");
    const MeshLoadResult r = load(path);
    ASSERT_EQ(r.errors.size(), 1u) << name << ": " << errors_of(r);
    EXPECT_EQ(r.errors[0].location, path.string()) << name;
    EXPECT_EQ(r.errors[0].message,
              "is empty (0 bytes), so it holds no " + std::string(mesh_format_name(*mesh_format_of(path))) + " mesh")
        << name;
  }
}

// ----- glTF 2.0 -----

TEST(Gltf, BinaryEmbeddedAndExternalBuffersGiveTheSameBox) {
  const fs::path glb = models / "glTF2" / "BoxTextured-glTF-Binary" / "BoxTextured.glb";
  const fs::path embedded = models / "glTF2" / "BoxTextured-glTF-Embedded" / "BoxTextured.gltf";
  const fs::path external = models / "glTF2" / "BoxTextured-glTF" / "BoxTextured.gltf";
  for (const fs::path& p : {glb, embedded, external}) REQUIRE_DEBIAN_MODEL(p);
  const MeshLoadResult a = load(glb), b = load(embedded), c = load(external);
  ASSERT_TRUE(a.ok()) << errors_of(a);
  ASSERT_TRUE(b.ok()) << errors_of(b);
  ASSERT_TRUE(c.ok()) << errors_of(c);
  EXPECT_EQ(a.mesh.indices.size(), 12u);
  EXPECT_EQ(a.mesh.normals.size(), a.mesh.positions.size());
  EXPECT_TRUE(same_triangles(a.mesh, b.mesh, 0));
  EXPECT_TRUE(same_triangles(a.mesh, c.mesh, 0));
  // The box's node rotates it by −90° about x (its matrix in the file): the unit box stays a
  // unit box, centred at the origin.
  for (const Vec3& p : a.mesh.positions)
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(std::abs(p[k]), 0.5, 1e-6);
}

TEST(Gltf, NodeTransformsApplyAndAMeshPickedByNameIsInItsOwnCoordinates) {
  const fs::path path = models / "glTF2" / "2CylinderEngine-glTF-Binary" / "2CylinderEngine.glb";
  REQUIRE_DEBIAN_MODEL(path);
  const MeshLoadResult scene = load(path);
  ASSERT_TRUE(scene.ok()) << errors_of(scene);
  EXPECT_GT(scene.mesh.indices.size(), 100000u);
  const MeshLoadResult none = load(path, "no such mesh");
  ASSERT_EQ(none.errors.size(), 1u);
  EXPECT_EQ(none.errors[0].location, path.string() + "#/meshes");
  EXPECT_EQ(none.errors[0].message.rfind("no mesh is named \"no such mesh\" (the file's named meshes: ", 0), 0u)
      << none.errors[0].message;
}

TEST(Gltf, UnsupportedContentIsAnErrorAtItsElement) {
  struct Case {
    fs::path file;
    std::string pointer;
    std::string says;
  };
  const fs::path g = models / "glTF2";
  const Case cases[] = {
      {g / "draco" / "2CylinderEngine.gltf", "#/extensionsRequired/0",
       "the file requires KHR_draco_mesh_compression (compressed meshes), which phong does not decode"},
      {g / "glTF-Sample-Models" / "AnimatedMorphCube-glTF" / "AnimatedMorphCube.gltf", "#/meshes/0/primitives/0/targets",
       "morph targets are not supported"},
      {g / "glTF-Asset-Generator" / "Mesh_PrimitiveMode" / "Mesh_PrimitiveMode_00.gltf", "#/meshes/0/primitives/0/mode",
       "mode 0 (points)"},
      {g / "glTF-Asset-Generator" / "Mesh_PrimitiveMode" / "Mesh_PrimitiveMode_01.gltf", "#/meshes/0/primitives/0/mode",
       "mode 1 (lines)"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.file.string());
    REQUIRE_DEBIAN_MODEL(c.file);
    const MeshLoadResult r = load(c.file);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.errors[0].location, c.file.string() + c.pointer);
    EXPECT_NE(r.errors[0].message.find(c.says), std::string::npos) << r.errors[0].message;
  }
}

TEST(Gltf, StripsAndFansAreTriangles) {
  const fs::path g = models / "glTF2" / "glTF-Asset-Generator" / "Mesh_PrimitiveMode";
  for (const char* name : {"Mesh_PrimitiveMode_04.gltf", "Mesh_PrimitiveMode_05.gltf", "Mesh_PrimitiveMode_06.gltf"}) {
    SCOPED_TRACE(name);
    REQUIRE_DEBIAN_MODEL(g / name);
    const MeshLoadResult r = load(g / name);
    ASSERT_TRUE(r.ok()) << errors_of(r);
    EXPECT_EQ(r.mesh.indices.size(), 2u);
  }
}

// The package's broken glTF files: each an error at the file or the element, none a crash.
TEST(Gltf, BrokenFilesAreErrorsAtTheFileOrTheElement) {
  const fs::path g = models / "glTF2";
  struct Case {
    fs::path file;
    std::string location;  // after the file's path
    std::string says;      // the start of the first message
  };
  const Case cases[] = {
      {g / "MissingBin" / "BoxTextured.gltf", "",
       "the glTF reader (tinygltf) cannot read it: File not found : BoxTextured0.bin"},
      {g / "IndexOutOfRange" / "IndexOutOfRange.gltf", "#/meshes/0/primitives/0/indices",
       "1 of its 36 indices are out of range (the first: 255, element 0); POSITION has 24 vertices"},
      {g / "IndexOutOfRange" / "AllIndicesOutOfRange.gltf", "#/meshes/0/primitives/0/indices",
       "36 of its 36 indices are out of range"},
      {g / "BoxWithInfinites-glTF-Binary" / "BoxWithInfinites.glb", "#/accessors/2",
       "24 of its 24 POSITION values are not finite numbers (the first: vertex 0), in /meshes/0/primitives/0"},
      {g / "TestNoRootNode" / "NoScene.gltf", "#/scenes", "the file has no scene, so nothing to render by default"},
      // tinygltf reads a "primitives" that is not an array as none.
      {g / "wrongTypes" / "badArray.gltf", "", "the glTF file has no triangles: its scene holds no mesh primitive"},
      {g / "SchemaFailures" / "sceneWrongType.gltf", "", "the glTF reader (tinygltf) cannot read it: File not found"},
      {g / "RecursiveNodes" / "RecursiveNodes.gltf", "#/nodes/1/children/0", "node 0 is reached twice"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.file.string());
    REQUIRE_DEBIAN_MODEL(c.file);
    const MeshLoadResult r = load(c.file);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.errors[0].location.rfind(c.file.string() + c.location, 0), 0u) << errors_of(r);
    EXPECT_EQ(r.errors[0].message.rfind(c.says, 0), 0u) << errors_of(r);
  }
  // A wrong type where phong reads nothing (a material's normalTexture scale) does not matter.
  const fs::path bad_number = g / "wrongTypes" / "badNumber.gltf";
  REQUIRE_DEBIAN_MODEL(bad_number);
  EXPECT_TRUE(load(bad_number).ok());
}

using test::base64;

// One triangle with normals, used by two nodes: the scene has both instances, each moved by its
// node's (parent's and own) transform, normals by the inverse transpose; "mesh" picks the
// untransformed triangle.
TEST_F(TempDir, GeneratedGltfAppliesNodeTransformsToPositionsAndNormals) {
  std::string buffer;
  for (float c : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f}) buffer += bytes_of(c, false);
  for (float c : {1.f, 0.f, 1.f, 1.f, 0.f, 1.f, 1.f, 0.f, 1.f}) buffer += bytes_of(c, false);  // not unit, normalised
  const std::string gltf = R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0, 2]}],
    "nodes": [{"translation": [10, 0, 0], "children": [1]}, {"mesh": 0, "scale": [2, 1, 1]}, {"mesh": 0}],
    "meshes": [{"name": "tri", "primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1}}]}],
    "buffers": [{"byteLength": 72, "uri": "data:application/octet-stream;base64,)" + base64(buffer) + R"("}],
    "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36}, {"buffer": 0, "byteOffset": 36, "byteLength": 36}],
    "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]},
                  {"bufferView": 1, "componentType": 5126, "count": 3, "type": "VEC3"}]})";
  const fs::path path = write("t.gltf", gltf);
  const MeshLoadResult r = load(path);
  ASSERT_TRUE(r.ok()) << errors_of(r);
  ASSERT_EQ(r.mesh.indices.size(), 2u);
  ASSERT_EQ(r.mesh.positions.size(), 6u);
  // Node 0 → child 1: translate(10) · scale(2, 1, 1).
  EXPECT_EQ(r.mesh.positions[1], Vec3(12, 0, 0));
  EXPECT_EQ(r.mesh.positions[2], Vec3(10, 1, 0));
  // The normal (1, 0, 1) under scale (2, 1, 1): M^-T n = (0.5, 0, 1), normalised.
  const Vec3 expected = glm::normalize(Vec3(0.5, 0, 1));
  EXPECT_NEAR(glm::distance(r.mesh.normals[0], expected), 0.0, 1e-12);
  // Node 2: untransformed.
  EXPECT_EQ(r.mesh.positions[4], Vec3(1, 0, 0));
  EXPECT_NEAR(glm::distance(r.mesh.normals[4], glm::normalize(Vec3(1, 0, 1))), 0.0, 1e-12);
  const MeshLoadResult picked = load(path, "tri");
  ASSERT_TRUE(picked.ok()) << errors_of(picked);
  ASSERT_EQ(picked.mesh.indices.size(), 1u);
  EXPECT_EQ(picked.mesh.positions[1], Vec3(1, 0, 0));
}

// ----- normals -----

// Two triangles sharing the edge (0,0,0)–(0,0,1)... as split vertices (as STL stores them):
// the vertex at the origin gets normalize(α1·n1 + α2·n2), α the triangles' angles there.
TEST(SmoothNormals, AngleWeightedOverVerticesAtTheSamePosition) {
  Mesh m;
  // Triangle 1 in the plane z = 0 (normal +z), angle 90° at the origin.
  // Triangle 2 in the plane x = 0 (normal +x), angle 45° at the origin.
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 0}, {0, 1, 0}, {0, 1, 1}};
  m.indices = {{0, 1, 2}, {3, 4, 5}};
  smooth_normals(m);
  const double pi = std::acos(-1.0);
  const Vec3 origin = glm::normalize(pi / 2 * Vec3(0, 0, 1) + pi / 4 * Vec3(1, 0, 0));
  EXPECT_NEAR(glm::distance(m.normals[0], origin), 0, 1e-15);
  EXPECT_NEAR(glm::distance(m.normals[3], origin), 0, 1e-15);
  // (0,1,0) is in both: 45° in triangle 1, 90° in triangle 2 (between (0,-1,0) and (0,0,1)).
  const Vec3 shared = glm::normalize(pi / 4 * Vec3(0, 0, 1) + pi / 2 * Vec3(1, 0, 0));
  EXPECT_NEAR(glm::distance(m.normals[2], shared), 0, 1e-15);
  EXPECT_NEAR(glm::distance(m.normals[4], shared), 0, 1e-15);
  EXPECT_EQ(m.normals[1], Vec3(0, 0, 1));
  EXPECT_EQ(m.normals[5], Vec3(1, 0, 0));
  EXPECT_EQ(m.positions.size(), 6u);  // geometry untouched
}

class LoaderShading : public TempDir {
 protected:
  LoadResult scene(const std::string& object) {
    const fs::path path = write("s.json", R"({"format": "phong-scene", "version": 1,
      "materials": {"m": {}}, "objects": [)" + object + "]}");
    return load_scene_file(path);
  }
};

TEST_F(LoaderShading, FileFlatAndSmooth) {
  const fs::path ply = models / "PLY" / "Wuson.ply";
  REQUIRE_DEBIAN_MODEL(ply);
  const std::string file = R"("type": "mesh", "material": "m", "file": ")" + ply.string() + "\"";
  const LoadResult a = scene("{" + file + "}, {" + file + R"(, "shading": "flat"}, {)" + file +
                             R"(, "shading": "smooth"}, {)" + file + R"(, "shading": "file"})");
  ASSERT_TRUE(a.ok()) << format(a.errors);
  const auto& o = a.scene.objects;
  ASSERT_EQ(o.size(), 4u);
  const Mesh& file_normals = std::get<Mesh>(o[0].shape);
  EXPECT_EQ(file_normals.normals.size(), file_normals.positions.size());
  EXPECT_TRUE(std::get<Mesh>(o[1].shape).normals.empty());
  EXPECT_EQ(std::get<Mesh>(o[2].shape).normals.size(), file_normals.positions.size());
  EXPECT_NE(std::get<Mesh>(o[2].shape).normals, file_normals.normals);
  EXPECT_EQ(std::get<Mesh>(o[3].shape).normals, file_normals.normals);
  EXPECT_EQ(std::get<Mesh>(o[1].shape).indices, file_normals.indices);
}

TEST_F(LoaderShading, InlineMeshSmooth) {
  const LoadResult a = scene(R"({"type": "mesh", "material": "m", "shading": "smooth",
      "positions": [[0,0,0],[1,0,0],[0,1,0],[0,0,1]], "indices": [[0,1,2],[0,2,3]]})");
  ASSERT_TRUE(a.ok()) << format(a.errors);
  EXPECT_EQ(std::get<Mesh>(a.scene.objects[0].shape).normals.size(), 4u);
}

}  // namespace
}  // namespace phong
