// The shading normal of a smooth mesh under its object's transform (docs/model.md, "Smooth
// normals"): POV-Ray's mesh2 blends the object-space unit vertex normals barycentrically, maps
// the blend by the inverse transpose of the transform's linear part and normalises,
//   N = normalize(M·ŝ),  ŝ = normalize((1−u−v)·N0 + u·N1 + v·N2),  M = (A⁻¹)ᵀ.
// Mapping and normalising each vertex normal first and blending in world space,
//   N_world = normalize((1−u−v)·ŵ0 + u·ŵ1 + v·ŵ2),  ŵi = normalize(M·Ni),
// is the same only when A is a similarity (then |M·Ni| is one number for all i); otherwise
// it weighs the corners by 1/|M·Ni| and shades differently. These tests pin the first.
#include <cmath>
#include <utility>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include "renderer/trace.h"
#include "scene_builder.h"

namespace phong {
namespace {

// Exact geometry in double: a few ULP of unit-sized values, amplified by at most the
// transform's condition number (8 here).
constexpr double kGeometry = 1e-12;
// Images are float32: a value near 1 carries ~6e-8 of rounding.
constexpr double kFloat = 1e-6;

// The transform x ↦ A·x + offset.
Mat4 affine(const glm::dmat3& a, const Vec3& offset) {
  Mat4 m(a);
  m[3] = glm::dvec4(offset, 1.0);
  return m;
}

// One face of the octahedron inscribed in the unit sphere, P0 = (0,1,0), P1 = (0,0,1),
// P2 = (1,0,0), with the sphere's normals Ni = Pi: three unit normals 90° apart, so the two
// blends differ by a clear margin under a non-similarity transform.
struct OctantMesh {
  Scene scene;
  const Vec3 p[3] = {{0, 1, 0}, {0, 0, 1}, {1, 0, 0}};
  const Vec3 n[3] = {{0, 1, 0}, {0, 0, 1}, {1, 0, 0}};
  Mat4 transform{1.0};

  OctantMesh(const Mat4& to_world, std::vector<Vec3> normals = {}) : transform(to_world) {
    const int m = test::add_material(scene, Color(1), 0, 1, 0, 1);
    if (normals.empty()) normals.assign(std::begin(n), std::end(n));
    test::add_mesh(scene, {p[0], p[1], p[2]}, normals, {{0, 1, 2}}, m);
    test::last_object(scene).transform = to_world;
  }
  Vec3 world(const Vec3& q) const { return Vec3(transform * glm::dvec4(q, 1.0)); }
  // The world point at barycentrics (u, v): (1−u−v)·W0 + u·W1 + v·W2, Wi = A·Pi + offset.
  Vec3 world_point(double u, double v) const {
    return (1 - u - v) * world(p[0]) + u * world(p[1]) + v * world(p[2]);
  }
  // The world face normal (outward: away from the origin, which A keeps inside).
  Vec3 world_face_normal() const {
    const Vec3 f = glm::normalize(glm::cross(world(p[1]) - world(p[0]), world(p[2]) - world(p[0])));
    return glm::dot(f, world(p[0]) - world(Vec3(0.0))) > 0 ? f : -f;
  }
  // A ray from outside onto the point at (u, v), against the face normal.
  Ray ray_onto(double u, double v) const {
    const Vec3 f = world_face_normal();
    return {world_point(u, v) + 2.0 * f, -f};
  }
};

Vec3 face_forward(const Vec3& n, const Vec3& d) { return glm::dot(n, d) > 0 ? -n : n; }

// The two candidate normals of the header at (u, v), for vertex normals n and M = (A⁻¹)ᵀ.
Vec3 object_space_blend(const Vec3 (&n)[3], const glm::dmat3& M, double u, double v) {
  return glm::normalize(M * glm::normalize((1 - u - v) * n[0] + u * n[1] + v * n[2]));
}
Vec3 world_space_blend(const Vec3 (&n)[3], const glm::dmat3& M, double u, double v) {
  const Vec3 w0 = glm::normalize(M * n[0]), w1 = glm::normalize(M * n[1]), w2 = glm::normalize(M * n[2]);
  return glm::normalize((1 - u - v) * w0 + u * w1 + v * w2);
}

// Checks the hit at (u, v) against normalize(M·ŝ) and that the world-space blend, which the
// renderer must not give, is at least `margin` away from it.
void expect_object_space_blend(const glm::dmat3& A, const glm::dmat3& M, const Vec3& offset, double margin) {
  OctantMesh o(affine(A, offset));
  // M is derived by hand in each caller; it must be A's inverse transpose.
  const glm::dmat3 check = glm::transpose(A) * M;
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) ASSERT_NEAR(check[c][r], c == r ? 1.0 : 0.0, 1e-15);

