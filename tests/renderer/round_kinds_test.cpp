// The round kinds (cylinder, cone, disc): intersection distances and outward normals derived
// by hand for grazing rays, rays starting inside, rays along the axis, rays through the rim,
// open and closed ends, the cone's apex and the disc's hole; the same answers under a rotation
// with a non-uniform scale, mapped; bounds; the shadow rule; and a rendered image against the
// closed-form shading.
#include <cmath>
#include <random>

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include "renderer/kinds.h"
#include "renderer/render_plan.h"
#include "renderer/shading.h"
#include "renderer/trace.h"
#include "scene_builder.h"

namespace phong {
namespace {

constexpr double kExact = 1e-12;  // a few rounding steps of the derivations below

Ray ray(Vec3 o, Vec3 d) { return {o, glm::normalize(d)}; }

// A plan of one object (material 0) with `transform`.
template <class S>
RenderPlan plan_of(const S& shape, const Mat4& transform = Mat4(1.0)) {
  Scene s;
  test::add_material(s, Color(1), 0, 1, 0, 1);
  test::add_object(s, shape, 0);
  test::last_object(s).transform = transform;
  return compile(s, s.output);
}

struct Seen {
  bool found = false;
  double t = 0;
  Vec3 outward{0.0};
  int face = -1;
};

Seen look(const RenderPlan& plan, const Ray& r, double t_min = 1e-9) {
  const Hit h = closest_hit(plan, r, t_min);
  if (!h.found()) return {};
  return {true, h.t, surface_at(plan, r, h).outward, h.face};
}

void expect_vec_near(const Vec3& a, const Vec3& b, double tol, const char* what) {
  EXPECT_NEAR(a.x, b.x, tol) << what;
  EXPECT_NEAR(a.y, b.y, tol) << what;
  EXPECT_NEAR(a.z, b.z, tol) << what;
}

// The unit cylinder of these tests: axis y from (0,0,0) to (0,2,0), radius 1.
Cylinder cylinder(bool open = false) { return {{0, 0, 0}, {0, 2, 0}, 1, open}; }

TEST(Cylinder, RayAtTheSideHitsAtDistanceMinusRadius) {
  // From z = 5 towards the axis at height 1: the side x² + z² = 1 at z = 1, t = 4, outward +z.
  const Seen s = look(plan_of(cylinder()), ray({0, 1, 5}, {0, 0, -1}));
  ASSERT_TRUE(s.found);
  EXPECT_NEAR(s.t, 4, kExact);
  EXPECT_EQ(s.face, kLateral);
  expect_vec_near(s.outward, {0, 0, 1}, kExact, "side normal");
}

TEST(Cylinder, GrazingRayTouchesTheSideAndAnOffsetRayMisses) {
  // Along x = 1 the ray is tangent to x² + z² = 1 at (1, 1, 0): a double root at t = 5, where
  // the outward normal is +x. At x = 1 + 1e-9 it misses.
  const RenderPlan plan = plan_of(cylinder());
  const Seen touch = look(plan, ray({1, 1, 5}, {0, 0, -1}));
  ASSERT_TRUE(touch.found);
  EXPECT_NEAR(touch.t, 5, 1e-7);  // a double root: √(rounding) of the discriminant
  expect_vec_near(touch.outward, {1, 0, 0}, 1e-7, "tangent normal");
  EXPECT_FALSE(look(plan, ray({1 + 1e-9, 1, 5}, {0, 0, -1})).found);
}

TEST(Cylinder, RayStartingInsideHitsTheWallItLeavesThrough) {
  // From the axis every horizontal direction exits at t = r = 1; upwards the top cap at 1.
  const RenderPlan plan = plan_of(cylinder());
  const Seen side = look(plan, ray({0, 1, 0}, {1, 0, 0}));
  ASSERT_TRUE(side.found);
  EXPECT_NEAR(side.t, 1, kExact);
  expect_vec_near(side.outward, {1, 0, 0}, kExact, "exit normal");
  const Seen up = look(plan, ray({0, 1, 0}, {0, 1, 0}));
  ASSERT_TRUE(up.found);
  EXPECT_NEAR(up.t, 1, kExact);
  EXPECT_EQ(up.face, kTopCap);
  expect_vec_near(up.outward, {0, 1, 0}, kExact, "cap normal");
}

TEST(Cylinder, RayAlongTheAxisInsideTheRadiusMeetsOnlyTheCaps) {
  // Down x = 0.5: the top disc y = 2 at t = 3 (outward +y), then, from inside, the base y = 0
  // at t = 2 more. Open, the same ray never meets the side (parallel to it): no hit at all.
  const RenderPlan closed = plan_of(cylinder());
  const Seen top = look(closed, ray({0.5, 5, 0}, {0, -1, 0}));
  ASSERT_TRUE(top.found);
  EXPECT_NEAR(top.t, 3, kExact);
  EXPECT_EQ(top.face, kTopCap);
  const Seen base = look(closed, ray({0.5, 1, 0}, {0, -1, 0}));
  ASSERT_TRUE(base.found);
  EXPECT_NEAR(base.t, 1, kExact);
  EXPECT_EQ(base.face, kBaseCap);
  expect_vec_near(base.outward, {0, -1, 0}, kExact, "base normal");
  EXPECT_FALSE(look(plan_of(cylinder(true)), ray({0.5, 5, 0}, {0, -1, 0})).found);
}

TEST(Cylinder, RayAlongTheAxisOutsideTheRadiusMisses) {
  EXPECT_FALSE(look(plan_of(cylinder()), ray({1.5, 5, 0}, {0, -1, 0})).found);
  EXPECT_FALSE(look(plan_of(cylinder(true)), ray({1.5, 5, 0}, {0, -1, 0})).found);
}

TEST(Cylinder, RayThroughTheRimHitsTheEdgeAndRaysBesideItTheirOwnFace) {
  const RenderPlan plan = plan_of(cylinder());
  // From (2, 3, 0) along (−1, −1, 0)/√2 the ray meets the rim point (1, 2, 0) at t = √2, where
  // side and cap meet: the hit is there, with one of their two normals.
  const Seen rim = look(plan, ray({2, 3, 0}, {-1, -1, 0}));
  ASSERT_TRUE(rim.found);
  EXPECT_NEAR(rim.t, std::sqrt(2.0), kExact);
  EXPECT_TRUE(glm::distance(rim.outward, Vec3(1, 0, 0)) < kExact || glm::distance(rim.outward, Vec3(0, 1, 0)) < kExact);
  // Just inside the rim from above: the cap (t = 3); just below it from the side: the side,
  // x = 1 at t = 4.
  const Seen cap = look(plan, ray({1 - 1e-9, 5, 0}, {0, -1, 0}));
  ASSERT_TRUE(cap.found);
  EXPECT_EQ(cap.face, kTopCap);
  EXPECT_NEAR(cap.t, 3, kExact);
  const Seen side = look(plan, ray({5, 2 - 1e-9, 0}, {-1, 0, 0}));
  ASSERT_TRUE(side.found);
  EXPECT_EQ(side.face, kLateral);
  EXPECT_NEAR(side.t, 4, kExact);
}

TEST(Cylinder, OpenEndsLetTheRayInToTheInnerWall) {
  // From (0, 3, 0) along (0.5, −1, 0)/√1.25: closed, the top disc y = 2 at x = 0.5, t = √1.25;
  // open, the ray passes the opening and meets the inner wall x = 1 at y = 1, t = 2·√1.25,
  // whose outward normal (away from the axis) is +x.
  const Ray r = ray({0, 3, 0}, {0.5, -1, 0});
  const Seen closed = look(plan_of(cylinder()), r);
  ASSERT_TRUE(closed.found);
  EXPECT_NEAR(closed.t, std::sqrt(1.25), kExact);
  const Seen open = look(plan_of(cylinder(true)), r);
  ASSERT_TRUE(open.found);
  EXPECT_NEAR(open.t, 2 * std::sqrt(1.25), kExact);
  expect_vec_near(open.outward, {1, 0, 0}, kExact, "inner wall");
}

// The cone of these tests: base (0,0,0) radius 1, apex (0,1,0) radius 0.
Cone cone(bool open = false, double cap_radius = 0) { return {{0, 0, 0}, 1, {0, 1, 0}, cap_radius, open}; }

TEST(Cone, SideHitAndNormal) {
  // At height 0.5 the radius is 1 − 0.5 = 0.5: from x = 5 along −x, t = 4.5. The side's
  // outward normal there: the gradient of √(x² + z²) − (1 − y), (1, 1, 0)/√2.
  const Seen s = look(plan_of(cone()), ray({5, 0.5, 0}, {-1, 0, 0}));
  ASSERT_TRUE(s.found);
  EXPECT_NEAR(s.t, 4.5, kExact);
  expect_vec_near(s.outward, glm::normalize(Vec3(1, 1, 0)), kExact, "cone normal");
}

TEST(Cone, RayDownTheAxisHitsTheApex) {
  // x = z = 0 meets x² + z² = (1 − y)² only at y = 1 (a double root): t = 4; the normal at
  // the apex is the axis, away from the cone.
  const Seen s = look(plan_of(cone()), ray({0, 5, 0}, {0, -1, 0}));
  ASSERT_TRUE(s.found);
  EXPECT_NEAR(s.t, 4, 1e-7);
  expect_vec_near(s.outward, {0, 1, 0}, kExact, "apex normal");
}

TEST(Cone, OnlyTheNappeBetweenTheEndsCounts) {
  // Above the apex the double cone x² + z² = (1 − y)² goes on (radius 1 at y = 2); the cone
  // ends at its apex, so a ray at y = 2 misses.
  EXPECT_FALSE(look(plan_of(cone()), ray({5, 2, 0}, {-1, 0, 0})).found);
}

TEST(Cone, BaseDiscClosedOrOpen) {
  // Up x = 0.2: closed, the base disc y = 0 at t = 5, outward −y; open, the ray enters and
  // meets the inner side where 1 − y = 0.2, y = 0.8: t = 5.8, outward (1, 1, 0)/√2.
  const Ray r = ray({0.2, -5, 0}, {0, 1, 0});
  const Seen closed = look(plan_of(cone()), r);
  ASSERT_TRUE(closed.found);
  EXPECT_NEAR(closed.t, 5, kExact);
  EXPECT_EQ(closed.face, kBaseCap);
  expect_vec_near(closed.outward, {0, -1, 0}, kExact, "base");
  const Seen open = look(plan_of(cone(true)), r);
  ASSERT_TRUE(open.found);
  EXPECT_NEAR(open.t, 5.8, kExact);
  expect_vec_near(open.outward, glm::normalize(Vec3(1, 1, 0)), kExact, "inner side");
}

TEST(Cone, FrustumAndAZeroRadiusAtTheBase) {
  // Radii 1 → 0.5 over height 1: at y = 0.5 the radius is 0.75, t = 5 − 0.75; the top disc
  // (radius 0.5) stops a ray down x = 0.4 at y = 1, t = 4.
  const RenderPlan frustum = plan_of(cone(false, 0.5));
  const Seen side = look(frustum, ray({5, 0.5, 0}, {-1, 0, 0}));
  ASSERT_TRUE(side.found);
  EXPECT_NEAR(side.t, 4.25, kExact);
  const Seen top = look(frustum, ray({0.4, 5, 0}, {0, -1, 0}));
  ASSERT_TRUE(top.found);
  EXPECT_EQ(top.face, kTopCap);
  EXPECT_NEAR(top.t, 4, kExact);
  // The apex at the base: base radius 0, cap radius 1 at y = 1. At y = 0.25 the radius is 0.25.
  const Seen inverted = look(plan_of(Cone{{0, 0, 0}, 0, {0, 1, 0}, 1, false}), ray({5, 0.25, 0}, {-1, 0, 0}));
  ASSERT_TRUE(inverted.found);
  EXPECT_NEAR(inverted.t, 4.75, kExact);
  expect_vec_near(inverted.outward, glm::normalize(Vec3(1, -1, 0)), kExact, "inverted cone");
}

TEST(Cone, GrazingRayTouchesTheSide) {
  // The plane z = 0.5·... simpler: a ray in the plane x = 0.5 along −z at height 0.5 is
  // tangent to the circle of radius 0.5 there: t = 5 from z = 5; at x = 0.5 + 1e-9 it misses.
  const RenderPlan plan = plan_of(cone());
  const Seen touch = look(plan, ray({0.5, 0.5, 5}, {0, 0, -1}));
  ASSERT_TRUE(touch.found);
  EXPECT_NEAR(touch.t, 5, 1e-7);
  EXPECT_FALSE(look(plan, ray({0.5 + 1e-9, 0.5, 5}, {0, 0, -1})).found);
}

// The disc of these tests: centre 0, normal +z, radius 2, hole 1.
Disc disc() { return {{0, 0, 0}, {0, 0, 1}, 2, 1}; }

TEST(Disc, HitsTheAnnulusIncludingBothCircles) {
  const RenderPlan plan = plan_of(disc());
  // Down −z from z = 5 at radius 1.5: t = 5, normal +z.
  const Seen s = look(plan, ray({1.5, 0, 5}, {0, 0, -1}));
  ASSERT_TRUE(s.found);
  EXPECT_NEAR(s.t, 5, kExact);
  expect_vec_near(s.outward, {0, 0, 1}, kExact, "disc normal");
  // At radius 1 exactly (the hole's circle) and 2 exactly (the rim): hits, both circles
  // belong to the disc; inside the hole and beyond the rim: misses.
  EXPECT_TRUE(look(plan, ray({1, 0, 5}, {0, 0, -1})).found);
  EXPECT_TRUE(look(plan, ray({0, 2, 5}, {0, 0, -1})).found);
  EXPECT_FALSE(look(plan, ray({1 - 1e-9, 0, 5}, {0, 0, -1})).found);
  EXPECT_FALSE(look(plan, ray({0.5, 0, 5}, {0, 0, -1})).found);
  EXPECT_FALSE(look(plan, ray({2 + 1e-9, 0, 5}, {0, 0, -1})).found);
}

TEST(Disc, EdgeOnRayMissesAndOneBehindIsNotReturned) {
  const RenderPlan plan = plan_of(disc());
  EXPECT_FALSE(look(plan, ray({-5, 1.5, 0}, {1, 0, 0})).found);  // in the disc's plane
  EXPECT_FALSE(look(plan, ray({1.5, 0, 5}, {0, 0, 1})).found);   // heading away
}

// ---- under a transform: the object-space answer, mapped ----------------------------------------

// M = T·R·S with a non-uniform S: an object-space ray (o, d) is the world ray (M·o, A·d/|A·d|),
// a hit at object distance t is at world distance t·|A·d|, and an object normal n is the world
// normal normalize(A⁻ᵀ·n).
struct Mapped {
  Mat4 m = glm::translate(Mat4(1.0), Vec3(3, -1, 2)) * glm::rotate(Mat4(1.0), 0.7, glm::normalize(Vec3(1, 2, 3))) *
           glm::scale(Mat4(1.0), Vec3(0.5, 3, 1.7));
  glm::dmat3 a = glm::dmat3(m);
  Ray world(const Vec3& o, const Vec3& d) const { return {Vec3(m * glm::dvec4(o, 1)), glm::normalize(a * d)}; }
  double t(const Vec3& d, double t_object) const { return t_object * glm::length(a * glm::normalize(d)); }
  Vec3 normal(const Vec3& n) const { return glm::normalize(glm::transpose(glm::inverse(a)) * n); }
};

TEST(Transform, RoundKindsUnderRotationAndNonUniformScaleAreTheObjectAnswerMapped) {
  const Mapped M;
  struct Case {
    const char* what;
    RenderPlan plan;
    Vec3 o, d;         // object-space ray (d need not be unit)
    double t;          // object-space distance along normalize(d)
    Vec3 n;            // object-space outward normal
  };
  const Case cases[] = {
      {"cylinder side", plan_of(cylinder(), M.m), {0, 1, 5}, {0, 0, -1}, 4, {0, 0, 1}},
      {"cylinder cap", plan_of(cylinder(), M.m), {0.5, 5, 0}, {0, -1, 0}, 3, {0, 1, 0}},
      {"open cylinder inner wall", plan_of(cylinder(true), M.m), {0, 3, 0}, {0.5, -1, 0}, 2 * std::sqrt(1.25), {1, 0, 0}},
      {"cone side", plan_of(cone(), M.m), {5, 0.5, 0}, {-1, 0, 0}, 4.5, {1, 1, 0}},
      {"cone base", plan_of(cone(), M.m), {0.2, -5, 0}, {0, 1, 0}, 5, {0, -1, 0}},
      {"disc", plan_of(disc(), M.m), {1.5, 0, 5}, {0, 0, -1}, 5, {0, 0, 1}},
  };
  for (const Case& c : cases) {
    const Seen s = look(c.plan, M.world(c.o, c.d));
    ASSERT_TRUE(s.found) << c.what;
    EXPECT_NEAR(s.t, M.t(c.d, c.t), 1e-11) << c.what;
    expect_vec_near(s.outward, M.normal(c.n), 1e-11, c.what);
  }
  // The disc's hole, mapped: inside it, a miss.
  EXPECT_FALSE(look(plan_of(disc(), M.m), M.world({0.5, 0, 5}, {0, 0, -1})).found);
}

// ---- bounds ------------------------------------------------------------------------------------

TEST(Bounds, AxisAlignedRoundKindsHaveTheirExactBox) {
  // The cylinder along y, radius 1, 0 ≤ y ≤ 2: [−1, 1] × [0, 2] × [−1, 1]; the disc in z = 0 of
  // radius 2: [−2, 2]² × {0}.
  const Aabb c = plan_of(cylinder()).bvh.bounds;
  expect_vec_near(c.lo, {-1, 0, -1}, kExact, "cylinder lo");
  expect_vec_near(c.hi, {1, 2, 1}, kExact, "cylinder hi");
  const Aabb d = plan_of(disc()).bvh.bounds;
  expect_vec_near(d.lo, {-2, -2, 0}, kExact, "disc lo");
  expect_vec_near(d.hi, {2, 2, 0}, kExact, "disc hi");
  // An oblique axis a: around each end disc r·√(1 − a_i²) on axis i.
  const Vec3 base(1, 2, 3), cap(2, 4, 5), a = glm::normalize(cap - base);
  const Aabb o = plan_of(Cylinder{base, cap, 0.5, false}).bvh.bounds;
  for (int i = 0; i < 3; ++i) {
    const double half = 0.5 * std::sqrt(1 - a[i] * a[i]);
    EXPECT_NEAR(o.lo[i], std::min(base[i], cap[i]) - half, kExact) << "axis " << i;
    EXPECT_NEAR(o.hi[i], std::max(base[i], cap[i]) + half, kExact) << "axis " << i;
  }
}

TEST(Bounds, ContainSampledSurfacePointsUnderRandomTransforms) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1, 1), pos(0.2, 2), turn(0, 6.28);
  for (int k = 0; k < 200; ++k) {
    const Vec3 base(u(rng), u(rng), u(rng)), cap = base + pos(rng) * glm::normalize(Vec3(u(rng), u(rng), u(rng)));
    const double r0 = pos(rng), r1 = k % 3 == 0 ? 0 : pos(rng);
    const Mat4 m = glm::rotate(Mat4(1.0), turn(rng), glm::normalize(Vec3(u(rng), u(rng), u(rng) + 2))) *
                   glm::scale(Mat4(1.0), Vec3(pos(rng), pos(rng), pos(rng)));
    const Cone shape{base, r0, cap, r1, false};
    const Aabb b = plan_of(shape, m).bvh.bounds;
    // Points of the side and of the rims: base + z·axis + ρ(z)·(cos θ·u + sin θ·v).
    const Vec3 axis = glm::normalize(cap - base);
    Vec3 pu, pv;
    perpendiculars(axis, pu, pv);
    const double h = glm::length(cap - base);
    for (int j = 0; j < 100; ++j) {
      const double z = j % 10 == 0 ? 0 : j % 10 == 1 ? h : (u(rng) + 1) / 2 * h, th = turn(rng);
      const double rho = r0 + (r1 - r0) * z / h;
      const Vec3 p = Vec3(m * glm::dvec4(base + z * axis + rho * (std::cos(th) * pu + std::sin(th) * pv), 1));
      for (int i = 0; i < 3; ++i) {
        EXPECT_GE(p[i], b.lo[i]) << "cone " << k << " point " << j;
        EXPECT_LE(p[i], b.hi[i]) << "cone " << k << " point " << j;
      }
    }
  }
}

