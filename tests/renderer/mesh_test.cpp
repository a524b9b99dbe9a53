// Meshes: a generated sphere mesh with analytic vertex normals, and a real model nobody here
// wrote (Debian's assimp-testmodels spider.obj) with its own smooth normals: hits agree with a
// brute-force search, and the shading normal is the normalised barycentric blend of the file's
// unit normals, computed here independently from the loaded Mesh. Without assimp-testmodels the
// real-model test is skipped, except under CI=true, where that is a failure.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "renderer/trace.h"
#include "scene/loader.h"
#include "../support/requirements.h"
#include "scene_builder.h"

namespace phong {
namespace {

// A UV sphere of radius 1: `rings` × `segments` quads split into triangles, each vertex
// normal the exact sphere normal (= the position).
Mesh& add_uv_sphere(Scene& s, int rings, int segments, int material) {
  std::vector<Vec3> p;
  std::vector<glm::ivec3> f;
  for (int i = 0; i <= rings; ++i) {
    const double theta = M_PI * i / rings;
    for (int j = 0; j < segments; ++j) {
      const double phi = 2 * M_PI * j / segments;
      p.push_back({std::sin(theta) * std::cos(phi), std::cos(theta), std::sin(theta) * std::sin(phi)});
    }
  }
  for (int i = 0; i < rings; ++i)
    for (int j = 0; j < segments; ++j) {
      const int a = i * segments + j, b = i * segments + (j + 1) % segments;
      const int c = a + segments, d = b + segments;
      if (i > 0) f.push_back({a, b, c});
      if (i < rings - 1) f.push_back({b, d, c});
    }
  return test::add_mesh(s, p, p, f, material);
}

TEST(Mesh, SmoothSphereMeshShadesLikeTheSphereAtItsVertices) {
  Scene s;
  const int m = test::add_material(s, Color(1), 0, 1, 0, 1);
  add_uv_sphere(s, 24, 48, m);
  const RenderPlan plan = compile(s, s.output);
  // A ray straight down the y axis hits the pole vertex (0,1,0): normal exactly (0,1,0).
  const Ray down{{0, 5, 0}, {0, -1, 0}};
  const Hit h = closest_hit(plan, down, 0);
  ASSERT_TRUE(h.found());
  EXPECT_NEAR(h.t, 4.0, 1e-12);
  const Surface pole = surface_at(plan, down, h);
  EXPECT_NEAR(pole.normal.y, 1.0, 1e-12);
  // Everywhere else the interpolated normal is within the tessellation's angle of the true
  // normal at the hit point: chord angle π/24 between rings, so well under 0.2 rad.
  // Which rays must hit: every vertex is on the unit sphere, so the (convex) mesh lies inside
  // it and a ray at distance √(x² + y²) > 1 from the z axis misses; its facets are at least
  // cos(√2·π/48) ≈ 0.9957 from the centre (below), so one within 0.95 of the axis hits.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-0.9, 0.9);
  int must_hit = 0;
  for (int k = 0; k < 500; ++k) {
    const Ray r{{u(rng), u(rng), 5}, {0, 0, -1}};
    const double off_axis = std::hypot(r.origin.x, r.origin.y);
    const Hit hit = closest_hit(plan, r, 0);
    if (off_axis > 1) {
      EXPECT_FALSE(hit.found()) << "ray " << k << " passes " << off_axis << " from the axis";
      continue;
    }
    if (off_axis <= 0.95) {
      ++must_hit;
      ASSERT_TRUE(hit.found()) << "ray " << k << " passes " << off_axis << " from the axis";
    }
    if (!hit.found()) continue;
    const Surface surf = surface_at(plan, r, hit);
    EXPECT_NEAR(glm::length(surf.normal), 1.0, 1e-12);
    EXPECT_GT(glm::dot(surf.normal, glm::normalize(surf.point)), std::cos(0.2));
    // The flat facets lie inside the unit sphere; the deepest point of a facet is the middle of
    // a quad's diagonal, which spans at most √2·(π/24) of arc: radius ≥ cos(√2·π/48).
    EXPECT_LE(glm::length(surf.point), 1.0 + 1e-12);
    EXPECT_GE(glm::length(surf.point), std::cos(std::sqrt(2.0) * M_PI / 48) - 1e-12);
  }
  // The disc of radius 0.95 is 0.95²·π/1.8² ≈ 87 % of the square the rays start in.
  EXPECT_GT(must_hit, 400);
}

class RealModel : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::filesystem::path file = "/usr/share/assimp/models/OBJ/spider.obj";
    PHONG_REQUIRE(std::filesystem::exists(file), file << " (Debian's assimp-testmodels)");
    // A scene file beside the model is not needed: the loader resolves "file" against the
    // scene's folder, so hand it an absolute path.
    const std::string text = R"({ "format": "phong-scene", "version": 1,
      "materials": { "m": { "kd": 1 } },
      "objects": [ { "type": "mesh", "file": ")" + file.string() + R"(", "material": "m" } ] })";
    LoadResult loaded = load_scene_text(text, "spider-test.json");
    ASSERT_TRUE(loaded.ok()) << format(loaded.errors);
    scene_ = std::move(loaded.scene);
    ASSERT_EQ(scene_.objects.size(), 1u);
    ASSERT_NE(std::get_if<Mesh>(&scene_.objects[0].shape), nullptr);
    plan_ = compile(scene_, scene_.output);
  }
  Scene scene_;
  RenderPlan plan_;
};

