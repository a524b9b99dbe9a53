// The validation reports people read and the JSON machines read, on the synthetic folder of
// report_fixture.h (no POV-Ray): status, classes, findings with their explain command, names,
// an ERROR scene that links only what it wrote, a self-contained index.html, and the
// heatmap's legend strip, which must leave the heatmap's own pixels as they were.
#include <unistd.h>

#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "report_fixture.h"

namespace phong {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// The synthetic report folder, written once per process (ctest runs each test in a process of
// its own, maybe several at once) and removed when the process ends.
struct FixtureFolder {
  fs::path dir = fs::temp_directory_path() / ("phong_report_test_" + std::to_string(::getpid()));
  FixtureFolder() {
    fs::remove_all(dir);
    fs::create_directories(dir);
    test::write_report_fixture(dir);
  }
  ~FixtureFolder() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
};

fs::path fixture_dir() {
  static const FixtureFolder folder;
  return folder.dir;
}

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

json report_json(const std::string& scene) { return json::parse(read(fixture_dir() / scene / "report.json")); }

TEST(Report, JsonKeepsTheKeysToolsReadAndAddsStatusClassesFindingsNamesFiles) {
  const json r = report_json("02-fail");
  for (const char* key : {"scene", "passed", "error", "width", "height", "samples", "range", "lsb", "export_scale", "pixels",
                          "silhouette_pixels", "silhouette_fraction", "max_silhouette_fraction", "comparisons",
                          "approximations", "phong_seconds", "povray_seconds",  // version 1
                          "format", "version", "name", "status", "pixel_origin", "classes", "findings", "names",
                          "files", "heatmap", "povray_runs"})
    EXPECT_TRUE(r.contains(key)) << key;
  EXPECT_EQ(r["status"], "FAIL");
  EXPECT_EQ(report_json("01-pass")["status"], "PASS");
  EXPECT_EQ(report_json("03-error")["status"], "ERROR");
  EXPECT_EQ(r["comparisons"][0]["interior"]["max_lsb"].get<double>(), 0.3);
  ASSERT_EQ(r["classes"].size(), 5u);
  EXPECT_EQ(r["classes"][1]["pixel_class"], "shadow_band");
  EXPECT_EQ(r["classes"][1]["pixels"], 40);
  EXPECT_EQ(r["classes"][1]["passed"], false);  // 40/19200 > 0.1 %
  EXPECT_EQ(r["classes"][1]["meaning"], describe(PixelClass::shadow_band));
  ASSERT_EQ(r["findings"].size(), 3u);
  const json& f = r["findings"][0];
  EXPECT_EQ(f["x"], 44);
  EXPECT_EQ(f["y"], 71);
  EXPECT_EQ(f["channel_name"], "R");
  EXPECT_EQ(f["light_name"], "rim");
  EXPECT_EQ(f["objects"], json({"floor", "objects/2 (sphere)"}));
  EXPECT_EQ(r["names"]["lights"], json({"", "rim"}));
  EXPECT_EQ(r["heatmap"]["full_scale_lsb"], 4);
  EXPECT_EQ(r["heatmap"]["classes"][0]["colour"], "#808080");  // silhouette grey (0.5 → 128)
}

TEST(Report, EveryFailingPixelHasTheCommandToInspectItWithTheSceneQuoted) {
  const json r = report_json("02-fail");
  EXPECT_EQ(r["findings"][0]["explain"], "phong explain 'scenes/my scenes/02-fail.json' 44 71");
  const std::string md = read(fixture_dir() / "02-fail" / "report.md");
  EXPECT_NE(md.find("`phong explain 'scenes/my scenes/02-fail.json' 44 71`"), std::string::npos) << md;
  EXPECT_NE(md.find("`phong explain 'scenes/my scenes/02-fail.json' 20 100`"), std::string::npos);
  // The failing comparison's worst pixel, too; a passing one has none.
  EXPECT_NE(md.find("| light 1 (rim) diffuse | **FAIL** |"), std::string::npos) << md;
  EXPECT_EQ(r["comparisons"][0]["explain"], "");
  EXPECT_EQ(r["comparisons"][5]["explain"], "phong explain 'scenes/my scenes/02-fail.json' 44 71");
}

TEST(Report, StatesThePixelOriginAndWhyAFailedSceneFailed) {
  const std::string md = read(fixture_dir() / "02-fail" / "report.md");
  EXPECT_NE(md.find("# 02-fail: FAIL"), std::string::npos);
  EXPECT_NE(md.find("Pixel (x, y): x from the left, y from the top, 0-based."), std::string::npos);
  EXPECT_NE(md.find("* light 1 (rim) diffuse: max 5.500 LSB > tolerance 1.02 LSB"), std::string::npos) << md;
  EXPECT_NE(md.find("* shadow_band pixels: 0.208 % of the image > limit 0.100 %"), std::string::npos) << md;
  EXPECT_NE(md.find("| shadow_band | 40 | 0.208 % | 0.100 % | **FAIL** |"), std::string::npos) << md;
  EXPECT_NE(md.find("objects: 0 floor, 1 &lt;lamp & shade&gt;, 2 objects/2"), std::string::npos) << md;
}

TEST(Report, ErrorSceneShowsItsCauseAndLinksOnlyTheFilesItWrote) {
  const std::string md = read(fixture_dir() / "03-error" / "report.md");
  EXPECT_NE(md.find("# 03-error: ERROR"), std::string::npos);
  EXPECT_NE(md.find("Parse Error: this is not POV-Ray"), std::string::npos);
  EXPECT_NE(md.find("[pov-image-beauty.log](pov-image-beauty.log)"), std::string::npos) << md;
  for (const char* image : {"phong.png", "povray.png", "heatmap.png"}) EXPECT_EQ(md.find(image), std::string::npos) << image;
  // In the index, the error scene's section links no image either.
  const std::string html = read(fixture_dir() / "index.html");
  const std::size_t begin = html.find("id=\"scene-03-error\""), end = html.find("</section>", begin);
  ASSERT_NE(begin, std::string::npos);
  const std::string section = html.substr(begin, end - begin);
  EXPECT_EQ(section.find(".png"), std::string::npos) << section;
  EXPECT_NE(section.find("Parse Error: this is not POV-Ray"), std::string::npos);
  EXPECT_NE(section.find("03-error/pov-image-beauty.log"), std::string::npos);
}

TEST(Report, IndexSummarisesEverySceneAndCountsErrorsApart) {
  const std::string md = read(fixture_dir() / "index.md");
  EXPECT_NE(md.find("2 passed, 1 failed, 1 error"), std::string::npos) << md;
  EXPECT_NE(md.find("| [02-fail](02-fail/report.md) | **FAIL** | 5.600 | light 1 (rim): 5.500 | 1 | **40 > limit** | 6 |"),
            std::string::npos)
      << md;
  const std::string html = read(fixture_dir() / "index.html");
  for (const char* scene : {"01-pass", "02-fail", "03-error", "04-tiny"})
    EXPECT_NE(html.find("href=\"#scene-" + std::string(scene) + "\""), std::string::npos) << scene;
  EXPECT_NE(html.find("<img src=\"02-fail/heatmap.png\""), std::string::npos);
}

TEST(Report, IndexHtmlIsSelfContainedAndEscapesNames) {
  const std::string html = read(fixture_dir() / "index.html");
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_EQ(html.find("<link"), std::string::npos);
  EXPECT_EQ(html.find("http:"), std::string::npos);
  EXPECT_EQ(html.find("https:"), std::string::npos);
  EXPECT_EQ(html.find("//"), std::string::npos);  // no protocol-relative URL either
  EXPECT_EQ(html.find("../"), std::string::npos);
  EXPECT_EQ(html.find("<lamp"), std::string::npos);
  EXPECT_NE(html.find("&lt;lamp &amp; shade&gt;"), std::string::npos);
}

TEST(Report, ImageListedButMissingIsNamedInsteadOfABrokenImage) {
  const fs::path dir = fs::temp_directory_path() / "phong_report_test_missing";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::vector<SceneReport> reports = test::write_report_fixture(dir);
  fs::remove(dir / "01-pass" / "povray.png");
  ASSERT_TRUE(write_reports({reports[0]}, {.report_dir = dir}).empty());
  const std::string html = read(dir / "index.html");
  EXPECT_EQ(html.find("src=\"01-pass/povray.png\""), std::string::npos);
  EXPECT_NE(html.find("povray.png is listed in report.json but missing"), std::string::npos);
}

TEST(Report, ReportsOfAnOlderVersionStillIndex) {
  const fs::path dir = fs::temp_directory_path() / "phong_report_test_v1";
  fs::remove_all(dir);
  fs::create_directories(dir / "old");
  std::ofstream(dir / "old" / "report.json")
      << R"({"scene": "old.json", "passed": false, "error": "", "silhouette_fraction": 0.5, "silhouette_pixels": 9,
            "max_silhouette_fraction": 0.001,
            "comparisons": [{"name": "image", "passed": true, "tolerance_lsb": 1.5, "interior": {"max_lsb": 1.25}}]})";
  ASSERT_TRUE(write_reports({}, {.report_dir = dir}).empty());
  const std::string md = read(dir / "index.md");
  EXPECT_NE(md.find("| [old](old/report.md) | **FAIL** | 1.250 | image: 1.250 | 9 |"), std::string::npos) << md;
}

