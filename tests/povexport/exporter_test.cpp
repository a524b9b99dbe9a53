// Unit tests of the exporter's API: pass selection, render sizes, command lines, safety of
// names, diagnostics, the report, and write_export's files. No POV-Ray needed.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <csignal>
#include <fstream>
#include <limits>
#include <sstream>

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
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
  s.lights[0].attenuation = Windowed{};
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
  EXPECT_NE(id.sdl.find("pigment { color rgb <" + sdl_number(2.0 / 65535.0) + ", 0, 0> }"), std::string::npos) << id.sdl;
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

TEST(Exporter, CommandLineIsLinearPng16WithoutAntialiasingAndFindsIncludesBesideTheInput) {
  ExportOptions o;
  o.threads = 3;
  Scene s = test::e0_scene();
  s.output = {8, 6, 1};
  const Export e = export_scene(s, o);
  EXPECT_EQ(e.passes[0].povray_args,
            (std::vector<std::string>{"+I{input}", "+O{output}", "+FN16", "+W8", "+H6", "-D", "-V", "+Q9", "-A", "-UA",
                                      "File_Gamma=1.0", "+WT3", "+L{input_dir}"}));
  // POV-Ray joins its arguments and splits them again at white space: such paths need quotes.
  const std::vector<std::string> args = povray_arguments(e.passes[0], "my dir/a b.pov", "a b.png");
  EXPECT_EQ(args[0], "+I\"my dir/a b.pov\"");
  EXPECT_EQ(args[1], "+O\"a b.png\"");
  EXPECT_EQ(args.back(), "+L\"my dir\"");
  // POV-Ray looks for includes in its working folder and the library paths, not in the
  // input's folder: +L adds it; a bare file name is in the working folder.
  EXPECT_EQ(povray_arguments(e.passes[0], "/x/s.pov", "/x/s.png").back(), "+L/x");
  EXPECT_EQ(povray_arguments(e.passes[0], "s.pov", "s.png").back(), "+L.");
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
  s.lights[0].attenuation = InverseSquare{};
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
  std::get<Plane>(s.objects[0].shape) = Plane{{0, -1, 0}, {0, 1, 0}};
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
  for (Vec3& n : std::get<Mesh>(s.objects[1].shape).normals) n = {std::sin(0.1), 0, -std::cos(0.1)};
  const Export e = export_scene(s, {});
  ASSERT_EQ(flat_reports(e), 1);
  for (const Approximation& a : e.approximations)
    if (a.what.find("face normal") != std::string::npos) {
      // The bound is the tilt, 0.1 rad, printed to the last bit (atan2 of sin 0.1 and cos 0.1
      // rounds to within a few ulps of 0.1).
      const std::string prefix = "shading normal differs by <= ";
      ASSERT_EQ(a.bound.rfind(prefix, 0), 0u) << a.bound;
      EXPECT_NE(a.bound.find(" rad", prefix.size()), std::string::npos) << a.bound;
      EXPECT_NEAR(std::strtod(a.bound.c_str() + prefix.size(), nullptr), 0.1, 1e-15) << a.bound;
    }
}

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(Exporter, WriteExportWritesPassesDriverScriptAndReportWithNoTemporaryLeft) {
  const auto dir = std::filesystem::temp_directory_path() / ("povexport_write_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const Export single = export_scene(test::e0_scene(), {});
  ASSERT_TRUE(write_export(single, dir / "out.pov").empty());
  EXPECT_EQ(slurp(dir / "out.pov"), single.passes[0].sdl);
  EXPECT_EQ(slurp(dir / "out.export.md"), single.report_markdown);
  const std::string script = slurp(dir / "out.sh");
  EXPECT_NE(script.find("\npovray '+Iout.pov' '+Oout.png' '+FN16' '+W1' '+H1' '-D' '-V' '+Q9' '-A' '-UA' 'File_Gamma=1.0' "
                        "'+WT1' '+L.'\n"),
            std::string::npos)
      << script;
  EXPECT_NE(script.find("\noiiotool '--wildcardoff' '--evaloff' '-i' 'out.png' '-o:datatype=float' 'out.final.exr' "
                        "'--colorconvert' 'linear' 'sRGB' '-o:datatype=uint8' 'out.final.png'\n"),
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
  // multi.pov is the driver: frame k includes pass k; the script renders it once, as an animation.
  const std::string driver = slurp(dir / "multi.pov");
  EXPECT_NE(driver.find("#switch (frame_number)\n  #case (1)  // ambient (beauty)\n    #include \"multi.ambient.pov\"\n  #break\n"
                        "  #case (2)  // light0 (beauty)\n    #include \"multi.light0.pov\"\n  #break\n"),
            std::string::npos)
      << driver;
  const std::string multi_script = slurp(dir / "multi.sh");
  EXPECT_NE(multi_script.find("\npovray '+Imulti.pov' '+Omulti.frame.png' "), std::string::npos) << multi_script;
  EXPECT_NE(multi_script.find("'+L.' '+KFI1' '+KFF2'\n"), std::string::npos) << multi_script;
  EXPECT_NE(multi_script.find("'-i' 'multi.frame1.png' '-i' 'multi.frame2.png' '--add' '-o:datatype=float' 'multi.final.exr'"),
            std::string::npos)
      << multi_script;
  EXPECT_EQ(pass_files(split, split.passes[1], dir / "multi.pov").image, dir / "multi.frame2.png");
  EXPECT_EQ(pass_files(split, split.passes[1], dir / "multi.pov").sdl, dir / "multi.light0.pov");

  for (const auto& entry : std::filesystem::directory_iterator(dir))
    EXPECT_EQ(entry.path().string().find(".tmp"), std::string::npos) << entry.path();
  std::filesystem::remove_all(dir);
}


// ---- standalone exports: OUT.pov always, shared meshes, atomic writes ---------------------------

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + what.size())) ++n;
  return n;
}