TEST_F(RealModel, HitsEqualBruteForceAndNormalsAreTheFilesBlended) {
  const Mesh& mesh = std::get<Mesh>(scene_.objects[0].shape);
  ASSERT_FALSE(mesh.normals.empty());
  Aabb box;
  for (const Vec3& p : mesh.positions) box.grow(p);
  const Vec3 centre = box.center();
  const double size = glm::length(box.hi - box.lo);
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> u(-1, 1);
  int hits = 0, normals_checked = 0;
  for (int k = 0; k < 2000; ++k) {
    const Vec3 dir = glm::normalize(Vec3(u(rng), u(rng), u(rng)));
    const Vec3 target = centre + 0.3 * size * Vec3(u(rng), u(rng), u(rng));
    const Ray r{target - dir * size * 2.0, dir};
    const Hit h = closest_hit(plan_, r, 0);
    // Brute force over every triangle of the compiled mesh.
    Hit best;
    const std::vector<TrianglePrim>& triangles = plan_.of<TrianglePrim>();
    for (std::size_t i = 0; i < triangles.size(); ++i) {
      Hit t = best;
      if (intersect(geometry_of(plan_, triangles[i]), r, 0, t)) {
        best = t;
        best.prim = static_cast<int>(i);
      }
    }
    ASSERT_EQ(h.found(), best.found());
    if (!h.found()) continue;
    ++hits;
    ASSERT_EQ(h.t, best.t);
    // The mesh's face for this triangle: compiled triangles keep the mesh's face order when
    // no face is degenerate, so find the face by its vertices instead of by index.
    const TriangleGeom tri = geometry_of(plan_, triangles[static_cast<std::size_t>(h.prim)]);
    const Surface surf = surface_at(plan_, r, h);
    bool face_found = false;
    for (const glm::ivec3& f : mesh.indices) {
      if (mesh.positions[static_cast<std::size_t>(f.x)] != tri.p0) continue;
      const Vec3 p1 = mesh.positions[static_cast<std::size_t>(f.y)], p2 = mesh.positions[static_cast<std::size_t>(f.z)];
      if (p1 - tri.p0 != tri.e1 || p2 - tri.p0 != tri.e2) continue;
      const Vec3 n0 = mesh.normals[static_cast<std::size_t>(f.x)], n1 = mesh.normals[static_cast<std::size_t>(f.y)],
                 n2 = mesh.normals[static_cast<std::size_t>(f.z)];
      // Three identical normals: flat, with the face normal (POV-Ray's mesh2 rule).
      Vec3 n = n0 == n1 && n1 == n2 ? glm::normalize(glm::cross(tri.e1, tri.e2))
                                    : glm::normalize((1 - h.u - h.v) * n0 + h.u * n1 + h.v * n2);
      if (glm::dot(n, r.direction) > 0) n = -n;  // face-forwarded
      EXPECT_NEAR(glm::distance(n, surf.normal), 0.0, 1e-12);
      ++normals_checked;
      face_found = true;
      break;
    }
    ASSERT_TRUE(face_found) << "ray " << k << ": no face of the mesh has the hit triangle's corners";
    EXPECT_NEAR(glm::length(surf.normal), 1.0, 1e-12);
    EXPECT_LE(glm::dot(surf.normal, r.direction), 0.0);
  }
  EXPECT_GT(hits, 500);  // the rays aim at the model: most of them must hit it
  EXPECT_EQ(normals_checked, hits);  // every hit's normal was compared with the file's blend
}