// ---- the shadow rule -----------------------------------------------------------------------------

TEST(ShadowRule, LeavingOutwardsSkipsInwardsTestsTheFarWall) {
  const RenderPlan open = plan_of(cylinder(true));
  // A camera ray into the opening meets the inner wall x = 1 at (1, 1, 0) (as in
  // OpenEndsLetTheRayInToTheInnerWall). Towards a light across the tube, L = (−1, 0.2, 0)
  // normalised, the shadow ray leaves inwards (outward·L < 0): not skipped, and it meets the
  // far wall x = −1 at y = 1.4 < 2: shadowed.
  const Ray in = ray({0, 3, 0}, {0.5, -1, 0});
  const Hit h = closest_hit(open, in, 1e-9);
  ASSERT_TRUE(h.found());
  const Surface s = surface_at(open, in, h);
  const Vec3 across = glm::normalize(Vec3(-1, 0.2, 0));
  const ShadowOrigin inward = shadow_origin(h, s, across);
  EXPECT_FALSE(inward.skip);
  EXPECT_TRUE(occluded(open, {s.point, across}, open.epsilon, 100, inward));
  // Steeper, L = (−1, 1.5, 0): the far wall's height at x = −1 would be 4 > 2: over the rim, lit.
  const Vec3 over = glm::normalize(Vec3(-1, 1.5, 0));
  EXPECT_FALSE(occluded(open, {s.point, over}, open.epsilon, 100, shadow_origin(h, s, over)));
  // From the outer wall outwards: skipped, and nothing else is there.
  const Ray out = ray({5, 1, 0}, {-1, 0, 0});
  const Hit ho = closest_hit(open, out, 1e-9);
  ASSERT_TRUE(ho.found());
  const ShadowOrigin outward = shadow_origin(ho, surface_at(open, out, ho), glm::normalize(Vec3(1, 1, 0)));
  EXPECT_TRUE(outward.skip);
  // A disc is flat: always skipped, whichever side the light is on.
  const RenderPlan d = plan_of(disc());
  const Ray down = ray({1.5, 0, 5}, {0, 0, -1});
  const Hit hd = closest_hit(d, down, 1e-9);
  ASSERT_TRUE(hd.found());
  EXPECT_TRUE(shadow_origin(hd, surface_at(d, down, hd), Vec3(0, 0, -1)).skip);
  EXPECT_EQ(shadow_rule(kind_of<CylinderPrim>), ShadowRule::convex);
  EXPECT_EQ(shadow_rule(kind_of<ConePrim>), ShadowRule::convex);
  EXPECT_EQ(shadow_rule(kind_of<DiscPrim>), ShadowRule::flat);
}