// ---- the heatmap's legend strip -----------------------------------------------------------------

ImageData read_png(const fs::path& p) {
  ImageData d;
  Diagnostics errors;
  EXPECT_TRUE(read_image(p, d, errors)) << format(errors);
  return d;
}

std::array<int, 3> rgb8(const ImageData& d, int x, int y) {
  const std::size_t p = (static_cast<std::size_t>(y) * static_cast<std::size_t>(d.width) + static_cast<std::size_t>(x)) *
                        static_cast<std::size_t>(d.channels);
  return {static_cast<int>(std::lround(d.pixels[p] * 255)), static_cast<int>(std::lround(d.pixels[p + 1] * 255)),
          static_cast<int>(std::lround(d.pixels[p + 2] * 255))};
}

ImageData flat(int w, int h, float v) {
  ImageData d;
  d.width = w;
  d.height = h;
  d.channels = 3;
  d.pixels.assign(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 3, v);
  return d;
}

TEST(Heatmap, LegendStripGoesBelowAndLeavesTheMapsPixelsAsTheyWere) {
  const fs::path dir = fs::temp_directory_path() / "phong_heatmap_legend";
  fs::create_directories(dir);
  const int w = 160, h = 120;
  const ImageData a = flat(w, h, 0.5f);
  ImageData b = a;
  // Column 0: no difference; column 1: half full scale; column 2: 10 × full scale (clipped).
  const double full = 4 * test::kFixtureLsb;
  for (int y = 0; y < h; ++y) {
    b.pixels[(static_cast<std::size_t>(y) * w + 1) * 3] += static_cast<float>(0.5 * full);
    b.pixels[(static_cast<std::size_t>(y) * w + 2) * 3 + 1] -= static_cast<float>(10 * full);
  }
  std::vector<std::uint8_t> classes(static_cast<std::size_t>(w) * h, 0);
  classes[static_cast<std::size_t>(5 * w + 7)] = 2;  // one shadow_band pixel
  ASSERT_TRUE(write_heatmap(a, b, classes, heatmap_classes(), full, dir / "heatmap.png").empty());
  const ImageData m = read_png(dir / "heatmap.png");
  EXPECT_EQ(m.width, w);
  EXPECT_GT(m.height, h);
  EXPECT_LT(m.height, h + 80);
  // The map: OIIO's inferno, sRGB-encoded: matplotlib's #000004 at 0, #bc3754 at ½, #fcffa4 at 1.
  EXPECT_EQ(rgb8(m, 0, 0), (std::array<int, 3>{0, 0, 4}));
  const auto mid = rgb8(m, 1, 0);
  EXPECT_NEAR(mid[0], 0xbc, 2);
  EXPECT_NEAR(mid[1], 0x37, 2);
  EXPECT_NEAR(mid[2], 0x54, 2);
  EXPECT_EQ(rgb8(m, 2, h - 1), (std::array<int, 3>{0xfc, 0xff, 0xa4}));
  // The class pixel in its colour (display-encoded 0.1, 0.6, 1.0).
  EXPECT_EQ(rgb8(m, 7, 5), (std::array<int, 3>{26, 153, 255}));
  // The strip: a rule, then paper; the class the image shows has its swatch somewhere in it.
  EXPECT_EQ(rgb8(m, w / 2, h), (std::array<int, 3>{102, 102, 102}));
  bool swatch = false;
  for (int y = h + 1; y < m.height; ++y)
    for (int x = 0; x < w; ++x) swatch = swatch || rgb8(m, x, y) == std::array<int, 3>{26, 153, 255};
  EXPECT_TRUE(swatch);
}

