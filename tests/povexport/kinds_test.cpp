// Unit tests of the kinds table's rows for cylinders, cones and discs: the POV-Ray shape each is
// written as (numbers derived here by hand from the scene), the frame that keeps POV-Ray's own
// arithmetic from changing it, world bounds, distance bounds, checks and fidelity lines.
// No POV-Ray needed.
#include <cmath>
#include <string>
#include <type_traits>

#include <gtest/gtest.h>

#include "povexport/pov_model.h"
#include "test_scenes.h"

namespace phong::pov {
namespace {

// A 1×1 orthographic view from (0,0,−4) towards the origin, 2 units high: its corners
// (origin ± R/2 ± U/2 with |R| = |U| = 2) span x, y ∈ [−1, 1] at z = −4, which is part of the
// extent that decides the scale. One material, no lights.
Scene small_view() {
  Scene s;
  s.source = "kinds.json";
  s.output = {1, 1, 1};
  s.camera = test::orthographic_camera({0, 0, -4}, {0, 0, 0}, 2);
  test::add_material(s, Color(1), 0.1, 0.6, 0.2, 10);
  return s;
}

const PovObject& only_object(const PovScene& pov) {
  EXPECT_EQ(pov.objects.size(), 1u);
  return pov.objects.at(0);
}

PovScene scene_pass(const Scene& s, const ScenePlan& plan) {
  return build_pass(s, plan, {PassContent::Kind::scene, -1, TermSelection::all, 1.0});
}

Vec3 apply(const Mat4& m, const Vec3& p) { return Vec3(m * glm::dvec4(p, 1.0)); }

TEST(PovKinds, CylinderIsPovRaysCylinderWithLengthsTimesTheScaleAndItsMatrix) {
  // Cylinder (0,−1,0)–(0,1,0), radius 0.5, open, moved by (0.25, 0, 0): it spans x ∈ [−0.25,
  // 0.75], y ∈ [−1, 1], z ∈ [−0.5, 0.5]; with the view (x, y ∈ [−1, 1], z = −4) the extent is
  // 0.5 − (−4) = 4.5 along z, and 4.5·16 = 72 is the first power-of-two multiple in [64, 4096]
  // (4.5·8 = 36): scale 16. Lengths × 16; the matrix keeps its linear part, translation × 16.
  Scene s = small_view();
  test::add_object(s, Cylinder{{0, -1, 0}, {0, 1, 0}, 0.5, true}, 0);
  test::last_object(s).transform[3] = glm::dvec4(0.25, 0, 0, 1);
  const ScenePlan plan = plan_scene(s);
  ASSERT_TRUE(plan.errors.empty()) << format(plan.errors);
  ASSERT_EQ(plan.scale, 16);
  const PovScene pov = scene_pass(s, plan);
  const PovObject& o = only_object(pov);
  const auto& c = std::get<PovCylinder>(o.shape);
  EXPECT_EQ(c.base, Vec3(0, -16, 0));
  EXPECT_EQ(c.cap, Vec3(0, 16, 0));
  EXPECT_EQ(c.radius, 8);
  EXPECT_TRUE(c.open);
  ASSERT_TRUE(o.matrix.has_value());
  Mat4 expected(1.0);
  expected[3] = glm::dvec4(4, 0, 0, 1);
  EXPECT_EQ(*o.matrix, expected);
  EXPECT_EQ(o.texture, 0);
}

TEST(PovKinds, AxisAlongZIsWrittenWithPermutedAxesAndTheMatrixUndoesItExactly) {
  // POV-Ray would snap a unit axis with |z| > 1 − 1e-10 onto z; written (x, y, z) = object
  // (z, x, y) the axis (0,0,1) becomes (1,0,0). Cylinder (1,2,3)–(1,2,7), radius 1: x ∈ [0, 2],
  // y ∈ [1, 3], z ∈ [3, 7]; with the view the extent is 7 − (−4) = 11 along z, 11·8 = 88
  // (11·4 = 44): scale 8. Written base (3,1,2)·8 = (24,8,16), cap (56,8,16), radius 8. The matrix
  // maps written axis x to object z, y to x, z to y: columns e_z, e_x, e_y.
  Scene s = small_view();
  test::add_object(s, Cylinder{{1, 2, 3}, {1, 2, 7}, 1, false}, 0);
  const ScenePlan plan = plan_scene(s);
  ASSERT_EQ(plan.scale, 8);
  const PovScene pov = scene_pass(s, plan);
  const PovObject& o = only_object(pov);
  const auto& c = std::get<PovCylinder>(o.shape);
  EXPECT_EQ(c.base, Vec3(24, 8, 16));
  EXPECT_EQ(c.cap, Vec3(56, 8, 16));
  EXPECT_EQ(c.radius, 8);
  EXPECT_FALSE(c.open);
  ASSERT_TRUE(o.matrix.has_value());
  const Mat4& m = *o.matrix;
  EXPECT_EQ(m[0], glm::dvec4(0, 0, 1, 0));
  EXPECT_EQ(m[1], glm::dvec4(1, 0, 0, 0));
  EXPECT_EQ(m[2], glm::dvec4(0, 1, 0, 0));
  EXPECT_EQ(m[3], glm::dvec4(0, 0, 0, 1));
  // So POV-Ray's world points are the scene's × 8.
  EXPECT_EQ(apply(m, c.base), Vec3(8, 16, 24));
  EXPECT_EQ(apply(m, c.cap), Vec3(8, 16, 56));
}

TEST(PovKinds, PermutedFrameComposesWithTheObjectsTransform) {
  // A transform M with columns a, b, c and translation t: the written matrix is M × frame, i.e.
  // columns c, a, b (each exact) and t × scale. The disc (0,0,1) with normal (0,0,−1) is
  // written as centre (1,0,0)·s, normal (−1,0,0).
  Scene s = small_view();
  test::add_object(s, Disc{{0, 0, 1}, {0, 0, -1}, 1, 0.5}, 0);
  Mat4& t = test::last_object(s).transform;
  t[0] = glm::dvec4(0.5, 0.25, 0, 0);
  t[1] = glm::dvec4(0, 1, 0.125, 0);
  t[2] = glm::dvec4(0, 0, 2, 0);
  t[3] = glm::dvec4(0.5, 0, 0, 1);
  const ScenePlan plan = plan_scene(s);
  const double k = plan.scale;
  const PovScene pov = scene_pass(s, plan);
  const PovObject& o = only_object(pov);
  const auto& d = std::get<PovDisc>(o.shape);
  EXPECT_EQ(d.center, Vec3(k, 0, 0));
  EXPECT_EQ(d.normal, Vec3(-1, 0, 0));
  EXPECT_EQ(d.radius, k);
  EXPECT_EQ(d.hole_radius, 0.5 * k);
  ASSERT_TRUE(o.matrix.has_value());
  EXPECT_EQ((*o.matrix)[0], glm::dvec4(0, 0, 2, 0));
  EXPECT_EQ((*o.matrix)[1], glm::dvec4(0.5, 0.25, 0, 0));
  EXPECT_EQ((*o.matrix)[2], glm::dvec4(0, 1, 0.125, 0));
  EXPECT_EQ((*o.matrix)[3], glm::dvec4(0.5 * k, 0, 0, 1));
}

TEST(PovKinds, ConeWithAZeroRadiusIsWrittenAsGiven) {
  // Cone from (0,0,0), radius 0 (its apex), to (0,2,0), radius 1, open: it spans y ∈ [0, 2],
  // x, z ∈ [−1, 1]; with the view z ∈ [−4, 1], extent 5, 5·16 = 80 (5·8 = 40): scale 16.
  // POV-Ray's cone takes a zero radius at either end (it turns the cone so that the larger end is
  // its top), so the numbers are the scene's × 16 and there is no matrix (axis along y).
  Scene s = small_view();
  test::add_object(s, Cone{{0, 0, 0}, 0, {0, 2, 0}, 1, true}, 0);
  const ScenePlan plan = plan_scene(s);
  ASSERT_EQ(plan.scale, 16);
  const PovScene pov = scene_pass(s, plan);
  const PovObject& o = only_object(pov);
  const auto& c = std::get<PovCone>(o.shape);
  EXPECT_EQ(c.base, Vec3(0, 0, 0));
  EXPECT_EQ(c.base_radius, 0);
  EXPECT_EQ(c.cap, Vec3(0, 32, 0));
  EXPECT_EQ(c.cap_radius, 16);
  EXPECT_TRUE(c.open);
  EXPECT_FALSE(o.matrix.has_value());
}

TEST(PovKinds, DiscWithAHoleIsWrittenWithBothRadii) {
  // Disc about (0,0,1), normal (0,1,0), radius 1, hole 0.5: x ∈ [−1, 1], y = 0, z ∈ [0, 2];
  // with the view z ∈ [−4, 2], extent 6, 6·16 = 96 (6·8 = 48): scale 16.
  Scene s = small_view();
  test::add_object(s, Disc{{0, 0, 1}, {0, 1, 0}, 1, 0.5}, 0);
  const ScenePlan plan = plan_scene(s);
  ASSERT_EQ(plan.scale, 16);
  const PovScene pov = scene_pass(s, plan);
  const PovObject& o = only_object(pov);
  const auto& d = std::get<PovDisc>(o.shape);
  EXPECT_EQ(d.center, Vec3(0, 0, 16));
  EXPECT_EQ(d.normal, Vec3(0, 1, 0));
  EXPECT_EQ(d.radius, 16);
  EXPECT_EQ(d.hole_radius, 8);
  EXPECT_FALSE(o.matrix.has_value());
}

TEST(PovKinds, AxisTooShortForPovRayIsWrittenLargerAndTheMatrixShrinksItBack) {
  // POV-Ray rejects an axis below 1e-10 in the numbers written. Cylinder (0,0,0)–(0,1e-12,0),
  // radius 1: x, z ∈ [−1, 1], with the view the extent is 5 (z ∈ [−4, 1]): scale 16, so the
  // axis is 1.6e-11 POV units. The exporter writes it 2^e larger with 2^e·1.6e-11 >= 1e-7:
  // 2^e >= 6250, e = 13 (8192); the matrix is 2^-13 on the diagonal.
  Scene s = small_view();
  test::add_object(s, Cylinder{{0, 0, 0}, {0, 1e-12, 0}, 1, false}, 0);
  const ScenePlan plan = plan_scene(s);
  ASSERT_TRUE(plan.errors.empty()) << format(plan.errors);
  ASSERT_EQ(plan.scale, 16);
  const PovScene pov = scene_pass(s, plan);
  const PovObject& o = only_object(pov);
  const auto& c = std::get<PovCylinder>(o.shape);
  EXPECT_EQ(c.base, Vec3(0, 0, 0));
  EXPECT_EQ(c.cap, Vec3(0, 1e-12 * 16 * 8192, 0));
  EXPECT_EQ(c.radius, 16 * 8192);
  EXPECT_GE(glm::length(c.cap - c.base), 1e-10) << "POV-Ray's Compute_Cylinder_Data accepts it";
  ASSERT_TRUE(o.matrix.has_value());
  Mat4 shrink(1.0 / 8192);
  shrink[3][3] = 1;
  EXPECT_EQ(*o.matrix, shrink);
  EXPECT_EQ(apply(*o.matrix, c.cap), Vec3(0, 1e-12 * 16, 0));
}

bool has_approximation(const Fidelity& f, const std::string& what, const std::string& bound) {
  for (const Approximation& a : f.approximations)
    if (a.what.find(what) != std::string::npos && a.bound.find(bound) != std::string::npos) return true;
  return false;
}

TEST(PovKinds, ConeAlmostACylinderIsReportedAsPovRaysCylinder) {
  // Radii 1 and fl(1 + 1e-12) = 1 + 4504·2^-52 at scale 16: Δ = 16·4504·2^-52 = 1.6e-11 POV
  // units, below POV-Ray's 1e-10, so it draws a cylinder of radius 16 (its first radius): the
  // surface moves by Δ = 4504·2^-52 = 1.000088900582341e-12 scene units at most. The cone is
  // written as given (a larger copy would lose it to the float32 bounding box).
  Scene s = small_view();
  const double r1 = 1 + 1e-12;
  test::add_object(s, Cone{{0, -1, 0}, 1, {0, 1, 0}, r1, false}, 0);
  const ScenePlan plan = plan_scene(s);
  ASSERT_EQ(plan.scale, 16);
  const PovScene pov = scene_pass(s, plan);
  const auto& c = std::get<PovCone>(only_object(pov).shape);
  EXPECT_EQ(c.base_radius, 16);
  EXPECT_EQ(c.cap_radius, r1 * 16);
  EXPECT_FALSE(only_object(pov).matrix.has_value());
  EXPECT_EQ(r1 - 1, 4504 * 0x1p-52);
  EXPECT_TRUE(has_approximation(describe_fidelity(s, plan, 1), "POV-Ray draws a cylinder",
                                "moves by <= 1.000088900582341e-12 scene units"));
}

TEST(PovKinds, FrustumReportsPovRaysFloat32BoundingBox) {
  // Radii 1 and 0.5 over a length of 2: the apex lies 2·1/(1 − 0.5) = 4 from the large end, one
  // unit of POV-Ray's unit-cone z; its float32 box ends may move by 2^-24·4 = 2.384185791015625e-07.
  // A pointed cone (z from exactly 0) has no such line.
  Scene s = small_view();
  test::add_object(s, Cone{{0, -1, 0}, 1, {0, 1, 0}, 0.5, false}, 0);
  const Fidelity f = describe_fidelity(s, plan_scene(s), 1);
  EXPECT_TRUE(has_approximation(f, "bounding box of a frustum", "2^-24 x 4 = 2.384185791015625e-07 scene units"));
  Scene pointed = small_view();
  test::add_object(pointed, Cone{{0, -1, 0}, 1, {0, 1, 0}, 0, false}, 0);
  EXPECT_FALSE(has_approximation(describe_fidelity(pointed, plan_scene(pointed), 1), "bounding box of a frustum", ""));
}

TEST(PovKinds, AxisTooShortForPovRayIsAnErrorAtTheCap) {
  // An axis of 1e-320 (subnormal) would need 2^1036 to reach 1e-7, which would overflow the
  // radius's 16·2^1036: POV-Ray cannot take it.
  Scene s = small_view();
  test::add_object(s, Cylinder{{0, 0, 0}, {0, 1e-320, 0}, 1, false}, 0);
  const ScenePlan plan = plan_scene(s);
  ASSERT_EQ(plan.errors.size(), 1u) << format(plan.errors);
  EXPECT_EQ(plan.errors[0].location, "kinds.json#/objects/0/cap");
  EXPECT_NE(plan.errors[0].message.find("too short"), std::string::npos);
}

TEST(PovKinds, BoundsAreTheBoxesOfTheEndDiscs) {
  // An end disc of radius r about c with unit axis u, mapped by A: per world axis i,
  // ± r·sqrt(|A_i|² − (A_i·u)²) about A·c (A_i row i of A).
  // Cylinder (0,0,0)–(2,0,0), r 1, A = diag(1, 3, 1): u = x, rows (1,0,0) → 0, (0,3,0) → 3,
  // (0,0,1) → 1: x ∈ [0, 2], y ∈ [−3, 3], z ∈ [−1, 1].
  Object stretched{Cylinder{{0, 0, 0}, {2, 0, 0}, 1, false}, Mat4(1.0), 0, ""};
  stretched.transform[1][1] = 3;
  const Aabb a = object_bounds(stretched);
  EXPECT_EQ(a.lo, Vec3(0, -3, -1));
  EXPECT_EQ(a.hi, Vec3(2, 3, 1));
  // Tilted cylinder (0,0,0)–(1,1,0), r 1: u = (1,1,0)/√2, |e_i|² − u_i² = 1/2, 1/2, 1:
  // x, y ∈ [−√½, 1 + √½], z ∈ [−1, 1].
  const Aabb b = object_bounds(Object{Cylinder{{0, 0, 0}, {1, 1, 0}, 1, false}, Mat4(1.0), 0, ""});
  const double h = std::sqrt(0.5);
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR(b.lo[i], -h, 1e-15);
    EXPECT_NEAR(b.hi[i], 1 + h, 1e-15);
  }
  EXPECT_NEAR(b.lo.z, -1, 1e-15);
  EXPECT_NEAR(b.hi.z, 1, 1e-15);
  // Cone (0,0,0) r 1 to (0,2,0) r 0: the base disc x, z ∈ [−1, 1] and the apex: y ∈ [0, 2].
  const Aabb c = object_bounds(Object{Cone{{0, 0, 0}, 1, {0, 2, 0}, 0, false}, Mat4(1.0), 0, ""});
  EXPECT_EQ(c.lo, Vec3(-1, 0, -1));
  EXPECT_EQ(c.hi, Vec3(1, 2, 1));
  // Disc about (1,2,3), normal y, r 2, x stretched by 3: centre (3,2,3); rows (3,0,0) → 3·2 = 6,
  // (0,1,0) → 0, (0,0,1) → 2: x ∈ [−3, 9], y = 2, z ∈ [1, 5].
  Object disc{Disc{{1, 2, 3}, {0, 1, 0}, 2, 0}, Mat4(1.0), 0, ""};
  disc.transform[0][0] = 3;
  const Aabb d = object_bounds(disc);
  EXPECT_EQ(d.lo, Vec3(-3, 2, 1));
  EXPECT_EQ(d.hi, Vec3(9, 2, 5));
}

TEST(PovKinds, DistanceLowerBoundIsExactForUntransformedCylindersConesAndDiscs) {
  // Closed cylinder (0,0,0)–(0,2,0), r 1: (3,1,0) is 2 from the side; (0,5,0) 3 above the cap;
  // (2,4,0) nearest the rim point (1,2,0): √(1 + 4) = √5; (0,1.5,0) inside, 0.5 below the cap.
  const Object closed{Cylinder{{0, 0, 0}, {0, 2, 0}, 1, false}, Mat4(1.0), 0, ""};
  EXPECT_DOUBLE_EQ(distance_lower_bound(closed, {3, 1, 0}), 2);
  EXPECT_DOUBLE_EQ(distance_lower_bound(closed, {0, 5, 0}), 3);
  EXPECT_DOUBLE_EQ(distance_lower_bound(closed, {2, 4, 0}), std::sqrt(5.0));
  EXPECT_DOUBLE_EQ(distance_lower_bound(closed, {0, 1.5, 0}), 0.5);
  // Open: no cap, so from (0,5,0) the rim, √(1 + 9) = √10; from (0,1.5,0) the side, 1.
  const Object open{Cylinder{{0, 0, 0}, {0, 2, 0}, 1, true}, Mat4(1.0), 0, ""};
  EXPECT_DOUBLE_EQ(distance_lower_bound(open, {0, 5, 0}), std::sqrt(10.0));
  EXPECT_DOUBLE_EQ(distance_lower_bound(open, {0, 1.5, 0}), 1);
  // Cone (0,0,0) r 1 to apex (0,1,0): (0,2,0) is 1 from the apex; (0,0.5,0) is on the axis
  // inside, |0.5 + 0 − 1|/√2 from the side's line a + ρ = 1, nearer than the base (0.5).
  const Object cone{Cone{{0, 0, 0}, 1, {0, 1, 0}, 0, false}, Mat4(1.0), 0, ""};
  EXPECT_DOUBLE_EQ(distance_lower_bound(cone, {0, 2, 0}), 1);
  EXPECT_DOUBLE_EQ(distance_lower_bound(cone, {0, 0.5, 0}), 0.5 / std::sqrt(2.0));
  // Disc about the origin, normal z, r 2, hole 1: (0,0,3) nearest the hole's rim, √(9 + 1);
  // (1.5,0,2) right above the annulus, 2; (3,0,0) in its plane, 1 from the outer rim.
  const Object disc{Disc{{0, 0, 0}, {0, 0, 1}, 2, 1}, Mat4(1.0), 0, ""};
  EXPECT_DOUBLE_EQ(distance_lower_bound(disc, {0, 0, 3}), std::sqrt(10.0));
  EXPECT_DOUBLE_EQ(distance_lower_bound(disc, {1.5, 0, 2}), 2);
  EXPECT_DOUBLE_EQ(distance_lower_bound(disc, {3, 0, 0}), 1);
}

TEST(PovKinds, DistanceLowerBoundIsConservativeUnderTransforms) {
  // The cylinder above scaled by 2 along x: from (5,1,0) the true distance is 5 − 2 = 3; the
  // bound (object distance / ‖A⁻¹‖) may be smaller, never larger.
  Object o{Cylinder{{0, 0, 0}, {0, 2, 0}, 1, false}, Mat4(1.0), 0, ""};
  o.transform[0][0] = 2;
  const double d = distance_lower_bound(o, {5, 1, 0});
  EXPECT_GT(d, 0);
  EXPECT_LE(d, 3);
}

TEST(PovKinds, FidelityNamesEachObjectAndEachKindOnce) {
  Scene s = small_view();
  test::add_object(s, Cylinder{{0, -1, 0}, {0, 1, 0}, 0.5, false}, 0);
  test::add_object(s, Cylinder{{0, 0, -1}, {0, 0, 1}, 0.5, true}, 0);
  test::add_object(s, Disc{{0, 0, 0}, {0, 1, 0}, 1, 0.5}, 0);
  const Fidelity f = describe_fidelity(s, plan_scene(s), 1);
  const auto count = [](const auto& lines, const std::string& what) {
    int n = 0;
    for (const auto& l : lines) {
      if constexpr (std::is_same_v<std::decay_t<decltype(l)>, std::string>) n += l.find(what) != std::string::npos;
      else n += l.what.find(what) != std::string::npos;
    }
    return n;
  };
  EXPECT_EQ(count(f.exact, "object 0 (cylinder): POV-Ray's cylinder { base, cap, radius }"), 1);
  EXPECT_EQ(count(f.exact, "object 1 (cylinder): POV-Ray's cylinder { base, cap, radius open }"), 1);
  EXPECT_EQ(count(f.exact, "axes permuted"), 1) << "only object 1 lies along z";
  EXPECT_EQ(count(f.exact, "object 2 (disc): POV-Ray's disc { center, normal, radius, hole_radius }"), 1);
  EXPECT_EQ(count(f.approximations, "grazing rays on cylinders"), 1);
  EXPECT_EQ(count(f.approximations, "grazing rays on discs"), 1);
  EXPECT_EQ(count(f.approximations, "cone"), 0);
}

}  // namespace
}  // namespace phong::pov
