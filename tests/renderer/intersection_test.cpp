// Ray/primitive intersection, each against a distance derived by hand, including rays that
// graze, start inside, or run parallel to a plane; and the transforms.
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include "renderer/kinds.h"
#include "renderer/render_plan.h"
#include "renderer/trace.h"
#include "scene/loader.h"
#include "scene_builder.h"

namespace phong {
namespace {

// Exact geometry in double: the derivations below are exact up to a few rounding steps.
constexpr double kExact = 1e-12;

Ray ray(Vec3 o, Vec3 d) { return {o, glm::normalize(d)}; }

TEST(Sphere, RayThroughCentreHitsAtDistanceMinusRadius) {
  SpherePrim s;
  s.center = {0, 0, 0};
  s.radius = 2;
  Hit hit;
  // Origin 10 units from the centre, heading at it: first surface at 10 − 2 = 8.
  ASSERT_TRUE(intersect(s, ray({0, 0, 10}, {0, 0, -1}), 0, hit));
  EXPECT_NEAR(hit.t, 8.0, kExact);
}

TEST(Sphere, RayStartingInsideHitsTheFarSide) {
  SpherePrim s;
  s.radius = 2;
  Hit hit;
  // From the centre every direction exits at t = r = 2.
  ASSERT_TRUE(intersect(s, ray({0, 0, 0}, {1, 1, 0}), 1e-9, hit));
  EXPECT_NEAR(hit.t, 2.0, kExact);
}

TEST(Sphere, FarAwayRayKeepsPrecision) {
  SpherePrim s;
  s.center = {0, 0, 0};
  s.radius = 1e-3;
  Hit hit;
  // 1e6 units away a radius-1e-3 sphere: t = 1e6 − 1e-3. The naive b² − c discriminant
  // loses all its digits here; the closest-approach form does not.
  ASSERT_TRUE(intersect(s, ray({0, 0, 1e6}, {0, 0, -1}), 0, hit));
  EXPECT_NEAR(hit.t, 1e6 - 1e-3, 1e-9);
}

TEST(Sphere, GrazingRayTouchesAndOffsetRayMisses) {
  SpherePrim s;
  s.radius = 1;
  Hit touch, miss;
  // A ray along y = 1 is tangent at (0,1,0): its one root is t = 10 (origin at z = 10).
  ASSERT_TRUE(intersect(s, ray({0, 1, 10}, {0, 0, -1}), 0, touch));
  EXPECT_NEAR(touch.t, 10.0, 1e-6);
  EXPECT_FALSE(intersect(s, ray({0, 1 + 1e-9, 10}, {0, 0, -1}), 0, miss));
}

TEST(Plane, ObliqueRayHitsAtProjectedDistance) {
  PlanePrim p;
  p.point = {0, -1, 0};
  p.normal = {0, 1, 0};
  Hit hit;
  // From (0,1,0) along (1,-1,0)/√2 the height drops 2 units: t = 2√2.
  ASSERT_TRUE(intersect(p, ray({0, 1, 0}, {1, -1, 0}), 0, hit));
  EXPECT_NEAR(hit.t, 2 * std::sqrt(2.0), kExact);
}

TEST(Plane, ParallelRayMissesAboveAndWithinThePlane) {
  PlanePrim p;
  p.normal = {0, 1, 0};
  Hit above, inside;
  EXPECT_FALSE(intersect(p, ray({0, 1, 0}, {1, 0, 0}), 0, above));
  EXPECT_FALSE(intersect(p, ray({0, 0, 0}, {0, 0, 1}), 0, inside));
}

TEST(Plane, HitBehindTheOriginIsNotReturned) {
  PlanePrim p;
  p.normal = {0, 1, 0};
  Hit hit;
  EXPECT_FALSE(intersect(p, ray({0, 1, 0}, {0, 1, 0}), 0, hit));
}

TEST(Box, RayHitsNearFaceWithItsNormal) {
  BoxPrim b;
  b.lo = {-1, -1, -1};
  b.hi = {1, 1, 1};
  Hit hit;
  ASSERT_TRUE(intersect(b, ray({0.3, 0.2, 5}, {0, 0, -1}), 0, hit));
  EXPECT_NEAR(hit.t, 4.0, kExact);  // z from 5 to the face z = 1
  EXPECT_EQ(normal_at(b, hit.face), Vec3(0, 0, 1));
}

TEST(Box, RayStartingInsideHitsExitFace) {
  BoxPrim b;
  b.lo = {-1, -1, -1};
  b.hi = {1, 1, 1};
  Hit hit;
  ASSERT_TRUE(intersect(b, ray({0, 0, 0}, {1, 0, 0}), 1e-9, hit));
  EXPECT_NEAR(hit.t, 1.0, kExact);
  EXPECT_EQ(normal_at(b, hit.face), Vec3(1, 0, 0));
}

TEST(Box, RayParallelToAFaceOutsideTheSlabMisses) {
  BoxPrim b;
  b.lo = {-1, -1, -1};
  b.hi = {1, 1, 1};
  Hit hit;
  EXPECT_FALSE(intersect(b, ray({0, 1.5, 5}, {0, 0, -1}), 0, hit));
  // Along the face plane y = 1 exactly the ray touches the face: a hit at z = 1.
  Hit graze;
  ASSERT_TRUE(intersect(b, ray({0, 1, 5}, {0, 0, -1}), 0, graze));
  EXPECT_NEAR(graze.t, 4.0, kExact);
}

TEST(Triangle, HitInsideReportsBarycentrics) {
  TriangleGeom t;
  t.p0 = {0, 0, 0};
  t.e1 = {1, 0, 0};
  t.e2 = {0, 1, 0};
  Hit hit;
  // P = (0.25, 0.5, 0) = p0 + 0.25·e1 + 0.5·e2.
  ASSERT_TRUE(intersect(t, ray({0.25, 0.5, 3}, {0, 0, -1}), 0, hit));
  EXPECT_NEAR(hit.t, 3.0, kExact);
  EXPECT_NEAR(hit.u, 0.25, kExact);
  EXPECT_NEAR(hit.v, 0.5, kExact);
}

TEST(Triangle, PointOnSharedEdgeHitsBothNeighbours) {
  // Two triangles of the unit square sharing the diagonal x + y = 1.
  TriangleGeom a, b;
  a.p0 = {0, 0, 0};
  a.e1 = {1, 0, 0};
  a.e2 = {0, 1, 0};
  b.p0 = {1, 1, 0};
  b.e1 = {-1, 0, 0};
  b.e2 = {0, -1, 0};
  Hit ha, hb;
  const Ray r = ray({0.5, 0.5, 1}, {0, 0, -1});
  EXPECT_TRUE(intersect(a, r, 0, ha));
  EXPECT_TRUE(intersect(b, r, 0, hb));
}

TEST(Triangle, RayOutsideAndParallelMiss) {
  TriangleGeom t;
  t.p0 = {0, 0, 0};
  t.e1 = {1, 0, 0};
  t.e2 = {0, 1, 0};
  Hit outside, parallel;
  EXPECT_FALSE(intersect(t, ray({0.6, 0.6, 1}, {0, 0, -1}), 0, outside));
  EXPECT_FALSE(intersect(t, ray({0.1, 0.1, 0}, {1, 0, 0}), 0, parallel));
}

TEST(Transform, NonUniformScaleMakesAnEllipsoid) {
  Scene s;
  const int m = test::add_material(s, Color(1), 0.1, 0.6, 0, 1);
  test::add_sphere(s, {0, 0, 0}, 1, m);
  test::last_object(s).transform = glm::scale(Mat4(1.0), Vec3(1, 3, 1));  // semi-axes 1, 3, 1
  const RenderPlan plan = compile(s, s.output);
  ASSERT_EQ(plan.of<EllipsoidPrim>().size(), 1u);
  // Along −y from y = 10 the surface is at y = 3: t = 7.
  const Hit hit = closest_hit(plan, ray({0, 10, 0}, {0, -1, 0}), 0);
  ASSERT_TRUE(hit.found());
  EXPECT_NEAR(hit.t, 7.0, kExact);
  // At (1/√2, 3/√2, 0) the ellipsoid normal is ∝ (x/1², y/3², 0) = (1, 1/3, 0)/√2.
  const Ray r = ray({10, 3 / std::sqrt(2.0), 0}, {-1, 0, 0});
  const Hit h2 = closest_hit(plan, r, 0);
  ASSERT_TRUE(h2.found());
  const Surface surf = surface_at(plan, r, h2);
  const Vec3 expected = glm::normalize(Vec3(1, 1.0 / 3.0, 0));
  EXPECT_NEAR(surf.normal.x, expected.x, 1e-9);
  EXPECT_NEAR(surf.normal.y, expected.y, 1e-9);
}

TEST(Transform, RotatedTranslatedBoxIsHitWhereDerived) {
  Scene s;
  const int m = test::add_material(s, Color(1), 0.1, 0.6, 0, 1);
  test::add_box(s, {-1, -1, -1}, {1, 1, 1}, m);
  // Rotate 45° about z, then translate by (5, 0, 0): M = T·R. A ray along −x at y = 0
  // meets the rotated square's corner at x = 5 + √2.
  test::last_object(s).transform = glm::translate(Mat4(1.0), Vec3(5, 0, 0)) * glm::rotate(Mat4(1.0), glm::radians(45.0), Vec3(0, 0, 1));
  const RenderPlan plan = compile(s, s.output);
  ASSERT_EQ(plan.of<OrientedBoxPrim>().size(), 1u);
  const Hit hit = closest_hit(plan, ray({20, 0, 0.5}, {-1, 0, 0}), 0);
  ASSERT_TRUE(hit.found());
  EXPECT_NEAR(hit.t, 20 - (5 + std::sqrt(2.0)), kExact);
  // Slightly above the corner the face normal is the rotated +x face: (cos45, sin45, 0).
  const Ray r = ray({20, 0.1, 0.5}, {-1, 0, 0});
  const Hit h2 = closest_hit(plan, r, 0);
  ASSERT_TRUE(h2.found());
  const Surface surf = surface_at(plan, r, h2);
  EXPECT_NEAR(surf.normal.x, std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(surf.normal.y, std::sqrt(0.5), 1e-12);
}

TEST(Transform, SimilarityKeepsSphereExact) {
  Scene s;
  const int m = test::add_material(s, Color(1), 0.1, 0.6, 0, 1);
  test::add_sphere(s, {1, 0, 0}, 1, m);
  // Scale 2 then rotate 90° about y then translate (0, 0, -3): centre (1,0,0) → (2,0,0) →
  // (0,0,-2) → (0,0,-5); radius 2.
  test::last_object(s).transform = glm::translate(Mat4(1.0), Vec3(0, 0, -3)) * glm::rotate(Mat4(1.0), glm::radians(90.0), Vec3(0, 1, 0)) *
                 glm::scale(Mat4(1.0), Vec3(2));
  const RenderPlan plan = compile(s, s.output);
  ASSERT_EQ(plan.of<SpherePrim>().size(), 1u);
  EXPECT_NEAR(plan.of<SpherePrim>()[0].center.z, -5, 1e-12);
  EXPECT_NEAR(plan.of<SpherePrim>()[0].radius, 2, 1e-12);
}

TEST(Transform, TransformedPlaneKeepsUnitNormal) {
  Scene s;
  const int m = test::add_material(s, Color(1), 0.1, 0.6, 0, 1);
  test::add_plane(s, {0, 0, 0}, {0, 1, 0}, m);
  // Non-uniform scale (1, 2, 1) then translate up by 1: the plane y = 0 becomes y = 1.
  test::last_object(s).transform = glm::translate(Mat4(1.0), Vec3(0, 1, 0)) * glm::scale(Mat4(1.0), Vec3(1, 2, 1));
  const RenderPlan plan = compile(s, s.output);
  const Hit hit = closest_hit(plan, ray({0, 5, 0}, {0, -1, 0}), 0);
  ASSERT_TRUE(hit.found());
  EXPECT_NEAR(hit.t, 4.0, kExact);
  EXPECT_NEAR(glm::length(plan.of<PlanePrim>()[0].normal), 1.0, kExact);
}

// The loader's largest radius (kMaxRadius) keeps every kind that has one in the image: a ray
// from 3 radii away meets its near face, at z = 0, 3 radii on. (At a radius of 1e300, which the
// loader refuses, r² is +inf and this ray misses the sphere, the cylinder and the cone.)
TEST(LargestRadius, EveryKindWithARadiusIsHitAtTheLoadersLimit) {
  const double r = kMaxRadius;
  const auto hit_at_3r = [&](const auto& shape, double x, const char* what) {
    Scene s;
    test::add_material(s, Color(1), 0, 1, 0, 1);
    test::add_object(s, shape, 0);
    const Hit h = closest_hit(compile(s, s.output), ray({x, 0, 3 * r}, {0, 0, -1}), 1e-9 * r);
    ASSERT_TRUE(h.found()) << what;
    EXPECT_NEAR(h.t, 3 * r, 1e-12 * r) << what;
  };
  hit_at_3r(Sphere{{0, 0, -r}, r}, 0, "sphere");
  hit_at_3r(Cylinder{{0, 0, -r}, {0, 0, 0}, r, false}, 0, "cylinder");
  hit_at_3r(Cone{{0, 0, -r}, r, {0, 0, 0}, r / 2, false}, 0, "cone");
  hit_at_3r(Disc{{0, 0, 0}, {0, 0, 1}, r, r / 2}, 0.75 * r, "disc (beside its hole)");
}

}  // namespace
}  // namespace phong