TEST(Heatmap, ImageTooNarrowForTheLegendIsWrittenAtItsOwnSize) {
  const fs::path dir = fs::temp_directory_path() / "phong_heatmap_legend";
  fs::create_directories(dir);
  const ImageData a = flat(16, 12, 0.5f);
  ASSERT_TRUE(write_heatmap(a, a, {}, heatmap_classes(), 4 * test::kFixtureLsb, dir / "narrow.png").empty());
  const ImageData m = read_png(dir / "narrow.png");
  EXPECT_EQ(m.width, 16);
  EXPECT_EQ(m.height, 12);
}

// report_folder_problem: a folder that exists or can be made (several levels at once, as
// create_directories makes them) is fine; a file in its place, a file where a folder above it
// would be and a symbolic link to nothing are each named. (A folder this process may not write
// is the access() check folder_problem's test covers; as root it cannot be tested.)
TEST(ReportFolderProblem, NamesAFileInItsPlaceAFileAboveItAndALinkToNothing) {
  const fs::path dir = fs::temp_directory_path() / ("phong_report_folder_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  EXPECT_TRUE(report_folder_problem(dir).empty());
  EXPECT_TRUE(report_folder_problem(dir / "new" / "deeper").empty());
  std::ofstream(dir / "file") << "x";
  const auto message = [](const fs::path& p) {
    const Diagnostics e = report_folder_problem(p);
    EXPECT_EQ(e.size(), 1u) << p;
    if (e.size() == 1) {
      EXPECT_EQ(e[0].location, p.string());
    }
    return e.empty() ? std::string() : e[0].message;
  };
  EXPECT_EQ(message(dir / "file"),
            "cannot write the report into it: it is not a folder (move it away, or give --report another folder)");
  EXPECT_EQ(message(dir / "file" / "r"), "cannot make the report folder: " + (dir / "file").string() + " is not a folder");
  fs::create_symlink("nowhere", dir / "dangling");
  EXPECT_EQ(message(dir / "dangling"), "cannot make the report folder: it is a symbolic link to nothing (to nowhere)");
  fs::remove_all(dir);
}

// validate_report_problem: a scene's report folder is named after its file name without the
// extension, so a.json of two folders would write one folder (the second scene's report
// replacing the first's, and the index showing one); that, and one file given twice (by a path
// through "..", and through a symbolic link of the same name), are refused with both scene
// files named. Scenes of other names share
// the report folder without a problem, and a file where a scene's own folder would be is named.
TEST(ValidateReportProblem, NamesBothScenesOfOneReportFolderAndAFileGivenTwice) {
  const fs::path dir = fs::temp_directory_path() / ("phong_validate_clash_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "b1");
  fs::create_directories(dir / "b2");
  for (const fs::path& p : {dir / "b1" / "a.json", dir / "b2" / "a.json", dir / "b1" / "b.json"}) std::ofstream(p) << "{}";
  fs::create_symlink(dir / "b1" / "a.json", dir / "b2" / "link.json");
  const ValidateOptions options{.report_dir = dir / "rr"};
  EXPECT_TRUE(validate_report_problem({dir / "b1" / "a.json", dir / "b1" / "b.json"}, options).empty());

  const Diagnostics clash = validate_report_problem({dir / "b1" / "a.json", dir / "b1" / "b.json", dir / "b2" / "a.json"}, options);
  ASSERT_EQ(clash.size(), 1u);
  EXPECT_EQ(clash[0].location, (dir / "b2" / "a.json").string());
  EXPECT_EQ(clash[0].message, "its report folder " + (dir / "rr" / "a").string() + " is already written by this run from " +
                                  (dir / "b1" / "a.json").string() +
                                  " (a scene's report folder takes its file name without the extension): rename one of "
                                  "them, or validate them in runs with different --report folders");

  // One file under another name has a report folder of its own: no clash.
  EXPECT_TRUE(validate_report_problem({dir / "b1" / "a.json", dir / "b2" / "link.json"}, options).empty());
  for (const fs::path& again : {dir / "b1" / ".." / "b1" / "a.json", dir / "b3" / "a.json"}) {
    if (again.parent_path() == dir / "b3") {
      fs::create_directories(dir / "b3");
      fs::create_symlink(dir / "b1" / "a.json", again);
    }
    const Diagnostics twice = validate_report_problem({dir / "b1" / "a.json", again}, options);
    ASSERT_EQ(twice.size(), 1u) << again;
    EXPECT_EQ(twice[0].location, again.string());
    EXPECT_EQ(twice[0].message, "is given twice (also as " + (dir / "b1" / "a.json").string() +
                                    "), and both would write the report folder " + (dir / "rr" / "a").string() +
                                    ": give each scene once");
  }

  fs::create_directories(dir / "rr");
  std::ofstream(dir / "rr" / "b") << "x";  // where b.json's report folder would be
  const Diagnostics taken = validate_report_problem({dir / "b1" / "a.json", dir / "b1" / "b.json"}, options);
  ASSERT_EQ(taken.size(), 1u);
  EXPECT_EQ(taken[0].location, (dir / "rr" / "b").string());
  // The report folder itself a file: one problem, not one per scene.
  EXPECT_EQ(validate_report_problem({dir / "b1" / "a.json", dir / "b1" / "b.json"}, {.report_dir = dir / "b1" / "a.json"}).size(),
            1u);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace phong