// ---- a rendered image ----------------------------------------------------------------------------

TEST(RoundKindsImage, DiffuseMatchesTheClosedFormAtSampledPixels) {
  // Orthographic view along −z of a cylinder (axis y, radius 1, x ∈ [−4, −2]), a cone (base
  // radius 1 at y = −1, apex at y = 1, around x = 0) and a disc (normal +z, radius 1, hole
  // 0.3, at x = 3), lit by a directional light along −z (L = +z), Kd = 1, O = 1, no ambient.
  // At the ray through (x, y): cylinder N·L = √(1 − (x + 3)²); cone, ρ = (1 − y)/2, z = √(ρ² −
  // x²), N ∝ (x/ρ, 1/2, z/ρ), N·L = (z/ρ)/√1.25; disc N·L = 1 in the annulus.
  Scene s;
  s.output = {64, 24, 1};
  s.camera = test::orthographic_camera({0, 0, 10}, {0, 0, 0}, 3);
  s.ambient = Color(0);
  const int m = test::add_material(s, Color(1), 0, 1, 0, 1);
  test::add_object(s, Cylinder{{-3, -1.5, 0}, {-3, 1.5, 0}, 1, false}, m);
  test::add_object(s, Cone{{0, -1, 0}, 1, {0, 1, 0}, 0, false}, m);
  test::add_object(s, Disc{{3, 0, 0}, {0, 0, 1}, 1, 0.3}, m);
  test::add_directional_light(s, {0, 0, -1});
  const RenderPlan plan = compile(s, s.output);
  const ImageLayers im = render(plan, {.threads = 1, .layers = true});
  int checked[3] = {0, 0, 0};
  for (int j = 0; j < s.output.height; ++j)
    for (int i = 0; i < s.output.width; ++i) {
      const Ray r = camera_ray(plan.camera, (i + 0.5) / s.output.width, (j + 0.5) / s.output.height);
      const double x = r.origin.x, y = r.origin.y;
      double expected = -1;  // −1: not one of the checked regions
      int which = -1;
      if (std::abs(x + 3) < 0.95 && std::abs(y) < 1.4) {
        expected = std::sqrt(1 - (x + 3) * (x + 3)), which = 0;
      } else if (y > -0.95 && y < 0.9 && std::abs(x) < 0.95 * (1 - y) / 2) {
        const double rho = (1 - y) / 2, z = std::sqrt(rho * rho - x * x);
        expected = (z / rho) / std::sqrt(1.25), which = 1;
      } else {
        const double d = std::hypot(x - 3, y);
        if (d > 0.32 && d < 0.98) expected = 1, which = 2;
      }
      if (which < 0) continue;
      const std::size_t p = static_cast<std::size_t>(j) * static_cast<std::size_t>(s.output.width) + static_cast<std::size_t>(i);
      EXPECT_NEAR(im.diffuse[3 * p], expected, 1e-6) << "pixel (" << i << ", " << j << ")";
      EXPECT_EQ(im.id[p], static_cast<float>(which)) << "pixel (" << i << ", " << j << ")";
      ++checked[which];
    }
  for (int k = 0; k < 3; ++k) EXPECT_GT(checked[k], 20) << "object " << k << " barely in view";
}

}  // namespace
}  // namespace phong