// Triangles keep their material and object per owner (a mesh, or a lone triangle), not per
// triangle: every triangle must still find its own, with lone triangles and meshes, objects of
// other kinds between, and zero-area triangles (and a mesh made only of them) dropped.
TEST(Mesh, EveryTriangleFindsItsObjectsMaterial) {
  Scene s;
  const int m0 = test::add_material(s, Color(1, 0, 0), 0.1, 0.6, 0.3, 10);
  const int m1 = test::add_material(s, Color(0, 1, 0), 0.1, 0.6, 0.3, 10);
  const int m2 = test::add_material(s, Color(0, 0, 1), 0.1, 0.6, 0.3, 10);
  const std::vector<Vec3> quad = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  test::add_mesh(s, quad, {}, {{0, 1, 2}, {0, 0, 1}, {0, 2, 3}}, m1);     // object 0: 2 triangles
  test::add_triangle(s, {0, 0, 1}, {1, 0, 1}, {0, 1, 1}, m2);             // 1
  test::add_sphere(s, {5, 5, 5}, 1, m0);                                  // 2
  test::add_triangle(s, {0, 0, 2}, {1, 0, 2}, {2, 0, 2}, m1);             // 3: zero area
  test::add_mesh(s, quad, {}, {{0, 1, 1}, {2, 2, 2}}, m0);                // 4: zero area only
  test::add_triangle(s, {0, 0, 3}, {1, 0, 3}, {0, 1, 3}, m0);             // 5
  test::add_mesh(s, quad, {}, {{1, 2, 3}}, m2);                           // 6: 1 triangle
  // 7: a flat triangle (three equal normals) and a smooth one: two owners, one object.
  const std::vector<Vec3> quad4 = {{0, 0, 4}, {1, 0, 4}, {1, 1, 4}, {0, 1, 4}};
  const Vec3 up(0, 0, 1), tilted = glm::normalize(Vec3(1, 0, 1));
  test::add_mesh(s, quad4, {up, up, up, tilted}, {{0, 1, 2}, {0, 2, 3}}, m1);
  const RenderPlan plan = compile(s, s.output);
  const TriangleStore& store = plan.store<TrianglePrim>();
  // The plan's array is in BVH leaf order: find each triangle's object by its corners, which
  // differ between the kept triangles (z is the object's, and object 6's starts at x = 1).
  ASSERT_EQ(store.prims.size(), 7u);
  std::vector<int> seen;
  for (std::size_t i = 0; i < store.prims.size(); ++i) {
    const TriangleGeom g = geometry_of(plan, store.prims[i]);
    const int object = g.p0.z == 1 ? 1 : g.p0.z == 3 ? 5 : g.p0.z == 4 ? 7 : g.p0.x == 1 ? 6 : 0;
    const int material = object == 1 || object == 6 ? m2 : object == 5 ? m0 : m1;
    const PrimInfo& info = info_item(store, static_cast<int>(i));
    EXPECT_EQ(info.material, material) << "triangle " << i;
    EXPECT_EQ(info.object, object) << "triangle " << i;
    // Object 7's first face (e1 = (1, 0, 0)) has equal normals, its second does not.
    const std::int32_t matrix = store.owners[static_cast<std::size_t>(store.prims[i].owner)].normal_matrix;
    const bool smooth = object == 7 && g.e1.y == 1;
    EXPECT_EQ(matrix, smooth ? kUntransformedNormals : kFlatTriangle) << "triangle " << i;
    seen.push_back(object);
  }
  std::sort(seen.begin(), seen.end());
  EXPECT_EQ(seen, (std::vector<int>{0, 0, 1, 5, 6, 7, 7}));
  // One per object that kept a triangle, and object 7's flat and smooth triangles one each.
  EXPECT_EQ(store.owners.size(), 6u);
}

}  // namespace
}  // namespace phong
