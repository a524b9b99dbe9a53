// phong compare's core (validation/compare_image.h): phong's own render, written in each format
// and read back, passes; one interior pixel changed fails by its LSB and is named; an edge pixel
// changed is excluded and counted; the encoding decides sRGB against linear; a different aspect
// ratio is "sizes differ" (3) and an unreadable file 4.
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "image/image_io.h"
#include "renderer/render.h"
#include "scene/loader.h"
#include "tests/support/requirements.h"
#include "validation/compare_image.h"

namespace phong {
namespace {

namespace fs = std::filesystem;

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("phong_compare_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// A 40×30 sphere over a plane, one light: large interior areas on both objects and the sky.
fs::path write_scene(const fs::path& dir) {
  const fs::path p = dir / "scene.json";
  std::ofstream(p) << R"({ "format": "phong-scene", "version": 1,
    "output": { "width": 40, "height": 30 },
    "camera": { "position": [0, 1, 5], "look_at": [0, 0, 0], "fov": 40 },
    "background": [0.1, 0.2, 0.3],
    "materials": { "m": { "color": [0.8, 0.4, 0.2], "ka": 0.1, "kd": 0.7, "ks": 0.4, "n": 20 } },
    "lights": [ { "type": "point", "position": [3, 4, 3] } ],
    "objects": [ { "name": "ball", "type": "sphere", "radius": 1, "material": "m" },
                 { "name": "floor", "type": "plane", "point": [0, -1, 0], "normal": [0, 1, 0], "material": "m" } ] })";
  return p;
}

ImageLayers render_scene(const fs::path& scene_file, int width = 0, int height = 0) {
  LoadResult loaded = load_scene_file(scene_file);
  EXPECT_TRUE(loaded.ok()) << format(loaded.errors);
  Output out = loaded.scene.output;
  if (width > 0) out.width = width, out.height = height;
  return render(compile(loaded.scene, out), {.threads = 2});
}

fs::path write(const ImageLayers& im, const fs::path& path, int bits = 0) {
  const Diagnostics e = write_image(im, path, {.bits = bits});
  EXPECT_TRUE(e.empty()) << format(e);
  return path;
}

CompareOptions quiet() {
  CompareOptions o;
  o.threads = 2;
  o.diagnose = false;
  return o;
}

// Adds `lsb` steps of 1/65535 to the green channel of pixel (x, y) of a 16-bit PNG.
void nudge16(const fs::path& png, int x, int y, int lsb) {
  ImageData d;
  Diagnostics e;
  ASSERT_TRUE(read_image(png, d, e)) << format(e);
  ImageLayers im;
  im.width = d.width;
  im.height = d.height;
  im.color.resize(static_cast<std::size_t>(d.width * d.height * 3));
  for (std::size_t i = 0; i < im.color.size(); ++i) im.color[i] = d.pixels[i / 3 * static_cast<std::size_t>(d.channels) + i % 3];
  im.color[static_cast<std::size_t>((y * d.width + x) * 3 + 1)] += static_cast<float>(lsb / 65535.0);
  write(im, png, 16);
}

struct Fixture {
  fs::path dir, scene, png16;
  CompareReport clean;
  int ix = -1, iy = -1, ex = -1, ey = -1;  // an interior and an edge pixel
};

Fixture fixture(const std::string& name) {
  Fixture f;
  f.dir = temp_dir(name);
  f.scene = write_scene(f.dir);
  f.png16 = write(render_scene(f.scene), f.dir / "phong16.png", 16);
  f.clean = compare_image(f.scene, f.png16, quiet());
  for (int y = 0; y < f.clean.height; ++y)
    for (int x = 0; x < f.clean.width; ++x) {
      const bool edge = f.clean.edge[static_cast<std::size_t>(y * f.clean.width + x)] != 0;
      if (edge && f.ex < 0) f.ex = x, f.ey = y;
      // An interior pixel on the ball, well inside (its 5×5 neighbourhood interior too).
      if (!edge && f.ix < 0 && y > 10 && x > 15) {
        bool inside = true;
        for (int dy = -2; dy <= 2; ++dy)
          for (int dx = -2; dx <= 2; ++dx) inside = inside && !f.clean.edge[static_cast<std::size_t>((y + dy) * f.clean.width + x + dx)];
        if (inside) f.ix = x, f.iy = y;
      }
    }
  return f;
}

TEST(CompareImage, PhongsOwn16BitPngPassesWithNoInteriorFailure) {
  const Fixture f = fixture("own16");
  const CompareReport& r = f.clean;
  ASSERT_TRUE(r.errors.empty()) << format(r.errors);
  EXPECT_EQ(r.status, CompareStatus::pass);
  EXPECT_EQ(r.encoding, ImageEncoding::linear);
  EXPECT_EQ(r.bits, 16);
  EXPECT_FALSE(r.float_format);
  EXPECT_DOUBLE_EQ(r.fail_lsb, 1);
  EXPECT_EQ(r.over_fail, 0);
  EXPECT_LE(r.stats.max, 1.0);
  EXPECT_GT(r.edge_pixels, 0);
  EXPECT_GT(r.interior_pixels, r.edge_pixels);
  EXPECT_EQ(r.interior_pixels + r.edge_pixels, 40 * 30);
  ASSERT_GE(f.ix, 0);
  ASSERT_GE(f.ex, 0);
}

TEST(CompareImage, OneInteriorPixelThreeLsbOffFailsAndIsNamed) {
  const Fixture f = fixture("plus3");
  nudge16(f.png16, f.ix, f.iy, 3);
  const CompareReport r = compare_image(f.scene, f.png16, quiet());
  EXPECT_EQ(r.status, CompareStatus::failure);
  EXPECT_EQ(r.over_fail, 1);
  ASSERT_FALSE(r.worst.empty());
  EXPECT_EQ(r.worst[0].x, f.ix);
  EXPECT_EQ(r.worst[0].y, f.iy);
  EXPECT_EQ(r.worst[0].channel, 1);
  EXPECT_NEAR(r.worst[0].error_lsb, 3, 1.0);  // 3 added to a value already within 1 LSB
  EXPECT_TRUE(r.worst[0].over_fail);
  EXPECT_EQ(r.worst[0].objects, std::vector<std::string>{"ball"});
  EXPECT_NE(compare_explain_command(r, r.worst[0].x, r.worst[0].y).find("phong explain "), std::string::npos);
  // --fail-percent: one pixel of 1000-odd is within 1 %: a warning, not a failure (idiff).
  CompareOptions o = quiet();
  o.fail_percent = 1;
  EXPECT_EQ(compare_image(f.scene, f.png16, o).status, CompareStatus::warning);
  o.fail_percent = 0;
  o.fail_lsb = 5;  // above the error: within --fail, over --warn (1 LSB)
  EXPECT_EQ(compare_image(f.scene, f.png16, o).status, CompareStatus::warning);
}

TEST(CompareImage, OneLsbPassesByDefaultAndWarnsUnderAStricterWarn) {
  const Fixture f = fixture("plus1");
  // The pixel's exact difference before the nudge is 0 (phong's own file): after it, 1 LSB.
  nudge16(f.png16, f.ix, f.iy, 1);
  const CompareReport r = compare_image(f.scene, f.png16, quiet());
  EXPECT_EQ(r.status, CompareStatus::pass) << r.stats.max;
  CompareOptions o = quiet();
  o.warn_lsb = 0.5;
  const CompareReport w = compare_image(f.scene, f.png16, o);
  EXPECT_EQ(w.status, CompareStatus::warning);
  EXPECT_EQ(w.over_fail, 0);
  EXPECT_GE(w.over_warn, 1);
}

TEST(CompareImage, AChangedEdgePixelIsExcludedAndCounted) {
  const Fixture f = fixture("edge");
  nudge16(f.png16, f.ex, f.ey, 20000);
  const CompareReport r = compare_image(f.scene, f.png16, quiet());
  EXPECT_EQ(r.status, CompareStatus::pass);
  EXPECT_EQ(r.edge_pixels, f.clean.edge_pixels);
  EXPECT_LE(r.stats.max, 1.0);
}

TEST(CompareImage, EightBitSrgbPngPassesDecodedAsSrgbAndFailsReadAsLinear) {
  const fs::path dir = temp_dir("srgb8");
  const fs::path scene = write_scene(dir);
  const fs::path png = write(render_scene(scene), dir / "phong8.png");
  const CompareReport r = compare_image(scene, png, quiet());
  EXPECT_EQ(r.encoding, ImageEncoding::srgb);
  EXPECT_EQ(r.bits, 8);
  EXPECT_EQ(r.status, CompareStatus::pass) << r.stats.max;
  EXPECT_LE(r.stats.max, 1.0);
  CompareOptions o = quiet();
  o.encoding = ImageEncoding::linear;
  const CompareReport linear = compare_image(scene, png, o);
  EXPECT_EQ(linear.encoding, ImageEncoding::linear);
  EXPECT_EQ(linear.status, CompareStatus::failure);
  EXPECT_GT(linear.stats.max, 10);
}

TEST(CompareImage, SixteenBitPngThatDoesNotDeclareLinearIsTakenAsSrgb) {
  // oiiotool widens phong's 8-bit sRGB PNG to 16 bits and keeps its sRGB declaration: a display
  // image, so sRGB by default. Each value is then an 8-bit step v·257, within half an 8-bit
  // step (128.5 LSB of 16 bits) of phong's value, plus phong's own rounding: ≤ 129.5 LSB. Read
  // as linear it would be off by far more (0.5 in sRGB is 0.214 linear: ~18900 LSB).
  PHONG_REQUIRE(std::system("command -v oiiotool > /dev/null 2>&1") == 0, "oiiotool (Debian package openimageio-tools)");
  const fs::path dir = temp_dir("srgb16");
  const fs::path scene = write_scene(dir);
  const fs::path png8 = write(render_scene(scene), dir / "phong8.png");
  const fs::path png16 = dir / "wide16.png";
  ASSERT_EQ(std::system(("oiiotool '" + png8.string() + "' -d uint16 -o '" + png16.string() + "'").c_str()), 0);
  const CompareReport r = compare_image(scene, png16, quiet());
  ASSERT_TRUE(r.errors.empty()) << format(r.errors);
  EXPECT_EQ(r.encoding, ImageEncoding::srgb) << r.encoding_reason;
  EXPECT_EQ(r.bits, 16);
  EXPECT_LE(r.stats.max, 129.5);
  CompareOptions o = quiet();
  o.encoding = ImageEncoding::linear;
  EXPECT_GT(compare_image(scene, png16, o).stats.max, 1000);
}

TEST(CompareImage, FloatExrPassesExactly) {
  const fs::path dir = temp_dir("exr");
  const fs::path scene = write_scene(dir);
  const fs::path exr = write(render_scene(scene), dir / "phong.exr");
  const CompareReport r = compare_image(scene, exr, quiet());
  EXPECT_TRUE(r.float_format);
  EXPECT_EQ(r.encoding, ImageEncoding::linear);
  EXPECT_EQ(r.status, CompareStatus::pass);
  EXPECT_EQ(r.stats.max, 0);
}

TEST(CompareImage, RendersAtTheImagesSizeAndRefusesAnotherAspect) {
  const fs::path dir = temp_dir("size");
  const fs::path scene = write_scene(dir);
  // Twice the scene's size, same aspect: compared at 80×60.
  const CompareReport big = compare_image(scene, write(render_scene(scene, 80, 60), dir / "big.exr"), quiet());
  EXPECT_EQ(big.status, CompareStatus::pass);
  EXPECT_EQ(big.width, 80);
  EXPECT_EQ(big.height, 60);
  EXPECT_NE(compare_explain_command(big, 1, 2).find("--width 80 --height 60"), std::string::npos);
  // 40×20 is not 4:3.
  const CompareReport wide = compare_image(scene, write(render_scene(scene, 40, 20), dir / "wide.png"), quiet());
  EXPECT_EQ(wide.status, CompareStatus::sizes_differ);
  EXPECT_EQ(static_cast<int>(wide.status), 3);
  ASSERT_FALSE(wide.errors.empty());
  EXPECT_NE(wide.errors[0].message.find("40x20"), std::string::npos) << wide.errors[0].message;
}

TEST(CompareImage, UnreadableImageOrSceneIsStatusFour) {
  const fs::path dir = temp_dir("unreadable");
  const fs::path scene = write_scene(dir);
  std::ofstream(dir / "junk.png") << "not an image";
  const CompareReport junk = compare_image(scene, dir / "junk.png", quiet());
  EXPECT_EQ(static_cast<int>(junk.status), 4);
  ASSERT_FALSE(junk.errors.empty());
  EXPECT_NE(junk.errors[0].location.find("junk.png"), std::string::npos);
  const fs::path png = write(render_scene(scene), dir / "ok.png");
  const CompareReport missing = compare_image(dir / "no-such-scene.json", png, quiet());
  EXPECT_EQ(static_cast<int>(missing.status), 4);
  ASSERT_FALSE(missing.errors.empty());
  EXPECT_NE(missing.errors[0].location.find("no-such-scene.json"), std::string::npos);
}

// A 16-bit file holding 8-bit values widened (each sample k·257) fails at 16-bit precision, and
// the thresholds say why; a true 16-bit image of the same scene does not get the note.
TEST(CompareImage, SaysWhenA16BitImageHoldsWidened8BitValues) {
  const fs::path dir = temp_dir("widened");
  const fs::path scene = write_scene(dir);
  ImageLayers im = render_scene(scene);
  const fs::path full = write(im, dir / "full.png", 16);
  for (float& v : im.color) v = static_cast<float>(std::round(std::clamp(v, 0.0f, 1.0f) * 255.0f) * 257.0 / 65535.0);
  const fs::path widened = write(im, dir / "widened.png", 16);
  const CompareReport r = compare_image(scene, widened, quiet());
  EXPECT_EQ(r.status, CompareStatus::failure);
  EXPECT_NE(r.threshold_reason.find("multiple of 257"), std::string::npos) << r.threshold_reason;
  const CompareReport f = compare_image(scene, full, quiet());
  EXPECT_EQ(f.threshold_reason.find("multiple of 257"), std::string::npos) << f.threshold_reason;
}

// A grey image, with or without alpha, is compared as R = G = B (its alpha never stands for a
// colour channel) and the encoding's reason says so; colour beside an alpha below 1 is compared
// as stored (OpenImageIO would multiply it by the alpha): a grey scene's grey+alpha PNG passes.
TEST(CompareImage, AGreyImageIsComparedAsItsGreyInEveryChannel) {
  const fs::path dir = temp_dir("grey");
  const fs::path scene = dir / "grey.json";  // write_scene's scene in greys
  std::ofstream(scene) << R"({ "format": "phong-scene", "version": 1, "output": { "width": 40, "height": 30 },
    "camera": { "position": [0, 1, 5], "look_at": [0, 0, 0], "fov": 40 }, "background": [0.2, 0.2, 0.2],
    "materials": { "m": { "color": [0.7, 0.7, 0.7], "ka": 0.1, "kd": 0.7, "ks": 0.4, "n": 20 } },
    "lights": [ { "type": "point", "position": [3, 4, 3] } ],
    "objects": [ { "type": "sphere", "radius": 1, "material": "m" },
                 { "type": "plane", "point": [0, -1, 0], "normal": [0, 1, 0], "material": "m" } ] })";
  const fs::path rgb = write(render_scene(scene), dir / "rgb.png", 8);
  for (const char* channels : {"R", "R,A=0.25", "R,G,B,A=0.25"}) {
    const fs::path grey = dir / (std::string(channels) + ".png");
    // Written as stored: oiiotool would otherwise divide the colour by the alpha it adds.
    ASSERT_EQ(std::system(("oiiotool --no-autopremult '" + rgb.string() + "' --ch " + channels +
                           " --attrib oiio:UnassociatedAlpha 1 -o '" + grey.string() + "'")
                              .c_str()),
              0);
    const CompareReport r = compare_image(scene, grey, quiet());
    const bool one_channel = std::string(channels).find('G') == std::string::npos;
    EXPECT_EQ(r.encoding_reason.find("compared as R = G = B") != std::string::npos, one_channel) << r.encoding_reason;
    // The scene's object is grey (R = G = B), so its grey image is phong's.
    EXPECT_EQ(r.status, CompareStatus::pass) << channels << ": max " << r.stats.max << " LSB";
  }
}

