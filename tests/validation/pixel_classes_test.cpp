// classify_samples on scenes built so that one decision sits on a known side of one of
// POV-Ray's tolerances (docs/model.md, "POV-Ray 3.7 semantics"): each class appears exactly
// where the rule says and nowhere else. POV units = scene units here (scale 1).
#include <cmath>

#include <gtest/gtest.h>

#include "support/scene_builder.h"
#include "validation/pixel_classes.h"

namespace phong {
namespace {

using test::add_box;
using test::add_directional_light;
using test::add_material;
using test::add_mesh;
using test::add_plane;
using test::add_point_light;
using test::orthographic_camera;

constexpr PovTolerances kPov{};  // scale 1: POV-Ray's bands in scene units

// One pixel, one sample, seeing the wall x = 0 at the origin from the direction (1, 0, 1):
// the camera ray is (−1, 0, −1)/√2 through the origin. A light travelling along −x reaches the
// origin along L = +x (N·L = 1), so a shadow ray from the origin runs along the x axis, where
// the camera ray, at x = h, is already at z = h.
Scene wall_seen_obliquely() {
  Scene s;
  s.output = {1, 1, 1};
  s.camera = orthographic_camera({1, 0, 1}, {0, 0, 0}, 1e-6);
  s.ambient = Color(0);
  const int m = add_material(s, Color(1), 0, 1, 0, 1);
  add_plane(s, {0, 0, 0}, {1, 0, 0}, m);
  return s;
}

// A triangle in the plane x = h around the x axis, of half-size r in y and z (r < h, so the
// camera ray, at z = h there, passes beside it).
void add_occluder_triangle(std::vector<Vec3>& positions, std::vector<glm::ivec3>& indices, double h, double r) {
  const int base = static_cast<int>(positions.size());
  positions.insert(positions.end(), {{h, -r, -r}, {h, 2 * r, -r}, {h, -r, 2 * r}});
  indices.push_back({base, base + 1, base + 2});
}

std::uint8_t light_classes(const SampleClasses& c, int light) { return c.classes_for(0, light); }

TEST(PixelClasses, OccluderInsidePovRaysShadowBandIsShadowBand) {
  // POV-Ray counts occluders only at t > 1e-3: at h = 0.0009 phong is shadowed and POV-Ray
  // lit (the band); at h = 0.0011 both are shadowed (no class).
  for (const auto& [h, expected] : {std::pair{0.0009, true}, std::pair{0.0005, true}, std::pair{0.0011, false}}) {
    Scene s = wall_seen_obliquely();
    add_directional_light(s, {-1, 0, 0});
    std::vector<Vec3> p;
    std::vector<glm::ivec3> f;
    add_occluder_triangle(p, f, h, 0.3 * h);
    add_mesh(s, p, {}, f, 0);
    const SampleClasses c = classify_samples(s, kPov, 1);
    ASSERT_EQ(c.ids[0], 0) << "the camera must see the wall, not the occluder";
    EXPECT_EQ((light_classes(c, 0) & class_bit(PixelClass::shadow_band)) != 0, expected) << "h = " << h;
    EXPECT_EQ(c.primary[0], 0);
    EXPECT_EQ(light_classes(c, -1), 0) << "the ambient comparison does not depend on the light";
  }
}

TEST(PixelClasses, MeshWhoseNearestHitIsInTheBandCastsNoShadowInPovRay) {
  // A mesh with a triangle at h = 0.0005 (inside the band) and one at 0.5: POV-Ray's mesh
  // reports its nearest hit only, the shadow test rejects it, so that mesh shadows nothing
  // there (shadow_band). The same far triangle as a mesh of its own shadows in both (none).
  for (const bool one_mesh : {true, false}) {
    Scene s = wall_seen_obliquely();
    add_directional_light(s, {-1, 0, 0});
    std::vector<Vec3> p;
    std::vector<glm::ivec3> f;
    add_occluder_triangle(p, f, 0.0005, 0.0002);
    if (one_mesh) {
      add_occluder_triangle(p, f, 0.5, 0.1);
      add_mesh(s, p, {}, f, 0);
    } else {
      add_mesh(s, p, {}, f, 0);
      std::vector<Vec3> far;
      std::vector<glm::ivec3> ff;
      add_occluder_triangle(far, ff, 0.5, 0.1);
      add_mesh(s, far, {}, ff, 0);
    }
    const SampleClasses c = classify_samples(s, kPov, 1);
    ASSERT_EQ(c.ids[0], 0);
    EXPECT_EQ((light_classes(c, 0) & class_bit(PixelClass::shadow_band)) != 0, one_mesh) << "one mesh: " << one_mesh;
  }
}

TEST(PixelClasses, LightInTheSurfacesPlaneIsTerminator) {
  // L = (sin a, 0, cos a) against N = +x: N·L = sin a. POV-Ray skips the light below 1e-10,
  // phong only at 0: a = 1e-11 and 0 are in the band, 1e-9 is not.
  for (const auto& [a, expected] : {std::pair{1e-11, true}, std::pair{0.0, true}, std::pair{1e-9, false}}) {
    Scene s = wall_seen_obliquely();
    add_directional_light(s, {-std::sin(a), 0, -std::cos(a)});
    const SampleClasses c = classify_samples(s, kPov, 1);
    EXPECT_EQ(light_classes(c, 0), expected ? class_bit(PixelClass::terminator) : 0) << "a = " << a;
  }
}

TEST(PixelClasses, HitCloserThanPovRaysMinimumDepthIsNearCamera) {
  // POV-Ray drops primary hits at t < 1e-4.
  for (const auto& [d, expected] : {std::pair{5e-5, true}, std::pair{2e-4, false}}) {
    Scene s;
    s.output = {1, 1, 1};
    s.camera = orthographic_camera({d, 0, 0}, {0, 0, 0}, 1e-6);
    add_plane(s, {0, 0, 0}, {1, 0, 0}, add_material(s, Color(1), 0.5, 0.5, 0, 1));
    const SampleClasses c = classify_samples(s, kPov, 1);
    EXPECT_EQ(c.primary[0], expected ? class_bit(PixelClass::near_camera) : 0) << "d = " << d;
  }
}

TEST(PixelClasses, RayThroughABoxEdgeIsGrazingAndAFaceCentreIsNot) {
  // The ray (−1, 0, −1)/√2 from (2, 0, 2) meets the box [−1, 1]³ exactly on its edge x = z = 1,
  // where a float32 nudge picks the +x or the +z face (normals 90° apart). Straight at the
  // centre of the +x face nothing is ambiguous.
  for (const auto& [position, target, expected] :
       {std::tuple{Vec3(2, 0, 2), Vec3(1, 0, 1), true}, std::tuple{Vec3(2, 0, 0.5), Vec3(1, 0, 0.5), false}}) {
    Scene s;
    s.output = {1, 1, 1};
    s.camera = orthographic_camera(position, target, 1e-6);
    add_box(s, {-1, -1, -1}, {1, 1, 1}, add_material(s, Color(1), 0.5, 0.5, 0, 1));
    const SampleClasses c = classify_samples(s, kPov, 1);
    ASSERT_EQ(c.ids[0], 0);
    EXPECT_EQ(c.primary[0], expected ? class_bit(PixelClass::grazing) : 0);
  }
}

TEST(PixelClasses, PlainSceneHasNoClassAnywhere) {
  // A lit wall under an oblique light, far from every band: nothing is excluded.
  Scene s = wall_seen_obliquely();
  s.output = {8, 6, 2};
  s.camera = orthographic_camera({1, 0, 1}, {0, 0, 0}, 0.5);
  add_point_light(s, {2, 1, 0.5});
  const SampleClasses c = classify_samples(s, kPov, 2);
  for (std::size_t p = 0; p < c.primary.size(); ++p) EXPECT_EQ(c.classes_for(p, kAllLights), 0) << p;
  EXPECT_TRUE(c.per_light.empty());
}

TEST(PixelClasses, LargestSampleIsTheBrightestSampleNotThePixelAverage) {
  // One pixel, 2×2 samples on the wall x = 0, seen along −x: the samples are at y, z = ±0.25
  // (a view 1 unit high). An inverse-square light at h = 0.1 in front of the sample (0, .25, .25)
  // gives it Kd·O·Ip·(N·L)/h² = 1 · 1 · 0.0105 · 1 / 0.01 = 1.05, while its three neighbours
  // get far less (N·L/d² with d² ≥ 0.26), so the pixel's average is below 0.3 but the largest
  // sample, which POV-Ray renders as a pixel of its own, is 1.05.
  Scene s;
  s.output = {1, 1, 2};
  s.camera = orthographic_camera({1, 0, 0}, {0, 0, 0}, 1);
  s.ambient = Color(0);
  add_plane(s, {0, 0, 0}, {1, 0, 0}, add_material(s, Color(1), 0, 1, 0, 1));
  Light& l = add_point_light(s, {0.1, 0.25, 0.25}, Color(0.0105));
  l.attenuation = InverseSquare{};
  const SampleClasses c = classify_samples(s, kPov, 1);
  EXPECT_NEAR(c.max_sample, 1.05, 1e-12);
}

}  // namespace
}  // namespace phong
