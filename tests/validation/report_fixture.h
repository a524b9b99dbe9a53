// A synthetic report folder for the report tests, made without POV-Ray: hand-filled
// SceneReports (a PASS, a FAIL with classes and findings, an ERROR, and a PASS too narrow
// for the heatmap's legend strip) and small images written through the project's image API,
// then write_reports() over them.
#pragma once

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "image/compare.h"
#include "image/image_io.h"
#include "validation/harness.h"

namespace phong::test {

inline constexpr double kFixtureLsb = 1.0 / 65535.0;

// A smooth picture: a lit disc on a gradient, so the page shows something recognisable.
inline ImageData fixture_picture(int w, int h, float shift) {
  ImageData d;
  d.width = w;
  d.height = h;
  d.channels = 3;
  d.pixels.resize(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const float u = (static_cast<float>(x) + 0.5f) / static_cast<float>(w) - 0.5f;
      const float v = (static_cast<float>(y) + 0.5f) / static_cast<float>(h) - 0.5f;
      const bool disc = u * u + v * v < 0.09f;
      const std::size_t p = (static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x)) * 3;
      d.pixels[p + 0] = disc ? 0.8f - v + shift : 0.15f + 0.1f * v;
      d.pixels[p + 1] = disc ? 0.35f - 0.5f * v : 0.2f + 0.1f * v;
      d.pixels[p + 2] = disc ? 0.2f : 0.35f + 0.1f * v;
    }
  return d;
}

inline ImageLayers fixture_layers(const ImageData& d) {
  ImageLayers im;
  im.width = d.width;
  im.height = d.height;
  im.color.assign(d.pixels.begin(), d.pixels.end());
  return im;
}

inline Comparison fixture_comparison(const std::string& name, int light, double max, double tolerance, int x, int y) {
  Comparison c;
  c.name = name;
  c.light = light;
  c.tolerance = tolerance;
  c.tolerance_reason = "½ LSB of 16-bit rounding in phong's image and in each of POV-Ray's 1 pass(es), plus POV-Ray's "
                       "float32 colour arithmetic";
  c.stats.pixels = 19000;
  c.stats.mean = max / 10;
  c.stats.rms = max / 7;
  c.stats.max = max;
  c.stats.max_x = x;
  c.stats.max_y = y;
  c.stats.max_channel = 0;
  c.stats.psnr = 96.5;
  c.stats.over = {{0.5, max > 0.5 ? 40 : 0}, {1, max > 1 ? 7 : 0}, {2, max > 2 ? 2 : 0}};
  c.passed = max <= tolerance;
  return c;
}

inline std::vector<ClassCount> fixture_classes(std::int64_t pixels, std::int64_t silhouette, std::int64_t shadow_band,
                                               std::int64_t terminator) {
  std::vector<ClassCount> out;
  const std::int64_t counts[] = {silhouette, shadow_band, terminator, 0, 0};
  for (int k = 1; k < kPixelClassCount; ++k) {
    ClassCount c;
    c.pixel_class = static_cast<PixelClass>(k);
    c.pixels = counts[k - 1];
    c.fraction = static_cast<double>(c.pixels) / static_cast<double>(pixels);
    c.limit = 0.001;
    c.passed = c.fraction <= c.limit;
    out.push_back(c);
  }
  return out;
}

// Writes phong.png, povray.png and heatmap.png into report_dir/name, as the harness does.
inline void write_fixture_images(const std::filesystem::path& report_dir, SceneReport& r, float difference_lsb) {
  const std::filesystem::path dir = report_dir / r.name;
  std::filesystem::create_directories(dir);
  const ImageData a = fixture_picture(r.width, r.height, 0);
  ImageData b = a;
  // A difference growing from left to right, up to difference_lsb.
  for (int y = 0; y < r.height; ++y)
    for (int x = 0; x < r.width; ++x)
      b.pixels[(static_cast<std::size_t>(y) * static_cast<std::size_t>(r.width) + static_cast<std::size_t>(x)) * 3] +=
          static_cast<float>(difference_lsb * kFixtureLsb * x / std::max(1, r.width - 1));
  write_image(fixture_layers(a), dir / "phong.png", {});
  write_image(fixture_layers(b), dir / "povray.png", {});
  write_heatmap(a, b, r.pixel_class, heatmap_classes(), 4 * kFixtureLsb, dir / "heatmap.png");
  for (const char* f : {"phong.png", "povray.png", "heatmap.png"}) r.files.push_back(f);
}

inline SceneReport fixture_base(const std::string& name, int w, int h) {
  SceneReport r;
  r.scene = "scenes/validation/" + name + ".json";
  r.name = name;
  r.width = w;
  r.height = h;
  r.pixels = static_cast<std::int64_t>(w) * h;
  r.pixel_class.assign(static_cast<std::size_t>(r.pixels), 0);
  r.phong_seconds = 0.05;
  r.povray_seconds = 1.25;
  r.povray_runs = 4;
  return r;
}