  const RenderPlan plan = compile(o.scene, o.scene.output);
  ASSERT_EQ(plan.of<TrianglePrim>().size(), 1u);
  const double u = 0.25, v = 0.35;
  const Ray ray = o.ray_onto(u, v);
  const Hit hit = closest_hit(plan, ray, 0);
  ASSERT_TRUE(hit.found());
  EXPECT_NEAR(hit.u, u, kGeometry);
  EXPECT_NEAR(hit.v, v, kGeometry);
  const Surface s = surface_at(plan, ray, hit);

  const Vec3 expected = face_forward(object_space_blend(o.n, M, u, v), ray.direction);
  const Vec3 old_rule = face_forward(world_space_blend(o.n, M, u, v), ray.direction);
  ASSERT_GT(glm::distance(expected, old_rule), margin) << "the case does not tell the two rules apart";
  EXPECT_NEAR(glm::distance(s.normal, expected), 0.0, kGeometry)
      << "normal (" << s.normal.x << ", " << s.normal.y << ", " << s.normal.z << "), expected (" << expected.x
      << ", " << expected.y << ", " << expected.z << ")";
  EXPECT_GT(glm::distance(s.normal, old_rule), margin) << "blended in world space";
  EXPECT_NEAR(glm::length(s.normal), 1.0, kGeometry);
}

TEST(MeshNormals, NonUniformScaleBlendsInObjectSpaceThenMapsByInverseTranspose) {
  // A = diag(1, 4, 0.5), so M = (A⁻¹)ᵀ = diag(1, 1/4, 2). At (u, v) = (0.25, 0.35):
  //   ŝ = normalize(0.4·(0,1,0) + 0.25·(0,0,1) + 0.35·(1,0,0)) = (0.35, 0.4, 0.25)/|·|,
  //   N = normalize(M·ŝ) ∝ (0.35, 0.1, 0.5) → (0.5659, 0.1617, 0.8085);
  // the world-space blend weighs the corners by 1/|M·Ni| = (4, 1/2, 1):
  //   ∝ 0.4·(0,1,0) + 0.25·(0,0,1) + 0.35·(1,0,0) → (0.5959, 0.6810, 0.4256),
  // 0.646 away. (A translation changes neither.)
  expect_object_space_blend(glm::dmat3(1, 0, 0, 0, 4, 0, 0, 0, 0.5), glm::dmat3(1, 0, 0, 0, 0.25, 0, 0, 0, 2),
                            {0.3, -0.2, 0.5}, 0.6);
}

TEST(MeshNormals, ShearBlendsInObjectSpaceThenMapsByInverseTranspose) {
  // The shear x' = x + 1.5·y: A = [[1, 1.5, 0], [0, 1, 0], [0, 0, 1]] (rows), so
  // A⁻¹ = [[1, −1.5, 0], [0, 1, 0], [0, 0, 1]] and M = (A⁻¹)ᵀ = [[1, 0, 0], [−1.5, 1, 0], [0, 0, 1]]:
  // M·(x, y, z) = (x, y − 1.5·x, z). At (0.25, 0.35), ŝ ∝ (0.35, 0.4, 0.25) as above:
  //   N ∝ (0.35, 0.4 − 0.525, 0.25) → (0.7814, −0.2791, 0.5581);
  // M·Ni = (0,1,0), (0,0,1), (1,−1.5,0), the last of length √3.25, so the world-space blend
  //   ∝ (0.35/√3.25, 0.4 − 0.525/√3.25, 0.25) → (0.5801, 0.3250, 0.7469), 0.664 away.
  // glm::dmat3 takes columns.
  expect_object_space_blend(glm::dmat3(1, 0, 0, 1.5, 1, 0, 0, 0, 1), glm::dmat3(1, -1.5, 0, 0, 1, 0, 0, 0, 1),
                            {0, 0, 0}, 0.6);
}

TEST(MeshNormals, NonUniformScaleShadesWithTheObjectSpaceBlend) {
  // The same hit as above, seen by the one camera ray, lit by a directional light along −N
  // of the object-space rule, Ip = Kd = O = 1: the diffuse term Ip·Kd·O·max(L·N, 0) is 1
  // where N is that rule's, and 1 − 0.646²/2 = 0.79 (the cosine of the 0.646 chord) with the
  // world-space rule's normal.
  const glm::dmat3 A(1, 0, 0, 0, 4, 0, 0, 0, 0.5), M(1, 0, 0, 0, 0.25, 0, 0, 0, 2);
  OctantMesh o(affine(A, {0, 0, 0}));
  const double u = 0.25, v = 0.35;
  const Ray ray = o.ray_onto(u, v);
  test::one_ray_camera(o.scene, ray.origin, ray.direction);
  const Vec3 N = face_forward(object_space_blend(o.n, M, u, v), ray.direction);
  test::add_directional_light(o.scene, -N, Color(1), false);
  const ImageLayers im = test::render_layers(o.scene);
  const double old_cos = glm::dot(N, face_forward(world_space_blend(o.n, M, u, v), ray.direction));
  ASSERT_LT(old_cos, 0.8);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(im.diffuse[static_cast<std::size_t>(c)], 1.0, kFloat);
}

TEST(MeshNormals, SimilarityTransformGivesTheWorldSpaceBlendToo) {
  // A = 2.5·R (R a rotation): M = R/2.5 and |M·Ni| = 1/2.5 for every i, so both rules give
  // normalize(R·ŝ). The renderer's normal is that, to rounding.
  const glm::dmat3 R = glm::dmat3(glm::rotate(Mat4(1.0), 0.7, glm::normalize(Vec3(1, 2, -0.5))));
  const glm::dmat3 A = 2.5 * R, M = R / 2.5;
  OctantMesh o(affine(A, {1, -3, 2}));
  const RenderPlan plan = compile(o.scene, o.scene.output);
  for (const auto& [u, v] : {std::pair{0.25, 0.35}, std::pair{0.6, 0.1}, std::pair{0.05, 0.9}}) {
    const Ray ray = o.ray_onto(u, v);
    const Hit hit = closest_hit(plan, ray, 0);
    ASSERT_TRUE(hit.found());
    const Surface s = surface_at(plan, ray, hit);
    const Vec3 blend = (1 - u - v) * o.n[0] + u * o.n[1] + v * o.n[2];
    const Vec3 rotated = face_forward(glm::normalize(R * blend), ray.direction);
    EXPECT_NEAR(glm::distance(s.normal, rotated), 0.0, kGeometry);
    const Vec3 old_rule = face_forward(world_space_blend(o.n, M, u, v), ray.direction);
    EXPECT_NEAR(glm::distance(old_rule, rotated), 0.0, kGeometry);
  }
}

TEST(MeshNormals, IdentityAndTranslationGiveTheObjectSpaceBlendBitForBit) {
  // A = I: M = I, and the renderer applies it as nothing, so the normal is ŝ = Σ/|Σ| itself,
  // computed from the hit's own barycentrics exactly as written here: equal to the last bit.
  for (const Vec3& offset : {Vec3(0, 0, 0), Vec3(0.5, -1.25, 3)}) {
    OctantMesh o(affine(glm::dmat3(1.0), offset));
    const RenderPlan plan = compile(o.scene, o.scene.output);
    ASSERT_EQ(plan.of<TrianglePrim>().size(), 1u);
    EXPECT_EQ(plan.store<TrianglePrim>().owners[0].normal_matrix, kUntransformedNormals);
    const Ray ray = o.ray_onto(0.25, 0.35);
    const Hit hit = closest_hit(plan, ray, 0);
    ASSERT_TRUE(hit.found());
    const Vec3 sum = (1 - hit.u - hit.v) * o.n[0] + hit.u * o.n[1] + hit.v * o.n[2];
    EXPECT_EQ(surface_at(plan, ray, hit).normal, face_forward(sum / glm::length(sum), ray.direction));
  }
}

TEST(MeshNormals, EqualObjectSpaceNormalsMakeAFlatTriangleUnderAnyTransform) {
  // POV-Ray's mesh2 decides flat or smooth on the object's own normals: three equal ones
  // (here (0,1,0), not the face's) give a flat triangle with the world face normal, not the
  // mapped vertex normal; three different ones stay smooth whatever A does to them.
  const glm::dmat3 A(1, 0, 0, 0, 4, 0, 0, 0, 0.5);
  OctantMesh flat(affine(A, {0, 0, 0}), {{0, 1, 0}, {0, 1, 0}, {0, 1, 0}});
  const RenderPlan plan = compile(flat.scene, flat.scene.output);
  ASSERT_EQ(plan.of<TrianglePrim>().size(), 1u);
  EXPECT_EQ(plan.store<TrianglePrim>().owners[0].normal_matrix, kFlatTriangle);
  const Ray ray = flat.ray_onto(0.25, 0.35);
  const Hit hit = closest_hit(plan, ray, 0);
  ASSERT_TRUE(hit.found());
  EXPECT_NEAR(glm::distance(surface_at(plan, ray, hit).normal, flat.world_face_normal()), 0.0, kGeometry);

  OctantMesh smooth(affine(A, {0, 0, 0}));
  const RenderPlan smooth_plan = compile(smooth.scene, smooth.scene.output);
  ASSERT_EQ(smooth_plan.of<TrianglePrim>().size(), 1u);
  EXPECT_GT(smooth_plan.store<TrianglePrim>().owners[0].normal_matrix, kUntransformedNormals);
}

}  // namespace
}  // namespace phong
