// validate_scene: phong and POV-Ray images of one scene, compared layer by layer.
//
// Precision: both renderers' images are compared as 16-bit PNG samples of value/range, where
// range (a power of two ≥ 1) is chosen from phong's image so no value clips: one LSB is
// range/65535. Each quantised image is within ½ LSB of its float value, so a comparison of
// phong's image with the sum of P POV-Ray passes may differ by (1 + P)/2 LSB from rounding
// alone; that is its tolerance, plus kFloatSlack for POV-Ray's float32 colour arithmetic.
#include "validation/harness.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>

#include "povexport/exporter.h"
#include "renderer/render.h"
#include "scene/loader.h"
#include "validation/povray_runner.h"

namespace phong {

namespace fs = std::filesystem;

namespace {

constexpr double kLsb = 1.0 / 65535.0;
constexpr double kFloatSlack = 0.02;  // LSB: float32 colours in POV-Ray (~1e-7 relative)
constexpr double kThresholds[] = {0.5, 1, 2, 4, 16, 256};

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

ImageData rgb_of(const ImageLayers& im, const FloatBuffer& buffer) {
  ImageData d;
  d.width = im.width;
  d.height = im.height;
  d.channels = 3;
  d.channel_names = {"R", "G", "B"};
  d.pixels.assign(buffer.begin(), buffer.end());
  return d;
}

ImageLayers as_layers(const ImageData& d) {
  ImageLayers im;
  im.width = d.width;
  im.height = d.height;
  im.color.resize(static_cast<std::size_t>(d.width) * static_cast<std::size_t>(d.height) * 3);
  for (std::size_t p = 0; p < im.color.size() / 3; ++p)
    for (std::size_t c = 0; c < 3; ++c) im.color[p * 3 + c] = d.pixels[p * static_cast<std::size_t>(d.channels) + c];
  return im;
}

void scale(ImageData& d, double k) {
  for (float& v : d.pixels) v = static_cast<float>(v * k);
}

void add(ImageData& sum, const ImageData& d) {
  if (sum.pixels.empty()) {
    sum = d;
    return;
  }
  for (std::size_t i = 0; i < sum.pixels.size(); ++i) sum.pixels[i] += d.pixels[i];
}

struct Failure : std::runtime_error {
  using std::runtime_error::runtime_error;
};

ImageData read_or_throw(const fs::path& p) {
  ImageData d;
  Diagnostics errors;
  if (!read_image(p, d, errors)) throw Failure(format(errors));
  return d;
}

void write_or_throw(const ImageLayers& im, const fs::path& p, const WriteOptions& o) {
  const Diagnostics errors = write_image(im, p, o);
  if (!errors.empty()) throw Failure(format(errors));
}

// phong's image through the same 16-bit file format POV-Ray's goes through.
ImageData quantised(const ImageData& image, double range, const fs::path& file) {
  ImageData scaled = image;
  scale(scaled, 1.0 / range);
  write_or_throw(as_layers(scaled), file, {.bits = 16});
  ImageData back = read_or_throw(file);
  scale(back, range);
  return back;
}

double max_value(const FloatBuffer& v) {
  double m = 0;
  for (float x : v) m = std::max(m, static_cast<double>(x));
  return m;
}

class SceneValidation {
 public:
  SceneValidation(const fs::path& file, const ValidateOptions& options, const std::function<void(Scene&)>& adjust,
                  SceneReport& report)
      : options_(options), adjust_(adjust), report_(report) {
    report_.scene = file;
    report_.name = file.stem().string();
    dir_ = options.report_dir / report_.name;
  }