// The four scenes, written into report_dir with write_reports(); returns them.
inline std::vector<SceneReport> write_report_fixture(const std::filesystem::path& report_dir) {
  std::vector<SceneReport> reports;

  SceneReport pass = fixture_base("01-pass", 160, 120);
  pass.status = ValidationStatus::passed;
  pass.passed = true;
  for (int x = 70; x < 73; ++x) pass.pixel_class[60 * 160 + static_cast<std::size_t>(x)] = 1;  // 3 silhouette pixels
  pass.silhouette_pixels = 3;
  pass.silhouette_fraction = 3.0 / 19200;
  pass.classes = fixture_classes(pass.pixels, 3, 0, 0);
  pass.comparisons = {fixture_comparison("ambient", -1, 0.4, 1.02, 10, 20),
                      fixture_comparison("light 0", 0, 0.9, 1.02, 80, 60),
                      fixture_comparison("light 0 diffuse", 0, 0.8, 1.02, 80, 61),
                      fixture_comparison("light 0 specular", 0, 0.5, 1.02, 81, 50),
                      fixture_comparison("image", -1, 1.2, 1.52, 80, 60)};
  pass.object_names = {"ball", ""};
  pass.material_names = {"red", ""};
  pass.light_names = {"key"};
  pass.approximations = {"plane: drawn as a POV-Ray plane, exact"};
  write_fixture_images(report_dir, pass, 1.2f);
  reports.push_back(pass);

  SceneReport fail = fixture_base("02-fail", 160, 120);
  fail.scene = "scenes/my scenes/02-fail.json";  // a path the explain command must quote
  fail.status = ValidationStatus::failed;
  for (std::size_t p = 0; p < 40; ++p) fail.pixel_class[100 * 160 + 20 + p] = 2;  // shadow_band, over its limit
  for (std::size_t p = 0; p < 6; ++p) fail.pixel_class[30 * 160 + 120 + p] = 3;   // terminator
  fail.pixel_class[5 * 160 + 5] = 1;
  fail.silhouette_pixels = 1;
  fail.silhouette_fraction = 1.0 / 19200;
  fail.classes = fixture_classes(fail.pixels, 1, 40, 6);
  fail.comparisons = {fixture_comparison("ambient", -1, 0.3, 1.02, 10, 20),
                      fixture_comparison("light 0", 0, 0.9, 1.02, 80, 60),
                      fixture_comparison("light 0 diffuse", 0, 0.8, 1.02, 80, 61),
                      fixture_comparison("light 0 specular", 0, 0.5, 1.02, 81, 50),
                      fixture_comparison("light 1", 1, 5.5, 1.02, 44, 71),
                      fixture_comparison("light 1 diffuse", 1, 5.5, 1.02, 44, 71),
                      fixture_comparison("light 1 specular", 1, 0.2, 1.02, 44, 70),
                      fixture_comparison("image", -1, 5.6, 2.02, 44, 71)};
  PixelFinding f;
  f.comparison = "light 1 diffuse";
  f.pixel_class = "unexplained";
  f.x = 44;
  f.y = 71;
  f.channel = 0;
  f.error_lsb = 5.5;
  f.phong = 0.25;
  f.povray = 0.25 + 5.5 * kFixtureLsb;
  f.light = 1;
  f.objects = {"floor", "objects/2 (sphere)"};
  fail.findings.push_back(f);
  f.x = 45;
  f.error_lsb = 4.25;
  f.povray = 0.25 + 4.25 * kFixtureLsb;
  f.objects = {"floor"};
  fail.findings.push_back(f);
  f.comparison = "light 1";
  f.pixel_class = "shadow_band";
  f.x = 20;
  f.y = 100;
  f.channel = 2;
  f.error_lsb = 300;
  f.phong = 0;
  f.povray = 300 * kFixtureLsb;
  f.objects = {"floor", "<lamp & shade>"};  // must be escaped in HTML
  fail.findings.push_back(f);
  fail.object_names = {"floor", "<lamp & shade>", ""};
  fail.material_names = {"matte"};
  fail.light_names = {"", "rim"};
  write_fixture_images(report_dir, fail, 6.0f);
  reports.push_back(fail);

  SceneReport error = fixture_base("03-error", 160, 120);
  error.status = ValidationStatus::error;
  error.error = "POV-Ray exited with status 3 (pov-image-beauty.log):\nParse Error: this is not POV-Ray\n";
  error.pixel_class.clear();
  error.pixels = 0;
  {
    const std::filesystem::path dir = report_dir / error.name;
    std::filesystem::create_directories(dir);
    std::ofstream(dir / "pov-image-beauty.pov") << "// the SDL POV-Ray refused\n";
    std::ofstream(dir / "pov-image-beauty.log") << "Parse Error: this is not POV-Ray\n";
  }
  error.files = {"pov-image-beauty.pov", "pov-image-beauty.log"};
  reports.push_back(error);

  SceneReport tiny = fixture_base("04-tiny", 16, 12);
  tiny.status = ValidationStatus::passed;
  tiny.passed = true;
  tiny.classes = fixture_classes(tiny.pixels, 0, 0, 0);
  tiny.comparisons = {fixture_comparison("ambient", -1, 0.2, 1.02, 3, 4), fixture_comparison("image", -1, 0.4, 1.02, 3, 4)};
  write_fixture_images(report_dir, tiny, 0.5f);
  reports.push_back(tiny);

  write_reports(reports, {.report_dir = report_dir});
  return reports;
}

}  // namespace phong::test