TEST(CompareImage, ReportHoldsStatusThresholdsStatsDiagnosisAndExplainHints) {
  const Fixture f = fixture("report");
  nudge16(f.png16, f.ix, f.iy, 3);
  CompareOptions o = quiet();
  o.diagnose = true;
  o.report_dir = f.dir / "report";
  const CompareReport r = compare_image(f.scene, f.png16, o);
  ASSERT_TRUE(r.errors.empty()) << format(r.errors);
  // kCompareReportFiles, which compare_report_problem checks the inputs against, is every file written.
  std::vector<std::string> listed(std::begin(kCompareReportFiles), std::end(kCompareReportFiles)), written = r.files;
  std::sort(listed.begin(), listed.end());
  std::sort(written.begin(), written.end());
  EXPECT_EQ(written, listed);
  std::vector<std::string> in_folder;
  for (const auto& entry : fs::directory_iterator(o.report_dir)) in_folder.push_back(entry.path().filename().string());
  std::sort(in_folder.begin(), in_folder.end());
  EXPECT_EQ(in_folder, listed);
  std::ifstream in(o.report_dir / "report.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["status"], "FAILURE");
  EXPECT_EQ(j["exit_status"], 2);
  EXPECT_EQ(j["thresholds"]["fail_lsb"], 1.0);
  EXPECT_TRUE(j["thresholds"]["reason"].is_string());
  EXPECT_EQ(j["stats"]["pixels_over_fail"], 1);
  EXPECT_EQ(j["edge_pixels"], r.edge_pixels);
  EXPECT_TRUE(j["diagnosis"].is_array());
  ASSERT_FALSE(j["worst"].empty());
  EXPECT_EQ(j["worst"][0]["x"], f.ix);
  EXPECT_NE(j["worst"][0]["explain"].get<std::string>().find("phong explain"), std::string::npos);
  std::ifstream md(o.report_dir / "report.md");
  const std::string text((std::istreambuf_iterator<char>(md)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("FAILURE"), std::string::npos);
  std::string pixel = "(";
  pixel += std::to_string(f.ix);
  pixel += ", ";
  pixel += std::to_string(f.iy);
  pixel += ")";
  EXPECT_NE(text.find(pixel), std::string::npos) << pixel;
  // The diagnosis, the report's "why", comes first: before the thresholds (and the images).
  ASSERT_NE(text.find("## Diagnosis"), std::string::npos);
  EXPECT_LT(text.find("## Diagnosis"), text.find("## Thresholds"));
  std::ifstream html_in(o.report_dir / "report.html");
  const std::string html((std::istreambuf_iterator<char>(html_in)), std::istreambuf_iterator<char>());
  ASSERT_NE(html.find("<h3>Diagnosis</h3>"), std::string::npos);
  EXPECT_LT(html.find("<h3>Diagnosis</h3>"), html.find("<div class=\"images\">"));
}

// A report folder that cannot be written, or whose files would replace the scene or the image
// under test (image.png, report.json), is refused before anything is rendered: status
// unreadable (4), the input untouched and nothing written. Links count (same_file): the folder
// reached through a symbolic link, the image given as a link into the folder, and a link in the
// folder to the image are refused too. Another folder gets the report.
TEST(CompareImage, ReportThatCannotBeWrittenOrWouldReplaceAnInputIsRefusedBeforeTheRender) {
  const fs::path dir = temp_dir("report_inputs");
  const fs::path scene = write_scene(dir);
  fs::create_directories(dir / "r");
  const fs::path image = write(render_scene(scene), dir / "r" / "image.png", 16);
  const auto bytes = [](const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  };
  const std::string original = bytes(image);
  CompareOptions o = quiet();
  int renders = 0;
  o.tile_done = [&](int, int) { ++renders; };
  fs::create_directory_symlink(dir / "r", dir / "r-link");
  fs::create_symlink(image, dir / "link.png");
  fs::create_directories(dir / "linked");
  fs::create_symlink(image, dir / "linked" / "image.png");
  const std::pair<fs::path, fs::path> refused[] = {
      {dir / "r", image}, {dir / "r-link", image}, {dir / "r", dir / "link.png"}, {dir / "linked", image}};
  for (const auto& [report_dir, tested] : refused) {
    o.report_dir = report_dir;
    const CompareReport r = compare_image(scene, tested, o);
    EXPECT_EQ(r.status, CompareStatus::unreadable) << report_dir;
    ASSERT_EQ(r.errors.size(), 1u) << format(r.errors);
    EXPECT_EQ(r.errors[0].location, tested.string());
    EXPECT_EQ(r.errors[0].message, "is the image under test, and the report would replace it with its image.png in " +
                                       report_dir.string() + ": give --report another folder");
  }
  // The scene as report.json of the folder.
  fs::copy_file(scene, dir / "r" / "report.json");
  o.report_dir = dir / "r";
  const CompareReport scene_in_folder = compare_image(dir / "r" / "report.json", dir / "link.png", o);
  ASSERT_EQ(scene_in_folder.errors.size(), 2u) << format(scene_in_folder.errors);
  EXPECT_EQ(scene_in_folder.errors[0].message, "is the scene, and the report would replace it with its report.json in " +
                                                   (dir / "r").string() + ": give --report another folder");
  // A file where the folder would be.
  std::ofstream(dir / "file") << "x";
  o.report_dir = dir / "file";
  const CompareReport file = compare_image(scene, image, o);
  ASSERT_EQ(file.errors.size(), 1u);
  EXPECT_EQ(file.errors[0].location, (dir / "file").string());
  EXPECT_EQ(renders, 0);
  EXPECT_EQ(bytes(image), original);
  EXPECT_EQ(bytes(dir / "r" / "report.json"), bytes(scene));
  EXPECT_EQ(bytes(dir / "file"), "x");

  EXPECT_TRUE(fs::is_symlink(dir / "linked" / "image.png"));

  o.report_dir = dir / "elsewhere";
  const CompareReport elsewhere = compare_image(scene, image, o);
  EXPECT_TRUE(elsewhere.errors.empty()) << format(elsewhere.errors);
  EXPECT_EQ(elsewhere.status, CompareStatus::pass);
  EXPECT_TRUE(fs::exists(dir / "elsewhere" / "image.png"));
  EXPECT_EQ(bytes(image), original);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace phong