std::vector<std::string> listing(const std::filesystem::path& dir) {
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) names.push_back(entry.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

struct TempDir {
  std::filesystem::path path;
  explicit TempDir(const std::string& tag)
      : path(std::filesystem::temp_directory_path() / ("povexport_" + tag + "_" + std::to_string(::getpid()))) {
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
};

TEST(Exporter, EachMeshIsDeclaredOnceInAnIncludeAndNoPassInlinesIt) {
  // Objects 2 and 3 share one octahedron (equal positions, normals, indices): one declaration,
  // named after object 2; object 4's triangle is another. The windowed light makes 3 passes.
  const Scene s = test::multipass_mesh_scene();
  ExportOptions o;
  o.id_pass = true;
  const Export e = export_scene(s, o);
  ASSERT_TRUE(e.errors.empty()) << format(e.errors);
  ASSERT_EQ(names(e), (std::vector<std::string>{"ambient", "light0", "light1", "id"}));
  ASSERT_EQ(e.includes.size(), 2u);
  EXPECT_EQ(e.includes[0].name.rfind("phong-mesh2-", 0), 0u) << e.includes[0].name;
  EXPECT_EQ(e.includes[1].name.rfind("phong-mesh4-", 0), 0u) << e.includes[1].name;
  for (const SdlFile& f : e.includes) {
    EXPECT_EQ(f.name.size(), std::string("phong-meshK-0123456789abcdef.inc").size()) << f.name;
    EXPECT_EQ(count(f.text, "mesh2 {"), 1u);
    EXPECT_EQ(f.text.find("#version"), std::string::npos) << "the including pass sets the version";
    EXPECT_EQ(f.text.find("texture"), std::string::npos) << "each object gives its own texture";
  }
  EXPECT_NE(e.includes[0].text.find("#declare Phong_Mesh_2 = mesh2 {\n  vertex_vectors {\n    6,"), std::string::npos)
      << e.includes[0].text;
  EXPECT_NE(e.includes[1].text.find("#declare Phong_Mesh_4 = mesh2 {"), std::string::npos);
  for (const Pass& p : e.passes) {
    EXPECT_EQ(p.sdl.find("mesh2 {"), std::string::npos) << p.name;
    EXPECT_EQ(p.sdl.find("vertex_vectors"), std::string::npos) << p.name;
    for (const SdlFile& f : e.includes) EXPECT_EQ(count(p.sdl, "#include \"" + f.name + "\"\n"), 1u) << p.name;
    EXPECT_EQ(count(p.sdl, "object {\n  Phong_Mesh_2\n"), 2u) << p.name << ": objects 2 and 3";
    EXPECT_EQ(count(p.sdl, "object {\n  Phong_Mesh_4\n"), 1u) << p.name;
  }
  // Object 3 keeps its own matrix and material around the shared mesh.
  EXPECT_NE(e.passes[1].sdl.find("object {\n  Phong_Mesh_2\n  matrix <0.5, 0, 0, 0, 0.5, 0, 0, 0, 0.5, "), std::string::npos)
      << e.passes[1].sdl;
}

TEST(Exporter, IncludeNamesDependOnTheMeshNotOnThePassesOrOptions) {
  // Every export of one scene (the harness makes four) names its includes alike, so they can
  // share a folder; another mesh at the same object index gets another name.
  const Scene s = test::multipass_mesh_scene();
  ExportOptions per_term;
  per_term.per_light = true;
  per_term.terms = ExportOptions::Terms::specular;
  per_term.range = 4;
  const Export a = export_scene(s, {}), b = export_scene(s, per_term);
  ASSERT_EQ(a.includes.size(), 2u);
  ASSERT_EQ(b.includes.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(a.includes[i].name, b.includes[i].name);
    EXPECT_EQ(a.includes[i].text, b.includes[i].text);
  }
  Scene moved = s;
  std::get<Mesh>(moved.objects[4].shape).positions[2].y = 2.6;  // the third mesh
  const Export c = export_scene(moved, {});
  ASSERT_EQ(c.includes.size(), 2u);
  EXPECT_EQ(c.includes[0].name, a.includes[0].name);
  EXPECT_NE(c.includes[1].name, a.includes[1].name);
  EXPECT_EQ(c.includes[1].name.rfind("phong-mesh4-", 0), 0u);
}

TEST(Exporter, OutPovIsTheSceneForOnePassAndADriverOfEveryPassForSeveral) {
  const TempDir dir("outpov");
  Scene single = test::multipass_mesh_scene();
  single.lights.pop_back();
  single.lights[0].attenuation = NoAttenuation{};  // one pass, still with meshes
  const Export one = export_scene(single, {});
  ASSERT_EQ(names(one), std::vector<std::string>{"scene"});
  ASSERT_TRUE(write_export(one, dir.path / "one.pov").empty());
  EXPECT_EQ(slurp(dir.path / "one.pov"), one.passes[0].sdl);

  ExportOptions o;
  o.id_pass = true;
  const Export multi = export_scene(test::multipass_mesh_scene(), o);
  ASSERT_TRUE(write_export(multi, dir.path / "multi.pov").empty());
  const std::string driver = slurp(dir.path / "multi.pov");
  EXPECT_EQ(driver.rfind("//", 0), 0u);
  EXPECT_NE(driver.find("#version 3.7;\n#switch (frame_number)\n"), std::string::npos) << driver;
  std::size_t at = 0;
  for (std::size_t k = 0; k < multi.passes.size(); ++k) {
    const std::string include = "#case (" + std::to_string(k + 1) + ")  // " + multi.passes[k].name + " (" +
                                (multi.passes[k].kind == PassKind::id ? "id" : "beauty") + ")\n    #include \"multi." +
                                multi.passes[k].name + ".pov\"\n";
    at = driver.find(include, at);
    EXPECT_NE(at, std::string::npos) << include << "\nin\n" << driver;
    EXPECT_EQ(slurp(dir.path / ("multi." + multi.passes[k].name + ".pov")), multi.passes[k].sdl);
  }
  EXPECT_NE(driver.find("#else\n    #error \"this export has 4 passes: render frames 1 to 4 (+KFI1 +KFF4)\"\n#end\n"),
            std::string::npos);
  for (const Export* e : {&one, &multi})
    for (const SdlFile& f : e->includes) EXPECT_EQ(slurp(dir.path / f.name), f.text) << f.name;
  // Both exports have the same meshes, so the same includes: one copy in the folder.
  ASSERT_EQ(multi.includes.size(), 2u);
  EXPECT_EQ(one.includes[0].name, multi.includes[0].name);
  std::vector<std::string> expected = {"multi.ambient.pov", "multi.export.md", "multi.id.pov", "multi.light0.pov",
                                       "multi.light1.pov",  "multi.pov",       "multi.sh",     "one.export.md",
                                       "one.pov",           "one.sh",          multi.includes[0].name, multi.includes[1].name};
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(listing(dir.path), expected);
}

TEST(Exporter, ScriptRendersTheDriverOnceAndSumsOnlyTheBeautyFramesTimesRangeBoxFiltered) {
  const TempDir dir("script");
  ExportOptions o;
  o.id_pass = true;
  o.range = 2;
  const Export e = export_scene(test::multipass_mesh_scene(), o);
  ASSERT_TRUE(write_export(e, dir.path / "m.pov").empty());
  const std::string script = slurp(dir.path / "m.sh");
  EXPECT_EQ(count(script, "\npovray "), 1u) << script;
  EXPECT_EQ(count(script, "\noiiotool "), 1u) << script;
  EXPECT_NE(script.find("\npovray '+Im.pov' '+Om.frame.png' '+FN16' '+W32' '+H24' '-D' '-V' '+Q9' '-A' '-UA' 'File_Gamma=1.0' "
                        "'+WT1' '+L.' '+KFI1' '+KFF4'\n"),
            std::string::npos)
      << script;
  // Frames 1-3 are the beauty passes, frame 4 the id pass: not summed.
  EXPECT_NE(script.find("\noiiotool '--wildcardoff' '--evaloff' '-i' 'm.frame1.png' '-i' 'm.frame2.png' '--add' '-i' "
                        "'m.frame3.png' '--add' '--mulc' '2' '--resize:filter=box' '16x12' '-o:datatype=float' 'm.final.exr' "
                        "'--colorconvert' 'linear' 'sRGB' '-o:datatype=uint8' 'm.final.png'\n"),
            std::string::npos)
      << script;
  EXPECT_EQ(script.find("m.frame4.png' '--add'"), std::string::npos);
  EXPECT_NE(script.find("#      final = range * box_N( sum over the beauty images of sample / 65535 )\n"), std::string::npos);
  EXPECT_NE(script.find("#      frame 4: m.id.pov -> m.frame4.png (id)\n"), std::string::npos) << script;
}

TEST(Exporter, FrameImagesAreNumberedAsPovRayNumbersAnimationFrames) {
  // POV-Ray pads the frame number to the digits of the final frame: 12 passes → frame01 … frame12.
  Scene s = test::e0_scene();
  for (int i = 0; i < 10; ++i) test::add_point_light(s, {0, 3, -3.0 - i}, Color(0.1));
  ExportOptions o;
  o.per_light = true;
  const Export e = export_scene(s, o);
  ASSERT_EQ(e.passes.size(), 12u);
  EXPECT_EQ(pass_files(e, e.passes[0], "/d/x.pov").image, "/d/x.frame01.png");
  EXPECT_EQ(pass_files(e, e.passes[11], "/d/x.pov").image, "/d/x.frame12.png");
  EXPECT_EQ(driver_arguments(e, "/d/x.pov", "/d/x.frame.png").back(), "+KFF12");
}

TEST(Exporter, MultiPassOutputNameMustBeWritableInAnSdlString) {
  // The driver #includes the pass files by name: POV-Ray cannot open a name with non-ASCII
  // bytes, and '"' or '\' would end or escape the string. Nothing is written then.
  const TempDir dir("badname");
  ExportOptions o;
  o.per_light = true;
  const Export e = export_scene(test::e0_scene(), o);
  for (const std::string bad : {"a\"b.pov", "a\\b.pov", "\xc3\xa9t\xc3\xa9.pov", "a\nb.pov"}) {
    const Diagnostics d = write_export(e, dir.path / bad);
    ASSERT_EQ(d.size(), 1u) << bad;
    EXPECT_NE(d[0].message.find("printable ASCII"), std::string::npos) << d[0].message;
  }
  EXPECT_TRUE(std::filesystem::is_empty(dir.path));
  EXPECT_TRUE(write_export(e, dir.path / "a b$c.pov").empty()) << "spaces and other ASCII are fine";
}

TEST(Exporter, ScriptRunsNothingButPovrayAndOiiotoolWhateverTheOutputName) {
  // A single-pass export may have any name; a line break in one would end a comment of the
  // script and start a command. Run the script with stand-ins for povray and oiiotool that
  // record their arguments: nothing else may run, and they get the names intact.
  const TempDir dir("evilname");
  const std::filesystem::path bin = dir.path / "bin";
  std::filesystem::create_directories(bin);
  for (const char* tool : {"povray", "oiiotool"}) {
    std::ofstream(bin / tool) << "#!/bin/sh\nfor a in \"$@\"; do printf '%s|' \"$a\"; done >> '" << (dir.path / "calls").string()
                              << "'\necho END >> '" << (dir.path / "calls").string() << "'\n";
    std::filesystem::permissions(bin / tool, std::filesystem::perms::owner_all);
  }
  const std::string evil = "x\ntouch pwned\n$(touch pwned2)";
  const Export e = export_scene(test::e0_scene(), {});
  ASSERT_TRUE(write_export(e, dir.path / (evil + ".pov")).empty());
  const std::string command = "cd / && PATH='" + bin.string() + ":/usr/bin:/bin' /bin/sh '" + (dir.path / (evil + ".sh")).string() + "'";
  ASSERT_EQ(std::system(command.c_str()), 0);
  EXPECT_FALSE(std::filesystem::exists(dir.path / "pwned"));
  EXPECT_FALSE(std::filesystem::exists(dir.path / "pwned2"));
  EXPECT_FALSE(std::filesystem::exists("/pwned"));
  const std::string calls = slurp(dir.path / "calls");
  EXPECT_EQ(count(calls, "END\n"), 2u) << calls;
  // POV-Ray gets the names in double quotes (they hold white space), oiiotool as they are.
  EXPECT_EQ(calls.rfind("+I\"" + evil + ".pov\"|+O\"" + evil + ".png\"|+FN16|", 0), 0u) << calls;
  EXPECT_NE(calls.find("|-i|" + evil + ".png|-o:datatype=float|" + evil + ".final.exr|"), std::string::npos) << calls;
}

TEST(Exporter, WriteExportPutsBackEveryFileWhenARenameFails) {
  // m.export.md is a directory, so the last rename fails after the others succeeded: the files
  // already renamed are put back as they were, new ones removed, no temporary left.
  const TempDir dir("renamefail");
  std::ofstream(dir.path / "m.pov") << "precious pov";
  std::ofstream(dir.path / "m.sh") << "precious sh";
  std::filesystem::create_directory(dir.path / "m.export.md");
  const std::vector<std::string> before = listing(dir.path);
  const Export e = export_scene(test::multipass_mesh_scene(), {});
  const Diagnostics d = write_export(e, dir.path / "m.pov");
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].location, (dir.path / "m.export.md").string());
  EXPECT_EQ(listing(dir.path), before);
  EXPECT_EQ(slurp(dir.path / "m.pov"), "precious pov");
  EXPECT_EQ(slurp(dir.path / "m.sh"), "precious sh");
}

