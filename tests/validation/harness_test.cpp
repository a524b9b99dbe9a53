// The harness end to end on small scenes: a scene that matches passes with every layer
// compared; a broken POV-Ray is a clear error with its log; a declared tolerance is used.
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "../support/requirements.h"
#include "validation/harness.h"
#include "validation/povray_runner.h"

namespace phong {
namespace {

namespace fs = std::filesystem;

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("phong_harness_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// A 16×12 sphere-and-plane scene with two lights (one windowed, so the export needs passes).
fs::path write_scene(const fs::path& dir, const std::string& extra = "") {
  const fs::path p = dir / "small.json";
  std::ofstream(p) << R"({ "format": "phong-scene", "version": 1,
    "output": { "width": 16, "height": 12 },
    "camera": { "position": [0, 1, 5], "look_at": [0, 0, 0], "fov": 40 },
    "materials": { "m": { "color": [0.8, 0.4, 0.2], "ka": 0.1, "kd": 0.7, "ks": 0.4, "n": 20 } },
    "lights": [ { "type": "point", "position": [3, 4, 3] },
                { "type": "point", "position": [-2, 2, 2], "intensity": [0.3, 0.3, 0.3],
                  "attenuation": { "model": "windowed", "radius": 8 } } ],
    "objects": [ { "type": "sphere", "radius": 1, "material": "m" },
                 { "type": "plane", "point": [0, -1, 0], "normal": [0, 1, 0], "material": "m" } ])"
                    << extra << "}";
  return p;
}

bool povray_available() { return !find_povray().empty(); }

#define REQUIRE_POVRAY() PHONG_REQUIRE(povray_available(), "POV-Ray (Debian package povray)")

TEST(Harness, MatchingSceneComparesEveryLayerAndPasses) {
  REQUIRE_POVRAY();
  const fs::path dir = temp_dir("match");
  const SceneReport r = validate_scene(write_scene(dir), {.report_dir = dir / "report", .threads = 1});
  ASSERT_TRUE(r.error.empty()) << r.error;
  // ambient, 2 lights × (whole, diffuse, specular), image.
  ASSERT_EQ(r.comparisons.size(), 8u);
  for (const Comparison& c : r.comparisons) {
    EXPECT_TRUE(c.passed) << c.name << " max " << c.stats.max;
    EXPECT_LE(c.stats.max, c.tolerance);
    EXPECT_GT(c.stats.pixels, 0);
  }
  EXPECT_TRUE(r.passed);
  EXPECT_TRUE(write_reports({r}, {.report_dir = dir / "report"}).empty());
  for (const char* f : {"phong.png", "povray.png", "heatmap.png", "report.json", "report.md"})
    EXPECT_TRUE(fs::exists(dir / "report" / "small" / f)) << f;
  EXPECT_TRUE(fs::exists(dir / "report" / "index.md"));
}

TEST(Harness, DeclaredToleranceReplacesTheDerivedOne) {
  REQUIRE_POVRAY();
  const fs::path dir = temp_dir("declared");
  const SceneReport r = validate_scene(
      write_scene(dir, R"(, "validation": { "tolerance_lsb": 7, "reason": "a test of the mechanism" })"),
      {.report_dir = dir / "report", .threads = 1});
  ASSERT_TRUE(r.error.empty()) << r.error;
  ASSERT_FALSE(r.comparisons.empty());
  EXPECT_EQ(r.comparisons[0].tolerance, 7.0);
  EXPECT_NE(r.comparisons[0].tolerance_reason.find("a test of the mechanism"), std::string::npos);
}

TEST(Harness, FailingPovRayIsAClearErrorWithItsLog) {
  const fs::path dir = temp_dir("broken");
  // A stand-in "povray" that prints a message and fails.
  const fs::path fake = dir / "povray";
  std::ofstream(fake) << "#!/bin/sh\necho 'Parse Error: this is not POV-Ray'\nexit 3\n";
  fs::permissions(fake, fs::perms::owner_all);
  ::setenv("PHONG_POVRAY", fake.c_str(), 1);
  const SceneReport r = validate_scene(write_scene(dir), {.report_dir = dir / "report", .threads = 1});
  ::unsetenv("PHONG_POVRAY");
  EXPECT_FALSE(r.passed);
  EXPECT_EQ(r.status, ValidationStatus::error);
  EXPECT_TRUE(r.comparisons.empty()) << "an error has no figures";
  EXPECT_NE(r.error.find("POV-Ray exited with status 3"), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("Parse Error: this is not POV-Ray"), std::string::npos) << r.error;
}

TEST(Harness, MissingPovRayIsAClearError) {
  const fs::path dir = temp_dir("missing");
  ::setenv("PHONG_POVRAY", (dir / "no-such-povray").c_str(), 1);
  const SceneReport r = validate_scene(write_scene(dir), {.report_dir = dir / "report", .threads = 1});
  ::unsetenv("PHONG_POVRAY");
  EXPECT_FALSE(r.passed);
  EXPECT_EQ(r.status, ValidationStatus::error);
  EXPECT_NE(r.error.find("cannot run POV-Ray"), std::string::npos) << r.error;
}

TEST(Harness, BadSceneIsReportedWithTheLoaderDiagnostics) {
  const fs::path dir = temp_dir("bad");
  const fs::path p = dir / "bad.json";
  std::ofstream(p) << R"({ "format": "phong-scene", "version": 1, "objects": [ { "type": "sphere", "radius": -1 } ] })";
  const SceneReport r = validate_scene(p, {.report_dir = dir / "report"});
  EXPECT_FALSE(r.passed);
  EXPECT_EQ(r.status, ValidationStatus::error);
  EXPECT_TRUE(r.files.empty()) << "nothing was written for a scene that does not load";
  EXPECT_NE(r.error.find("#/objects/0/radius: error:"), std::string::npos) << r.error;
}

TEST(Harness, RangeCoversTheBrightestSampleNotThePixelAverage) {
  REQUIRE_POVRAY();
  // 2×2 samples of one pixel on the wall x = 0 at y, z = ±0.25; an inverse-square light 0.1 in
  // front of one sample gives it Kd·O·Ip/h² = 0.0105/0.01 = 1.05 while the pixel averages
  // below 0.3 (pixel_classes_test.cpp derives it). POV-Ray renders the samples as pixels, so
  // the range must be 2 (the power of two above 1.05), or that sample clips at 65535 and the
  // image differs by ~800 LSB.
  const fs::path dir = temp_dir("range");
  const fs::path p = dir / "bright-sample.json";
  std::ofstream(p) << R"({ "format": "phong-scene", "version": 1,
    "output": { "width": 1, "height": 1, "samples": 2 },
    "camera": { "type": "orthographic", "position": [1, 0, 0], "look_at": [0, 0, 0], "height": 1 },
    "ambient": [0, 0, 0],
    "materials": { "m": { "color": [1, 1, 1], "ka": 0, "kd": 1, "ks": 0 } },
    "lights": [ { "type": "point", "position": [0.1, 0.25, 0.25], "intensity": [0.0105, 0.0105, 0.0105],
                  "attenuation": { "model": "inverse_square" } } ],
    "objects": [ { "type": "plane", "point": [0, 0, 0], "normal": [1, 0, 0], "material": "m" } ] })";
  const SceneReport r = validate_scene(p, {.report_dir = dir / "report", .threads = 1});
  ASSERT_TRUE(r.error.empty()) << r.error;
  EXPECT_EQ(r.range, 2.0);
  for (const Comparison& c : r.comparisons) EXPECT_TRUE(c.passed) << c.name << " max " << c.stats.max;
  EXPECT_EQ(r.status, ValidationStatus::passed);
}

