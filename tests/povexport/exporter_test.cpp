// Unit tests of the exporter's API: pass selection, render sizes, command lines, safety of
// names, diagnostics, the report, and write_export's files. No POV-Ray needed.
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include <gtest/gtest.h>
#include <unistd.h>

#include "povexport/exporter.h"
#include "povexport/sdl_writer.h"
#include "test_scenes.h"

namespace phong::pov {
namespace {

std::vector<std::string> names(const Export& e) {
  std::vector<std::string> n;
  for (const Pass& p : e.passes) n.push_back(p.name);
  return n;
}

TEST(Exporter, OneScenePassWhenASingleRenderExpressesTheScene) {
  Scene s = test::e0_scene();
  test::add_directional_light(s, {0, 0, 1}, {0.5, 0.5, 0.5});
  const Export e = export_scene(s, {});
  ASSERT_TRUE(e.errors.empty()) << format(e.errors);
  EXPECT_EQ(names(e), std::vector<std::string>{"scene"});
  EXPECT_EQ(e.passes[0].kind, PassKind::beauty);
  EXPECT_EQ(e.passes[0].light, -1);
}

TEST(Exporter, WindowedLightSplitsIntoAmbientAndOnePassPerLight) {
  Scene s = test::e0_scene();
  s.lights[0].attenuation.model = AttenuationModel::windowed;
  test::add_point_light(s, {0, 3, -3}, {1, 1, 1});
  const Export e = export_scene(s, {});
  ASSERT_TRUE(e.errors.empty());
  EXPECT_EQ(names(e), (std::vector<std::string>{"ambient", "light0", "light1"}));
  EXPECT_EQ(e.passes[1].light, 0);
  EXPECT_EQ(e.passes[2].light, 1);
  EXPECT_NE(e.passes[1].sdl.find("FW(x, y, z)"), std::string::npos);
  EXPECT_EQ(e.passes[2].sdl.find("FW"), std::string::npos) << "only the windowed light's pass blends";
  EXPECT_EQ(e.passes[0].sdl.find("light_source"), std::string::npos) << "the ambient pass has no lights";
}

TEST(Exporter, MixedShadowFlagsSplitAndOnlyTheShadowlessLightsPassUsesNoShadow) {
  Scene s = test::e0_scene();
  test::add_point_light(s, {0, 3, -3}, {1, 1, 1}, false);
  const Export e = export_scene(s, {});
  EXPECT_EQ(names(e), (std::vector<std::string>{"ambient", "light0", "light1"}));
  EXPECT_EQ(e.passes[1].sdl.find("no_shadow"), std::string::npos);
  EXPECT_NE(e.passes[2].sdl.find("no_shadow"), std::string::npos);
  for (const Pass& p : e.passes) EXPECT_EQ(p.sdl.find("shadowless"), std::string::npos);
}

TEST(Exporter, LightsWithoutShadowsShareOneScenePassWithNoShadowObjects) {
  Scene s = test::e0_scene();
  s.lights[0].shadows = false;
  const Export e = export_scene(s, {});
  EXPECT_EQ(names(e), std::vector<std::string>{"scene"});
  EXPECT_NE(e.passes[0].sdl.find("no_shadow"), std::string::npos);
}

TEST(Exporter, PerLightAndTermSelectionForceTheSplit) {
  const Scene s = test::e0_scene();
  ExportOptions per_light;
  per_light.per_light = true;
  EXPECT_EQ(names(export_scene(s, per_light)), (std::vector<std::string>{"ambient", "light0"}));
  ExportOptions diffuse;
  diffuse.terms = ExportOptions::Terms::diffuse;
  const Export e = export_scene(s, diffuse);
  EXPECT_EQ(names(e), (std::vector<std::string>{"ambient", "light0"}));
  EXPECT_NE(e.passes[1].sdl.find("ambient 0 diffuse 0.59999999999999998 brilliance 1 phong 0 "), std::string::npos)
      << e.passes[1].sdl;
  EXPECT_NE(e.passes[0].sdl.find("ambient 0.10000000000000001 diffuse 0 brilliance 1 phong 0 "), std::string::npos);
}

TEST(Exporter, IdPassIsAppendedAtSampleResolutionWithFlatIdColours) {
  Scene s = test::e0_scene();
  s.output = {4, 3, 2};
  test::add_sphere(s, {0, 0, 1}, 0.5, 0);
  ExportOptions o;
  o.id_pass = true;
  const Export e = export_scene(s, o);
  ASSERT_EQ(names(e), (std::vector<std::string>{"scene", "id"}));
  const Pass& id = e.passes[1];
  EXPECT_EQ(id.kind, PassKind::id);
  EXPECT_EQ(id.width, 8);
  EXPECT_EQ(id.height, 6);
  EXPECT_EQ(id.downsample, 2);
  EXPECT_EQ(id.sdl.find("light_source"), std::string::npos);
  EXPECT_NE(id.sdl.find("ambient_light rgb <1, 1, 1>"), std::string::npos);
  EXPECT_NE(id.sdl.find("background { color rgb <0, 0, 0> }"), std::string::npos);
  // Object 1 is k = 2: rgb <2/65535, 0, 0>.
  EXPECT_NE(id.sdl.find("pigment { color rgb <" + format_number(2.0 / 65535.0) + ", 0, 0> }"), std::string::npos) << id.sdl;
  EXPECT_NE(id.sdl.find("finish { ambient 1 diffuse 0 brilliance 1 phong 0 "), std::string::npos);
}

TEST(Exporter, RenderSizeIsOutputSizeTimesSamplesAndDownsampleIsSamples) {
  Scene s = test::e0_scene();
  s.output = {5, 3, 3};
  const Export e = export_scene(s, {});
  EXPECT_EQ(e.passes[0].width, 15);
  EXPECT_EQ(e.passes[0].height, 9);
  EXPECT_EQ(e.passes[0].downsample, 3);
}

TEST(Exporter, CommandLineIsLinearPng16WithoutAntialiasing) {
  ExportOptions o;
  o.threads = 3;
  Scene s = test::e0_scene();
  s.output = {8, 6, 1};
  const Export e = export_scene(s, o);
  EXPECT_EQ(e.passes[0].povray_args,
            (std::vector<std::string>{"+I{input}", "+O{output}", "+FN16", "+W8", "+H6", "-D", "-V", "+Q9", "-A", "-UA",
                                      "File_Gamma=1.0", "+WT3"}));
  const std::vector<std::string> args = povray_arguments(e.passes[0], "a b.pov", "a b.png");
  EXPECT_EQ(args[0], "+Ia b.pov");
  EXPECT_EQ(args[1], "+Oa b.png");
}

TEST(Exporter, RangeDividesLightsAmbientAndBackground) {
  Scene s = test::e0_scene();
  s.background = {0.5, 1, 2};
  ExportOptions o;
  o.range = 4;
  const Export e = export_scene(s, o);
  EXPECT_EQ(e.range, 4);
  const std::string& sdl = e.passes[0].sdl;
  EXPECT_NE(sdl.find("ambient_light rgb <0.25, 0.25, 0.25>"), std::string::npos);
  EXPECT_NE(sdl.find("background { color rgb <0.125, 0.25, 0.5> }"), std::string::npos);
  EXPECT_NE(sdl.find("color rgb <0.25, 0.25, 0.25>\n}"), std::string::npos) << sdl;
}

TEST(Exporter, NamesFromTheSceneNeverBecomeSdlCode) {
  const std::string evil = "\"}  light_source{<0,0,0> rgb 1} //";
  Scene s = test::e0_scene();
  s.materials[0].name = evil;
  s.objects[0].name = evil + "\n#declare X = 1;";
  s.source = "dir/evil\n#version 3.1;.json";
  ExportOptions o;
  o.id_pass = true;
  const Export e = export_scene(s, o);
  ASSERT_TRUE(e.errors.empty());
  for (const Pass& p : e.passes) {
    EXPECT_EQ(p.sdl.find(evil), std::string::npos);
    EXPECT_EQ(p.sdl.find('"'), std::string::npos);
    EXPECT_EQ(p.sdl.find("#declare X"), std::string::npos);
    // Outside comments, the only light_source statements are the scene's lights.
    std::istringstream lines(p.sdl);
    int lights = 0;
    for (std::string line; std::getline(lines, line);) {
      if (line.rfind("//", 0) == 0) continue;
      EXPECT_EQ(line.find("//"), std::string::npos) << line;
      if (line.find("light_source") != std::string::npos) ++lights;
      EXPECT_EQ(line.find("#version 3.1"), std::string::npos);
    }
    EXPECT_EQ(lights, p.kind == PassKind::id ? 0 : 1) << p.sdl;
  }
  EXPECT_EQ(e.report_markdown.find(evil), std::string::npos);
}

TEST(Exporter, NonFiniteValueIsADiagnosticAndNothingIsWritten) {
  Scene s = test::e0_scene();
  test::add_sphere(s, {0, 0, 1}, 0.5, 0).center.y = std::numeric_limits<double>::quiet_NaN();
  const Export e = export_scene(s, {});
  ASSERT_FALSE(e.errors.empty());
  EXPECT_EQ(e.errors[0].location, "e0.json#/objects/1");
  EXPECT_TRUE(e.passes.empty());
  const auto dir = std::filesystem::temp_directory_path() / ("povexport_nan_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const Diagnostics d = write_export(e, dir / "out.pov");
  EXPECT_FALSE(d.empty());
  EXPECT_TRUE(std::filesystem::is_empty(dir));
  std::filesystem::remove_all(dir);
}

TEST(Exporter, InvalidOptionsAreDiagnostics) {
  ExportOptions o;
  o.range = 0;
  o.threads = 0;
  EXPECT_EQ(export_scene(test::e0_scene(), o).errors.size(), 2u);
}

TEST(Exporter, ReportListsScalePassesAndWhatIsExactAndApproximated) {
  Scene s = test::e0_scene();
  s.lights[0].attenuation.model = AttenuationModel::inverse_square;
  const Export e = export_scene(s, {});
  ASSERT_TRUE(e.errors.empty());
  bool inverse_square = false;
  for (const Approximation& a : e.approximations)
    if (a.what.find("inverse_square") != std::string::npos) {
      inverse_square = true;
      // The plane is 4 units from the light (its clearance); ε ≤ 1e-5·4·scale.
      EXPECT_NE(a.bound.find("(eps/d_min)^2"), std::string::npos) << a.bound;
    }
  EXPECT_TRUE(inverse_square);
  EXPECT_FALSE(e.exact.empty());
  EXPECT_GT(e.scale, 1) << "E0 is 3.5 units across";
  EXPECT_NE(e.report_markdown.find("* scale: " + std::to_string(static_cast<int>(e.scale)) + " "), std::string::npos)
      << e.report_markdown;
  EXPECT_NE(e.report_markdown.find("| scene | beauty |"), std::string::npos);
  EXPECT_NE(e.report_markdown.find("## Exact"), std::string::npos);
  EXPECT_NE(e.report_markdown.find("## Approximated"), std::string::npos);
}

TEST(Exporter, HorizonInViewIsReportedForPlanes) {
  Scene s = test::e0_scene();
  s.output = {8, 6, 1};
  s.camera = Camera{};  // perspective from (0,0,5) to the origin
  s.planes[0].normal = {0, 1, 0};
  s.planes[0].point = {0, -1, 0};
  bool horizon = false;
  for (const Approximation& a : export_scene(s, {}).approximations) horizon = horizon || a.bound.find("horizon") != std::string::npos;
  EXPECT_TRUE(horizon);
  // Seen head-on, every ray meets the plane within a few units: nothing to report.
  for (const Approximation& a : export_scene(test::e0_scene(), {}).approximations)
    EXPECT_EQ(a.what.find("1e7"), std::string::npos) << a.what;
}

TEST(Exporter, MeshTrianglesPovRayFlatShadesAreReportedOnlyWhenTheirNormalsLeanOffTheFace) {
  Scene s = test::e0_scene();
  // Face normal ±z. Equal vertex normals along the face normal: flat in POV-Ray and in ours.
  test::add_mesh(s, {{0, 0, 1}, {1, 0, 1}, {0, 1, 1}}, {{0, 0, -1}, {0, 0, -1}, {0, 0, -1}}, {{0, 1, 2}}, 0);
  const auto flat_reports = [](const Export& e) {
    int n = 0;
    for (const Approximation& a : e.approximations) n += a.what.find("face normal") != std::string::npos;
    return n;
  };
  EXPECT_EQ(flat_reports(export_scene(s, {})), 0);
  // Equal vertex normals tilted by 0.1 rad: POV-Ray uses the face normal, ours the tilted one.
  for (Vec3& n : s.meshes[0].normals) n = {std::sin(0.1), 0, -std::cos(0.1)};
  const Export e = export_scene(s, {});
  ASSERT_EQ(flat_reports(e), 1);
  for (const Approximation& a : e.approximations)
    if (a.what.find("face normal") != std::string::npos) {
      EXPECT_NE(a.bound.find("0.1 rad"), std::string::npos) << a.bound;
    }
}

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(Exporter, WriteExportWritesPassesScriptAndReportWithNoTemporaryLeft) {
  const auto dir = std::filesystem::temp_directory_path() / ("povexport_write_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const Export single = export_scene(test::e0_scene(), {});
  ASSERT_TRUE(write_export(single, dir / "out.pov").empty());
  EXPECT_EQ(slurp(dir / "out.pov"), single.passes[0].sdl);
  EXPECT_EQ(slurp(dir / "out.export.md"), single.report_markdown);
  const std::string script = slurp(dir / "out.sh");
  EXPECT_NE(script.find("povray '+Iout.pov' '+Oout.png' '+FN16' '+W1' '+H1' '-D' '-V' '+Q9' '-A' '-UA' 'File_Gamma=1.0' '+WT1'"),
            std::string::npos)
      << script;
  EXPECT_NE(std::filesystem::status(dir / "out.sh").permissions() & std::filesystem::perms::owner_exec,
            std::filesystem::perms::none);

  ExportOptions o;
  o.per_light = true;
  const Export split = export_scene(test::e0_scene(), o);
  ASSERT_TRUE(write_export(split, dir / "multi.pov").empty());
  EXPECT_EQ(slurp(dir / "multi.ambient.pov"), split.passes[0].sdl);
  EXPECT_EQ(slurp(dir / "multi.light0.pov"), split.passes[1].sdl);
  EXPECT_NE(slurp(dir / "multi.sh").find("'+Imulti.light0.pov' '+Omulti.light0.png'"), std::string::npos);
  EXPECT_EQ(pass_files(split, split.passes[1], dir / "multi.pov").image, dir / "multi.light0.png");

  for (const auto& entry : std::filesystem::directory_iterator(dir))
    EXPECT_EQ(entry.path().string().find(".tmp"), std::string::npos) << entry.path();
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace phong::pov