TEST(Exporter, WriteExportLeavesNoPartialFileWhenAWriteFails) {
  // A file-size limit (as a full disk) makes the writes fail part way: in a child process with
  // RLIMIT_FSIZE = 64 KiB and SIGXFSZ ignored, write() fails with EFBIG. The pass files and the
  // driver fit, the include of a 40×40 grid mesh does not. Nothing is left behind.
  const TempDir dir("writefail");
  std::ofstream(dir.path / "m.pov") << "precious pov";
  Scene s = test::multipass_mesh_scene();
  std::vector<Vec3> grid;
  std::vector<glm::ivec3> faces;
  for (int j = 0; j < 40; ++j)
    for (int i = 0; i < 40; ++i) {
      grid.push_back({i / 13.0, j / 17.0, -3});
      if (i > 0 && j > 0) faces.push_back({j * 40 + i, j * 40 + i - 1, (j - 1) * 40 + i});
    }
  test::add_mesh(s, grid, {}, faces, 0);
  const Export e = export_scene(s, {});
  ASSERT_EQ(e.includes.size(), 3u);
  ASSERT_GT(e.includes[2].text.size(), 65536u);
  for (const Pass& p : e.passes) ASSERT_LT(p.sdl.size(), 65536u);
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    std::signal(SIGXFSZ, SIG_IGN);
    const rlimit limit{65536, 65536};
    ::setrlimit(RLIMIT_FSIZE, &limit);
    const Diagnostics d = write_export(e, dir.path / "m.pov");
    ::_exit(d.size() == 1 && d[0].message == "cannot write: File too large" ? 0 : 1);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << "write_export did not report the failed write";
  EXPECT_EQ(listing(dir.path), std::vector<std::string>{"m.pov"});
  EXPECT_EQ(slurp(dir.path / "m.pov"), "precious pov");
}

TEST(Exporter, WriteIncludesPutsEveryIncludeInTheFolderAndNothingElse) {
  const TempDir dir("includes");
  const Export e = export_scene(test::multipass_mesh_scene(), {});
  ASSERT_TRUE(write_includes(e, dir.path).empty());
  std::vector<std::string> expected = {e.includes[0].name, e.includes[1].name};
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(listing(dir.path), expected);
  for (const SdlFile& f : e.includes) EXPECT_EQ(slurp(dir.path / f.name), f.text);
  EXPECT_TRUE(write_includes(export_scene(test::e0_scene(), {}), dir.path).empty()) << "no meshes: nothing to do";
  EXPECT_FALSE(write_includes(e, dir.path / "no" / "such").empty());
}

}  // namespace
}  // namespace phong::pov