TEST(Harness, DifferenceNoClassExplainsFailsNamingPixelLayerAndObject) {
  REQUIRE_POVRAY();
  // A "POV-Ray" that runs the real one and then paints sample (5, 4) of every beauty pass
  // white: pixel (5, 4) of the image now differs by far more than any tolerance, on the
  // sphere, with no band of POV-Ray's to explain it.
  const fs::path dir = temp_dir("injected");
  const fs::path fake = dir / "povray";
  std::ofstream(fake) << R"(#!/bin/sh
set -e
for a in "$@"; do case "$a" in +O*) out="${a#+O}";; esac; done
)" << '"' << find_povray().string() << R"(" "$@"
case "$out" in *-id.png) ;; *) oiiotool "$out" --fill:color=1,1,1 1x1+5+4 -d uint16 -o "$out";; esac
)";
  fs::permissions(fake, fs::perms::owner_all);
  std::ofstream(dir / "named.json") << R"({ "format": "phong-scene", "version": 1,
    "output": { "width": 16, "height": 12 },
    "camera": { "position": [0, 0, 5], "look_at": [0, 0, 0], "fov": 30 },
    "materials": { "m": { "color": [0.8, 0.4, 0.2], "ka": 0.1, "kd": 0.7 } },
    "lights": [ { "type": "point", "name": "key", "position": [3, 4, 3] } ],
    "objects": [ { "type": "sphere", "name": "ball", "radius": 1.5, "material": "m" } ] })";
  ::setenv("PHONG_POVRAY", fake.c_str(), 1);
  const SceneReport r = validate_scene(dir / "named.json", {.report_dir = dir / "report", .threads = 1});
  ::unsetenv("PHONG_POVRAY");
  ASSERT_TRUE(r.error.empty()) << r.error;
  EXPECT_EQ(r.status, ValidationStatus::failed);
  bool named = false;
  for (const PixelFinding& f : r.findings) {
    if (f.comparison != "image" || f.pixel_class != "unexplained") continue;
    EXPECT_EQ(f.x, 5);
    EXPECT_EQ(f.y, 4);
    EXPECT_GT(f.error_lsb, 1000);
    ASSERT_EQ(f.objects.size(), 1u);
    EXPECT_EQ(f.objects[0], "ball");
    named = true;
  }
  EXPECT_TRUE(named) << "no unexplained finding for the image";
  for (const Comparison& c : r.comparisons) EXPECT_EQ(c.passed, false) << c.name << ": every pass was painted";
  EXPECT_EQ(r.light_names, std::vector<std::string>{"key"});
}