  void run() {
    LoadResult loaded = load_scene_file(report_.scene);
    if (!loaded.ok()) throw Failure(format(loaded.errors));
    scene_ = std::move(loaded.scene);
    if (adjust_) adjust_(scene_);
    povray_ = find_povray();
    if (povray_.empty()) throw Failure("POV-Ray not found on PATH (install the Debian package povray, or set PHONG_POVRAY)");
    fs::create_directories(dir_);
    const int n = scene_.output.samples;
    report_.width = scene_.output.width;
    report_.height = scene_.output.height;
    report_.samples = n;

    const auto t0 = Clock::now();
    const ImageLayers full = phong_render(scene_, true);
    report_.range = std::max(1.0, std::exp2(std::ceil(std::log2(std::max(max_value(full.color), 1e-300)))));
    const double range = report_.range;
    const FloatBuffer phong_ids = phong_id_layer();
    report_.phong_seconds = seconds_since(t0);

    const auto t1 = Clock::now();
    // The whole image from the fewest passes the export needs (one where SDL can say it
    // all), so its tolerance is the tightest; per-light passes for the layered comparisons.
    const pov::Export whole = export_passes(pov::ExportOptions::Terms::all, false, true);
    report_.export_scale = whole.scale;
    for (const pov::Approximation& a : whole.approximations) report_.approximations.push_back(a.what + ": " + a.bound);
    ImageData pov_image;
    int image_passes = 0;
    std::vector<std::uint8_t> mask;
    for (const pov::Pass& pass : whole.passes) {
      if (pass.kind == pov::PassKind::id) {
        mask = interior_mask(phong_ids, run_pass(pass, "image", 1.0, 1));
        continue;
      }
      add(pov_image, run_pass(pass, "image", range, n));
      ++image_passes;
    }
    const pov::Export split = export_passes(pov::ExportOptions::Terms::all, true, false);
    ImageData pov_ambient;
    std::vector<ImageData> pov_light(scene_.lights.size());
    for (const pov::Pass& pass : split.passes) {
      ImageData img = run_pass(pass, "all", range, n);
      if (pass.light < 0) pov_ambient = img;
      else pov_light[static_cast<std::size_t>(pass.light)] = img;
    }
    report_.povray_seconds = seconds_since(t1);

    report_.pixels = static_cast<std::int64_t>(report_.width) * report_.height;
    report_.silhouette_pixels = report_.pixels - std::count(mask.begin(), mask.end(), std::uint8_t{1});
    report_.silhouette_fraction = static_cast<double>(report_.silhouette_pixels) / static_cast<double>(report_.pixels);

    // Layer by layer: the ambient term, each light alone, its diffuse and specular terms,
    // then the whole image.
    Scene ambient_only = scene_;
    ambient_only.lights.clear();
    compare("ambient", rgb_of(full, phong_render(ambient_only, false).color), pov_ambient, 1, mask);
    const pov::Export diffuse = export_passes(pov::ExportOptions::Terms::diffuse, true, false);
    const pov::Export specular = export_passes(pov::ExportOptions::Terms::specular, true, false);
    for (std::size_t i = 0; i < scene_.lights.size(); ++i) {
      Scene one = scene_;
      one.lights = {scene_.lights[i]};
      one.ambient = Color(0);
      one.background = Color(0);
      const ImageLayers lit = phong_render(one, true);
      const std::string name = "light " + std::to_string(i);
      compare(name, rgb_of(lit, lit.color), pov_light[i], 1, mask);
      compare(name + " diffuse", rgb_of(lit, lit.diffuse), light_pass(diffuse, static_cast<int>(i), "diffuse"), 1, mask);
      compare(name + " specular", rgb_of(lit, lit.specular), light_pass(specular, static_cast<int>(i), "specular"), 1, mask);
    }
    const ImageData phong_image = compare("image", rgb_of(full, full.color), pov_image, image_passes, mask);

    // For people: both images as displayed, and where they differ.
    write_or_throw(full, dir_ / "phong.png", {});
    write_or_throw(as_layers(pov_image), dir_ / "povray.png", {});
    std::vector<std::uint8_t> classes(mask.size());
    for (std::size_t p = 0; p < mask.size(); ++p)
      classes[p] = static_cast<std::uint8_t>(mask[p] ? PixelClass::interior : PixelClass::silhouette);
    const Diagnostics heat = write_heatmap(phong_image, pov_image, classes, heatmap_classes(), 4 * range * kLsb,
                                           dir_ / "heatmap.png");
    if (!heat.empty()) throw Failure(format(heat));

    bool ok = report_.silhouette_fraction <= kMaxSilhouetteFraction;
    for (const Comparison& c : report_.comparisons) ok = ok && c.passed;
    report_.passed = ok;
  }

