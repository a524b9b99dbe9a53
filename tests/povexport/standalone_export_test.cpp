// End-to-end tests of an export a user runs alone (write_export's OUT.pov, OUT.sh, includes),
// with the real POV-Ray and oiiotool: the driver's frames are the passes' images bit for bit,
// the script's final image is the harness's sum, and oiiotool's box resize is the exact mean of
// each N×N block. A missing tool skips, or fails under CI=true.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <set>

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include "image/compare.h"
#include "image/image_io.h"
#include "povexport/exporter.h"
#include "povray_runner.h"
#include "test_scenes.h"
#include "validation/povray_runner.h"

namespace phong::pov {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// A fresh folder whose path holds a space, as users' folders do; removed unless the test failed.
struct Folder {
  fs::path path;
  explicit Folder(const std::string& tag)
      : path(fs::temp_directory_path() / ("phong_standalone_" + std::to_string(::getpid())) / ("my " + tag)) {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~Folder() {
    std::error_code ec;
    if (!::testing::Test::HasFailure()) fs::remove_all(path.parent_path(), ec);
  }
};

std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

// Runs argv (no shell) from the folder `cwd`, output to `log`; returns the exit status.
int run_program(const std::vector<std::string>& argv, const fs::path& cwd, const fs::path& log) {
  std::string command = "cd " + shell_quote(cwd.string()) + " &&";
  for (const std::string& a : argv) {
    command += ' ';  // appended piecewise: GCC 12 warns falsely (-Wrestrict) on " " + std::string
    command += shell_quote(a);
  }
  command += " > " + shell_quote(log.string()) + " 2>&1";
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

ImageData read_or_fail(const fs::path& path) {
  ImageData img;
  Diagnostics errors;
  EXPECT_TRUE(read_image(path, img, errors)) << format(errors);
  return img;
}

double srgb_encode(double v) {
  v = std::clamp(v, 0.0, 1.0);
  return v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1 / 2.4) - 0.055;
}

// The harness's combination (validation/harness.cpp): Σ over the beauty passes of
// box_downsample(range × image), from the images OUT.sh rendered.
ImageData harness_sum(const Export& e, const fs::path& out_pov) {
  ImageData sum;
  for (const Pass& p : e.passes) {
    if (p.kind != PassKind::beauty) continue;
    ImageData img = read_or_fail(pass_files(e, p, out_pov).image);
    for (float& v : img.pixels) v = static_cast<float>(v * e.range);
    img = box_downsample(img, p.downsample);
    if (sum.pixels.empty()) sum = img;
    else
      for (std::size_t i = 0; i < sum.pixels.size(); ++i) sum.pixels[i] += img.pixels[i];
  }
  return sum;
}

TEST(StandaloneExport, DriverFramesAreTheSeparatePassImagesBitForBit) {
  PHONG_REQUIRE_POVRAY();
  // Windowed light (its own pass), a second light, 2×2 samples, two objects sharing one mesh and
  // a third mesh, the id pass: 4 passes at 32×24. The driver renders them in one POV-Ray process
  // as frames 1-4; each pass file rendered alone must give the same 16-bit samples.
  const Folder dir("driver");
  ExportOptions o;
  o.id_pass = true;
  const Export e = export_scene(test::multipass_mesh_scene(), o);
  ASSERT_TRUE(e.errors.empty()) << format(e.errors);
  ASSERT_EQ(e.passes.size(), 4u);
  const fs::path out = dir.path / "my scene.pov";
  ASSERT_TRUE(write_export(e, out).empty());
  const fs::path povray = *test::find_povray();

  // Run from another folder: POV-Ray finds the pass files and includes through +L.
  const auto t0 = Clock::now();
  const fs::path last = pass_files(e, e.passes.back(), out).image;
  const Diagnostics driver = run_povray(povray, driver_arguments(e, out, dir.path / "my scene.frame.png"), out, last,
                                        dir.path / "driver.log");
  const double driver_s = seconds_since(t0);
  ASSERT_TRUE(driver.empty()) << format(driver);

  const auto t1 = Clock::now();
  for (const Pass& p : e.passes) {
    const fs::path sdl = pass_files(e, p, out).sdl, png = dir.path / ("alone " + p.name + ".png");
    const Diagnostics alone = run_povray(povray, povray_arguments(p, sdl, png), sdl, png, dir.path / ("alone " + p.name + ".log"));
    ASSERT_TRUE(alone.empty()) << format(alone);
  }
  const double alone_s = seconds_since(t1);
  std::printf("[ timing   ] %zu passes at %dx%d: driver, one POV-Ray process %.3f s; one process per pass %.3f s\n",
              e.passes.size(), e.passes[0].width, e.passes[0].height, driver_s, alone_s);

  for (const Pass& p : e.passes) {
    std::string error;
    const auto frame = test::read_png16(pass_files(e, p, out).image, error);
    const auto alone = test::read_png16(dir.path / ("alone " + p.name + ".png"), error);
    ASSERT_TRUE(frame && alone) << error;
    EXPECT_EQ(frame->width, 32);
    EXPECT_EQ(frame->height, 24);
    EXPECT_EQ(frame->rgb, alone->rgb) << "pass " << p.name;
    EXPECT_NE(std::count(frame->rgb.begin(), frame->rgb.end(), 0), static_cast<long>(frame->rgb.size()))
        << "pass " << p.name << " is black";
  }
  // The id frame shows every object: the meshes came through their includes.
  std::string error;
  const auto id = test::read_png16(pass_files(e, e.passes.back(), out).image, error);
  ASSERT_TRUE(id) << error;
  std::set<int> seen;
  for (int y = 0; y < id->height; ++y)
    for (int x = 0; x < id->width; ++x) seen.insert(decode_object_id(id->at(x, y, 0), id->at(x, y, 1)));
  EXPECT_EQ(seen, (std::set<int>{-1, 0, 1, 2, 3, 4}));
}

TEST(StandaloneExport, DriverWithoutFramesStopsWithAMessageNamingTheFrames) {
  PHONG_REQUIRE_POVRAY();
  // Rendered as a still (frame_number 0), the driver has no pass to include: an #error says how.
  const Folder dir("still");
  ExportOptions o;
  o.per_light = true;
  const Export e = export_scene(test::e0_scene(), o);
  const fs::path out = dir.path / "x.pov";
  ASSERT_TRUE(write_export(e, out).empty());
  const Diagnostics d =
      run_povray(*test::find_povray(), povray_arguments(e.passes[0], out, dir.path / "x.png"), out, dir.path / "x.png",
                 dir.path / "x.log");
  ASSERT_EQ(d.size(), 1u);
  EXPECT_NE(d[0].message.find("#error directive: this export has 2 passes: render frames 1 to 2"), std::string::npos)
      << d[0].message;
}

TEST(StandaloneExport, ScriptWritesRangeTimesTheBoxFilteredSumOfTheBeautyPasses) {
  PHONG_REQUIRE_TOOL(test::find_on_path("povray"), "POV-Ray (`povray` on PATH, which the script runs)");
  PHONG_REQUIRE_OIIOTOOL();
  // The multi-pass mesh scene with range 2 and the id pass; OUT.sh run from another folder.
  // Its OUT.final.exr must equal the harness's range × Σ box_downsample(pass) within ½ LSB of
  // 16-bit output per summed pass (the bound of the validation's tolerance); the two compute
  // the same sums in another order in float, so the measured difference is far smaller.
  const Folder dir("script");
  ExportOptions o;
  o.id_pass = true;
  o.range = 2;
  const Export e = export_scene(test::multipass_mesh_scene(), o);
  ASSERT_TRUE(e.errors.empty()) << format(e.errors);
  const fs::path out = dir.path / "my scene.pov";
  ASSERT_TRUE(write_export(e, out).empty());
  ASSERT_EQ(run_program({"/bin/sh", (dir.path / "my scene.sh").string()}, "/", dir.path / "script.log"), 0)
      << "see " << (dir.path / "script.log");

  const ImageData final_exr = read_or_fail(dir.path / "my scene.final.exr");
  const ImageData final_png = read_or_fail(dir.path / "my scene.final.png");
  const ImageData expected = harness_sum(e, out);
  ASSERT_EQ(final_exr.width, 16);
  ASSERT_EQ(final_exr.height, 12);
  ASSERT_EQ(final_exr.channels, 3);
  ASSERT_EQ(final_png.width, 16);
  ASSERT_EQ(expected.pixels.size(), final_exr.pixels.size());
  const int beauty = 3;
  const double lsb = e.range / 65535.0, bound = beauty * 0.5 * lsb;
  double worst = 0, largest = 0;
  for (std::size_t i = 0; i < expected.pixels.size(); ++i) {
    const double d = std::abs(static_cast<double>(final_exr.pixels[i]) - expected.pixels[i]);
    worst = std::max(worst, d);
    largest = std::max(largest, static_cast<double>(expected.pixels[i]));
    EXPECT_LE(d, bound) << "sample " << i;
    // The display PNG is the same image, clipped and sRGB-encoded to 8 bits (rounded to nearest).
    EXPECT_NEAR(final_png.pixels[i] * 255.0, 255.0 * srgb_encode(final_exr.pixels[i]), 0.5 + 1e-3) << "sample " << i;
  }
  EXPECT_GT(largest, 1.0) << "values above 1 come back unclipped through range";
  std::printf("[ measured ] script vs harness sum: max |difference| %.3g LSB16 x range (bound %.1f)\n", worst / lsb,
              bound / lsb);
}

TEST(StandaloneExport, OiiotoolBoxResizeIsTheExactMeanOfEachBlock) {
  PHONG_REQUIRE_OIIOTOOL();
  // Two 15×9 16-bit passes of random samples, N = 3, range 4, combined by the script's oiiotool
  // arguments. By hand: final(x,y) = 4 × Σ_p (1/9) Σ_{i,j<3} v_p(3x+i, 3y+j)/65535, in double.
  // oiiotool works in float32: a few roundings of relative 2^-24 on values up to 8, so within
  // 1e-5 (0.16 LSB16 × range); a wider or offset filter would be off by whole LSBs. phong's own
  // box_downsample (the harness's) must agree as closely.
  const Folder dir("box");
  Scene s = test::e0_scene();
  s.output = {5, 3, 3};
  ExportOptions o;
  o.per_light = true;
  o.range = 4;
  const Export e = export_scene(s, o);
  ASSERT_EQ(e.passes.size(), 2u);
  const fs::path out = dir.path / "b.pov";
  std::mt19937 rng(12345);
  std::uniform_int_distribution<int> sample(0, 65535);
  std::vector<std::vector<int>> v(2);
  for (std::size_t p = 0; p < 2; ++p) {
    ImageLayers img;
    img.width = 15;
    img.height = 9;
    for (int i = 0; i < 15 * 9 * 3; ++i) {
      v[p].push_back(p == 0 && i < 9 ? 65535 : sample(rng));  // a full-scale corner too
      img.color.push_back(static_cast<float>(v[p].back() / 65535.0));
    }
    const Diagnostics w = write_image(img, pass_files(e, e.passes[p], out).image, {.bits = 16});
    ASSERT_TRUE(w.empty()) << format(w);
  }
  std::vector<std::string> argv = {"oiiotool"};
  for (const std::string& a : oiiotool_arguments(e, out)) argv.push_back(a);
  ASSERT_EQ(run_program(argv, dir.path, dir.path / "oiiotool.log"), 0) << "see " << (dir.path / "oiiotool.log");

  const ImageData got = read_or_fail(dir.path / "b.final.exr");
  const ImageData harness = harness_sum(e, out);
  ASSERT_EQ(got.width, 5);
  ASSERT_EQ(got.height, 3);
  double worst = 0, worst_harness = 0;
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 5; ++x)
      for (int c = 0; c < 3; ++c) {
        double hand = 0;
        for (std::size_t p = 0; p < 2; ++p)
          for (int j = 0; j < 3; ++j)
            for (int i = 0; i < 3; ++i) hand += v[p][static_cast<std::size_t>(((3 * y + j) * 15 + 3 * x + i) * 3 + c)] / 65535.0;
        hand *= 4.0 / 9.0;
        const std::size_t at = static_cast<std::size_t>((y * 5 + x) * 3 + c);
        worst = std::max(worst, std::abs(got.pixels[at] - hand));
        worst_harness = std::max(worst_harness, std::abs(harness.pixels[at] - hand));
        EXPECT_NEAR(got.pixels[at], hand, 1e-5) << x << "," << y << " channel " << c;
        EXPECT_NEAR(harness.pixels[at], hand, 1e-5) << x << "," << y << " channel " << c;
      }
  std::printf("[ measured ] box resize vs hand mean: oiiotool %.3g, box_downsample %.3g (absolute, values up to 8)\n", worst,
              worst_harness);
}

}  // namespace
}  // namespace phong::pov