TEST(Harness, ClassOverItsLimitFailsUnlessTheSceneRaisesTheLimitWithAReason) {
  REQUIRE_POVRAY();
  // One pixel whose ray, (−1, 0, −1)/√2 from (2, 0, 2), meets the box [−1, 1]³ exactly on its
  // edge: a grazing pixel, 100 % of the image. By default (0.1 %) the scene fails on that
  // class, named as a finding; with "max_class_percent": 100 it passes.
  const fs::path dir = temp_dir("class_limit");
  const auto write = [&](const std::string& name, const std::string& validation) {
    const fs::path p = dir / (name + ".json");
    std::ofstream(p) << R"({ "format": "phong-scene", "version": 1, "output": { "width": 1, "height": 1 },
      "camera": { "type": "orthographic", "position": [2, 0, 2], "look_at": [1, 0, 1], "height": 1e-6 },
      "objects": [ { "type": "box", "min": [-1, -1, -1], "max": [1, 1, 1], "material": { "kd": 0.7 } } ],
      "lights": [ { "type": "point", "position": [5, 3, 1] } ])" << validation << "}";
    return p;
  };
  const SceneReport strict = validate_scene(write("strict", ""), {.report_dir = dir / "report", .threads = 1});
  ASSERT_TRUE(strict.error.empty()) << strict.error;
  EXPECT_EQ(strict.status, ValidationStatus::failed);
  bool named = false;
  for (const PixelFinding& f : strict.findings) named = named || (f.pixel_class == "grazing" && f.x == 0 && f.y == 0);
  EXPECT_TRUE(named) << "the grazing class over its limit is not a finding";
  const SceneReport raised = validate_scene(
      write("raised", R"(, "validation": { "max_class_percent": 100, "reason": "a test of the limit" })"),
      {.report_dir = dir / "report", .threads = 1});
  ASSERT_TRUE(raised.error.empty()) << raised.error;
  EXPECT_EQ(raised.status, ValidationStatus::passed);
  for (const ClassCount& c : raised.classes) EXPECT_EQ(c.limit, 1.0) << to_string(c.pixel_class);
}

}  // namespace
}  // namespace phong