 private:
  ImageLayers phong_render(const Scene& s, bool layers) const {
    return render(compile(s, s.output), {.threads = options_.threads, .layers = layers});
  }

  // phong's object ids at the sample grid's resolution (N·W × N·H, one sample per pixel).
  FloatBuffer phong_id_layer() const {
    Scene fine = scene_;
    fine.output = {scene_.output.width * scene_.output.samples, scene_.output.height * scene_.output.samples, 1};
    fine.lights.clear();  // ids do not depend on lighting: skip every shadow ray and light term
    return phong_render(fine, true).id;
  }

  pov::Export export_passes(pov::ExportOptions::Terms terms, bool per_light, bool id_pass) const {
    pov::ExportOptions o;
    o.per_light = per_light;
    o.terms = terms;
    o.range = report_.range;
    o.id_pass = id_pass;
    o.threads = 1;
    pov::Export e = pov::export_scene(scene_, o);
    if (!e.errors.empty()) throw Failure(format(e.errors));
    return e;
  }

  ImageData light_pass(const pov::Export& e, int light, const std::string& tag) {
    for (const pov::Pass& pass : e.passes)
      if (pass.kind == pov::PassKind::beauty && pass.light == light) return run_pass(pass, tag, report_.range, scene_.output.samples);
    throw Failure("the export has no pass for light " + std::to_string(light));
  }

  // Renders one pass with POV-Ray; returns its image scaled back to [0, range] and
  // box-averaged over the sample grid.
  ImageData run_pass(const pov::Pass& pass, const std::string& tag, double range, int downsample) {
    const std::string stem = "pov-" + tag + "-" + pass.name;
    const fs::path pov_file = dir_ / (stem + ".pov"), png = dir_ / (stem + ".png"), log = dir_ / (stem + ".log");
    {
      std::ofstream out(pov_file);
      out << pass.sdl;
      if (!out) throw Failure(pov_file.string() + ": error: cannot write");
    }
    fs::remove(png);
    const Diagnostics errors = run_povray(povray_, pov::povray_arguments(pass, pov_file, png), pov_file, png, log);
    if (!errors.empty()) throw Failure(format(errors));
    ImageData img = read_or_throw(png);
    if (pass.kind == pov::PassKind::id) return img;
    scale(img, range);
    return box_downsample(img, downsample);
  }

  // 1 where every sample of the pixel sees the same object in both renderers.
  std::vector<std::uint8_t> interior_mask(const FloatBuffer& phong_ids, const ImageData& pov_id) const {
    const int n = scene_.output.samples, w = scene_.output.width, h = scene_.output.height;
    std::vector<std::uint8_t> mask(static_cast<std::size_t>(w) * static_cast<std::size_t>(h), 1);
    for (int y = 0; y < h * n; ++y)
      for (int x = 0; x < w * n; ++x) {
        const std::size_t fine = static_cast<std::size_t>(y) * static_cast<std::size_t>(w * n) + static_cast<std::size_t>(x);
        const float* px = &pov_id.pixels[fine * static_cast<std::size_t>(pov_id.channels)];
        const long pov = std::lround(px[0] * 65535.0) + 65536L * std::lround(px[1] * 65535.0) - 1;
        if (pov != std::lround(phong_ids[fine]))
          mask[static_cast<std::size_t>(y / n) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x / n)] = 0;
      }
    return mask;
  }

