// Cylinders, cones and discs rendered by phong and by the real POV-Ray 3.7 from the export, and
// compared by the validation harness within its tolerances (docs/model.md, "How the comparison
// is judged"): every layer (ambient, each light and its terms, the image) must pass. Each shape
// is transformed (rotated, non-uniformly scaled or sheared, moved), and its POV-Ray id pass must
// show it on many samples, so that a shape POV-Ray did not draw cannot pass unseen. Skipped
// when POV-Ray is absent (a failure under CI=true).
#include <cmath>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "povexport/exporter.h"
#include "povray_runner.h"
#include "test_scenes.h"
#include "validation/harness.h"

namespace phong::pov {
namespace {

namespace fs = std::filesystem;

std::string test_name() { return ::testing::UnitTest::GetInstance()->current_test_info()->name(); }

// Rotation by `degrees` about the unit axis x (0), y (1) or z (2), as a column-vector matrix.
Mat4 rotation(int axis, double degrees) {
  const double a = degrees * M_PI / 180, c = std::cos(a), s = std::sin(a);
  const int i = (axis + 1) % 3, j = (axis + 2) % 3;
  Mat4 m(1.0);
  m[i][i] = c;
  m[i][j] = s;
  m[j][i] = -s;
  m[j][j] = c;
  return m;
}

Mat4 translation(const Vec3& t) {
  Mat4 m(1.0);
  m[3] = glm::dvec4(t, 1);
  return m;
}

// A 48×36 perspective view with 2×2 samples, a floor at y = −1.2, ambient light and two point
// lights with shadows (one of them attenuated by inverse_square, for a second light pass).
Scene stage() {
  Scene s;
  s.output = {48, 36, 2};
  s.camera.position = {0.6, 1.4, 5};
  s.camera.look_at = {0, 0, 0};
  s.camera.fov = 40;
  s.ambient = Color(0.3);
  s.background = {0.05, 0.05, 0.1};
  test::add_material(s, {0.7, 0.7, 0.65}, 0.2, 0.7, 0.1, 5);
  test::add_material(s, {0.9, 0.3, 0.2}, 0.1, 0.7, 0.5, 30);
  test::add_plane(s, {0, -1.2, 0}, {0, 1, 0}, 0);
  test::add_point_light(s, {3, 4, 4}, Color(0.8));
  test::add_point_light(s, {-3, 2, 3}, Color(6)).attenuation = InverseSquare{};
  return s;
}

// Validates `built` with the harness: it reads a placeholder scene file and replaces the
// loaded scene by `built` before rendering (the harness's `adjust`).
SceneReport validate_built(const Scene& built) {
  const fs::path dir = fs::temp_directory_path() / ("phong_kinds_render_" + test_name());
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path file = dir / (test_name() + ".json");
  std::ofstream(file) << R"({ "format": "phong-scene", "version": 1,
    "output": { "width": 4, "height": 4 },
    "materials": { "m": { "color": [1, 1, 1] } },
    "objects": [ { "type": "sphere", "radius": 1, "material": "m" } ] })";
  return validate_scene(file, {.report_dir = dir / "report", .threads = 1}, [&](Scene& s) {
    const fs::path source = s.source;
    s = built;
    s.source = source;
  });
}

void expect_passes(const SceneReport& r) {
  ASSERT_TRUE(r.error.empty()) << r.error;
  EXPECT_FALSE(r.comparisons.empty());
  for (const Comparison& c : r.comparisons) EXPECT_TRUE(c.passed) << c.name << ": max " << c.stats.max << " > " << c.tolerance;
  EXPECT_TRUE(r.passed);
}

// How many samples of POV-Ray's id pass show object k.
int povray_samples_of(const Scene& s, int k) {
  ExportOptions o;
  o.id_pass = true;
  const Export e = export_scene(s, o);
  EXPECT_TRUE(e.errors.empty()) << format(e.errors);
  const test::Renders r = test::render_passes(e, test_name());
  EXPECT_EQ(r.error, "");
  if (r.images.size() != e.passes.size()) return -1;
  const test::Image16& id = r.images.back();
  int n = 0;
  for (int y = 0; y < id.height; ++y)
    for (int x = 0; x < id.width; ++x) n += decode_object_id(id.at(x, y, 0), id.at(x, y, 1)) == k;
  return n;
}

TEST(KindsRender, TransformedClosedCylinderMatchesPhong) {
  PHONG_REQUIRE_POVRAY();
  // Axis along object z (so the export writes it with permuted axes), stretched 1.5× along x,
  // tilted 60° about x and 25° about y, moved up: caps, lateral surface, rim and its shadow.
  Scene s = stage();
  test::add_object(s, Cylinder{{0, 0, -0.9}, {0, 0, 0.9}, 0.55, false}, 1);
  Mat4 stretch(1.0);
  stretch[0][0] = 1.5;
  test::last_object(s).transform = translation({0, 0.1, 0}) * rotation(1, 25) * rotation(0, 60) * stretch;
  expect_passes(validate_built(s));
  EXPECT_GT(povray_samples_of(s, 1), 500) << "of 96×72";
}

TEST(KindsRender, TransformedOpenConeWithAPointMatchesPhong) {
  PHONG_REQUIRE_POVRAY();
  // Radius 0.9 at the base, 0 at the cap (its apex, which POV-Ray makes the bottom of its unit
  // cone), open: tipped 130° about x so that the camera looks into the open base and sees the
  // inside (two-sided, face-forwarded), sheared (x += 0.3·y).
  Scene s = stage();
  test::add_object(s, Cone{{0, -0.7, 0}, 0.9, {0, 0.8, 0}, 0, true}, 1);
  Mat4 shear(1.0);
  shear[1][0] = 0.3;
  test::last_object(s).transform = translation({0.1, 0.1, 0}) * shear * rotation(0, 130);
  expect_passes(validate_built(s));
  EXPECT_GT(povray_samples_of(s, 1), 500) << "of 96×72";
}

TEST(KindsRender, TransformedDiscWithAHoleMatchesPhong) {
  PHONG_REQUIRE_POVRAY();
  // Normal along object z (permuted axes in the export), outer radius 1.1, hole 0.45, squashed
  // to 0.7 along y and turned 35° about y; a sphere behind it shows through the hole, and the
  // disc shadows the floor.
  Scene s = stage();
  test::add_object(s, Disc{{0, 0, 0}, {0, 0, 1}, 1.1, 0.45}, 1);
  Mat4 squash(1.0);
  squash[1][1] = 0.7;
  test::last_object(s).transform = translation({0, 0.2, 0.5}) * rotation(1, 35) * squash;
  test::add_sphere(s, {0.1, 0.2, -1}, 0.5, 0);
  expect_passes(validate_built(s));
  EXPECT_GT(povray_samples_of(s, 1), 500) << "of 96×72";
  EXPECT_GT(povray_samples_of(s, 2), 20) << "the sphere behind the disc";
}

}  // namespace
}  // namespace phong::pov
