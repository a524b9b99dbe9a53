// The harness end to end on small scenes: a scene that matches passes with every layer
// compared; a broken POV-Ray is a clear error with its log; a declared tolerance is used.
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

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

TEST(Harness, MatchingSceneComparesEveryLayerAndPasses) {
  if (!povray_available()) GTEST_SKIP() << "POV-Ray not installed (Debian package povray)";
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
  if (!povray_available()) GTEST_SKIP() << "POV-Ray not installed (Debian package povray)";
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
  EXPECT_NE(r.error.find("POV-Ray exited with status 3"), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("Parse Error: this is not POV-Ray"), std::string::npos) << r.error;
}

TEST(Harness, MissingPovRayIsAClearError) {
  const fs::path dir = temp_dir("missing");
  ::setenv("PHONG_POVRAY", (dir / "no-such-povray").c_str(), 1);
  const SceneReport r = validate_scene(write_scene(dir), {.report_dir = dir / "report", .threads = 1});
  ::unsetenv("PHONG_POVRAY");
  EXPECT_FALSE(r.passed);
  EXPECT_NE(r.error.find("cannot run POV-Ray"), std::string::npos) << r.error;
}

TEST(Harness, BadSceneIsReportedWithTheLoaderDiagnostics) {
  const fs::path dir = temp_dir("bad");
  const fs::path p = dir / "bad.json";
  std::ofstream(p) << R"({ "format": "phong-scene", "version": 1, "objects": [ { "type": "sphere", "radius": -1 } ] })";
  const SceneReport r = validate_scene(p, {.report_dir = dir / "report"});
  EXPECT_FALSE(r.passed);
  EXPECT_NE(r.error.find("#/objects/0/radius: error:"), std::string::npos) << r.error;
}

}  // namespace
}  // namespace phong
