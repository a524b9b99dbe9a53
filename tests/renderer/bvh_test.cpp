// The BVH returns exactly the brute-force closest hit and any-hit answer, on seeded random
// scenes and rays.
#include <random>

#include <gtest/gtest.h>

#include "renderer/trace.h"
#include "scene_builder.h"

namespace phong {
namespace {

Hit brute_force(const RenderPlan& plan, const Ray& ray, double t_min) {
  Hit best;
  for (std::size_t i = 0; i < plan.spheres.size(); ++i) {
    Hit h = best;
    if (intersect(plan.spheres[i], ray, t_min, h)) { best = h; best.kind = PrimKind::sphere; best.prim = static_cast<int>(i); }
  }
  for (std::size_t i = 0; i < plan.boxes.size(); ++i) {
    Hit h = best;
    if (intersect(plan.boxes[i], ray, t_min, h)) { best = h; best.kind = PrimKind::box; best.prim = static_cast<int>(i); }
  }
  for (std::size_t i = 0; i < plan.triangles.size(); ++i) {
    Hit h = best;
    if (intersect(plan.triangles[i], ray, t_min, h)) { best = h; best.kind = PrimKind::triangle; best.prim = static_cast<int>(i); }
  }
  return best;
}

Scene random_scene(std::mt19937_64& rng, int count) {
  std::uniform_real_distribution<double> pos(-10, 10), size(0.05, 1.5);
  Scene s;
  const int m = test::add_material(s, Color(1), 0.1, 0.6, 0, 1);
  for (int i = 0; i < count; ++i) {
    const Vec3 c(pos(rng), pos(rng), pos(rng));
    switch (i % 3) {
      case 0: test::add_sphere(s, c, size(rng), m); break;
      case 1: test::add_box(s, c, c + Vec3(size(rng), size(rng), size(rng)), m); break;
      default: {
        Triangle& t = test::add_object(s, s.triangles, ObjectKind::triangle, m);
        t.vertices[0] = c;
        t.vertices[1] = c + Vec3(size(rng), 0, size(rng));
        t.vertices[2] = c + Vec3(0, size(rng), size(rng));
      }
    }
  }
  return s;
}

TEST(Bvh, ClosestHitEqualsBruteForceOnRandomScenes) {
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int scene_index = 0; scene_index < 6; ++scene_index) {
    const Scene s = random_scene(rng, 20 + 150 * scene_index);
    const RenderPlan plan = compile(s, s.output);
    for (int r = 0; r < 3000; ++r) {
      const Ray ray{Vec3(u(rng), u(rng), u(rng)) * 15.0, glm::normalize(Vec3(u(rng), u(rng), u(rng)))};
      const Hit a = closest_hit(plan, ray, 1e-9), b = brute_force(plan, ray, 1e-9);
      ASSERT_EQ(a.found(), b.found()) << "scene " << scene_index << " ray " << r;
      if (!a.found()) continue;
      ASSERT_EQ(a.t, b.t) << "scene " << scene_index << " ray " << r;
      ASSERT_EQ(static_cast<int>(a.kind), static_cast<int>(b.kind));
      ASSERT_EQ(a.prim, b.prim);
      // Any-hit agrees: something lies before the closest hit + 1, nothing before 0.99·t.
      ASSERT_TRUE(occluded(plan, ray, 1e-9, a.t + 1, {}));
      ASSERT_FALSE(occluded(plan, ray, 1e-9, a.t * 0.99, {}));
    }
  }
}

TEST(Bvh, LeafOrderGeometryIsTheTrianglesOwn) {
  // compile() lists bvh_prims in leaf order (items[k] == k) and copies each triangle's p0,
  // e1, e2 to triangle_geometry[k]: the copy must be the triangle's, bit for bit.
  std::mt19937_64 rng(777);
  const Scene s = random_scene(rng, 600);
  const RenderPlan plan = compile(s, s.output);
  ASSERT_EQ(plan.bvh.items.size(), plan.bvh_prims.size());
  ASSERT_EQ(plan.triangle_geometry.size(), plan.bvh_prims.size());
  for (std::size_t k = 0; k < plan.bvh.items.size(); ++k) {
    ASSERT_EQ(plan.bvh.items[k], static_cast<std::int32_t>(k));
    const PrimRef& ref = plan.bvh_prims[k];
    if (ref.kind != PrimKind::triangle) continue;
    const TrianglePrim& t = plan.triangles[static_cast<std::size_t>(ref.index)];
    EXPECT_EQ(plan.triangle_geometry[k].p0, t.p0);
    EXPECT_EQ(plan.triangle_geometry[k].e1, t.e1);
    EXPECT_EQ(plan.triangle_geometry[k].e2, t.e2);
  }
}

}  // namespace
}  // namespace phong