  // Compares phong's float image, quantised as a 16-bit file, with POV-Ray's sum of `passes`
  // quantised passes; returns the quantised phong image.
  ImageData compare(const std::string& name, const ImageData& phong_float, const ImageData& pov, int passes,
                    const std::vector<std::uint8_t>& mask) {
    std::string file = "phong-" + name + ".png";
    for (char& ch : file) if (ch == ' ') ch = '-';
    const ImageData phong_q = quantised(phong_float, report_.range, dir_ / file);
    Comparison c;
    c.name = name;
    if (scene_.validation.tolerance_lsb > 0) {
      c.tolerance = scene_.validation.tolerance_lsb;
      c.tolerance_reason = "declared by the scene: " + scene_.validation.reason;
    } else {
      c.tolerance = (1.0 + passes) / 2.0 + kFloatSlack;
      c.tolerance_reason = "½ LSB of 16-bit rounding in phong's image and in each of POV-Ray's " +
                           std::to_string(passes) + " pass(es), plus POV-Ray's float32 colour arithmetic";
    }
    c.stats = compare_images(phong_q, pov, mask, report_.range * kLsb, kThresholds);
    c.passed = c.stats.max <= c.tolerance;
    report_.comparisons.push_back(c);
    return phong_q;
  }

  const ValidateOptions& options_;
  const std::function<void(Scene&)>& adjust_;
  SceneReport& report_;
  fs::path dir_, povray_;
  Scene scene_;
};

}  // namespace

const char* to_string(PixelClass c) {
  switch (c) {
    case PixelClass::interior: return "interior";
    case PixelClass::silhouette: return "silhouette";
    case PixelClass::shadow_band: return "shadow_band";
    case PixelClass::terminator: return "terminator";
    case PixelClass::grazing: return "grazing";
    case PixelClass::near_camera: return "near_camera";
  }
  return "?";
}

const char* describe(PixelClass c) {
  switch (c) {
    case PixelClass::interior: return "compared: every sample is outside POV-Ray's tolerance bands";
    case PixelClass::silhouette: return "the renderers see different objects in some sample";
    case PixelClass::shadow_band:
      return "a shadow ray's occluder lies within POV-Ray's 1e-3 band of the point or of the light, which POV-Ray "
             "ignores (or accepts through its shadow cache) where phong does the opposite";
    case PixelClass::terminator:
      return "N·L lies between 0 and POV-Ray's light-skip threshold (1e-10, widened by POV-Ray's float32 mesh "
             "data): one renderer lights the sample, the other does not";
    case PixelClass::grazing:
      return "a primary or shadow ray meets a surface within POV-Ray's grazing tolerances (its float32 mesh "
             "vertices and boxes, |N·D| < 1e-10, sphere half-chord)";
    case PixelClass::near_camera: return "a primary hit closer than POV-Ray's 1e-4 or farther than its 1e7 POV units";
  }
  return "?";
}

const char* to_string(ValidationStatus s) {
  switch (s) {
    case ValidationStatus::passed: return "PASS";
    case ValidationStatus::failed: return "FAIL";
    case ValidationStatus::error: return "ERROR";
  }
  return "?";
}

std::span<const HeatmapClass> heatmap_classes() {
  // Entry k − 1 draws PixelClass k: distinct from the inferno ramp (black → yellow).
  static const HeatmapClass classes[kPixelClassCount - 1] = {
      {"silhouette", {0.5f, 0.5f, 0.5f}},  {"shadow_band", {0.1f, 0.6f, 1.0f}}, {"terminator", {0.2f, 0.9f, 0.3f}},
      {"grazing", {0.9f, 0.2f, 0.9f}},     {"near_camera", {1.0f, 1.0f, 1.0f}}};
  return classes;
}

SceneReport validate_scene(const fs::path& scene_file, const ValidateOptions& options,
                           const std::function<void(Scene&)>& adjust) {
  SceneReport report;
  try {
    SceneValidation(scene_file, options, adjust, report).run();
  } catch (const std::exception& e) {
    report.passed = false;
    report.error = e.what();
  }
  return report;
}

}  // namespace phong
