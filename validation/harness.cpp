// validate_scene: phong and POV-Ray images of one scene, compared layer by layer.
//
// Precision: both renderers' images are compared as 16-bit PNG samples of value/range, where
// range (a power of two ≥ 1) is chosen from phong's brightest sample so no value of any pass
// clips: one LSB is range/65535. Each quantised image is within ½ LSB of its float value, so a comparison of
// phong's image with the sum of P POV-Ray passes may differ by (1 + P)/2 LSB from rounding
// alone; that is its tolerance, plus kFloatSlack for POV-Ray's float32 colour arithmetic.
#include "validation/harness.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <map>
#include <thread>

#include "povexport/exporter.h"
#include "renderer/render.h"
#include "scene/file_io.h"
#include "scene/loader.h"
#include "validation/pixel_classes.h"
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

// "--width W --height H" where `used` has another size than `own` (validate's options set it),
// else "".
std::string size_options(const Output& own, const Output& used) {
  if (used.width == own.width && used.height == own.height) return {};
  return "--width " + std::to_string(used.width) + " --height " + std::to_string(used.height);
}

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

// Which class a pixel shows in the heatmap and is counted in: the first that applies.
PixelClass displayed_class(bool silhouette, std::uint8_t classes) {
  if (silhouette) return PixelClass::silhouette;
  for (PixelClass c : {PixelClass::near_camera, PixelClass::grazing, PixelClass::shadow_band, PixelClass::terminator})
    if (classes & class_bit(c)) return c;
  return PixelClass::interior;
}

// A pass's image, scaled back to [0, range] and box-averaged over the sample grid (beauty), or
// its raw samples (id).
struct PovImage {
  std::size_t job = 0;
  bool id = false;
  double range = 1;
  int downsample = 1;
  ImageData image;
};

class SceneValidation {
 public:
  SceneValidation(const fs::path& file, const ValidateOptions& options, const std::function<void(Scene&)>& adjust,
                  SceneReport& report)
      : options_(options), adjust_(adjust), report_(report) {
    report_.scene = file;
    report_.name = report_name(file);
    dir_ = options.report_dir / report_.name;
  }

  void run() {
    LoadResult loaded = load_scene_file(report_.scene);
    if (!loaded.ok()) throw Failure(format(loaded.errors));
    scene_ = std::move(loaded.scene);
    const Output own = scene_.output;
    if (adjust_) adjust_(scene_);
    if (const Diagnostics e = image_size_problem(report_.scene, scene_.output, size_options(own, scene_.output));
        !e.empty())
      throw Failure(format(e));
    report_.explain_options = explain_options(own, scene_.output);
    name_everything();
    povray_ = find_povray();
    if (povray_.empty()) throw Failure("POV-Ray not found on PATH (install the Debian package povray, or set PHONG_POVRAY)");
    std::error_code ec;
    fs::create_directories(dir_, ec);
    if (ec) throw Failure(dir_.string() + ": error: cannot create the report folder: " + ec.message());
    const int n = scene_.output.samples;
    report_.width = scene_.output.width;
    report_.height = scene_.output.height;
    report_.samples = n;
    report_.pixels = static_cast<std::int64_t>(report_.width) * report_.height;

    // phong first: every sample's object, classes and value. The range covers every sample
    // of every pass (POV-Ray renders the samples as pixels; each pass's sample is at most the
    // whole image's, every term being ≥ 0), so no POV-Ray sample clips.
    const auto t0 = Clock::now();
    const pov::ScenePlan pov_plan = pov::plan_scene(scene_);
    if (!pov_plan.errors.empty()) throw Failure(format(pov_plan.errors));
    report_.export_scale = pov_plan.scale;
    samples_ = classify_samples(scene_, {.scale = pov_plan.scale}, options_.threads);
    report_.range = std::max(1.0, std::exp2(std::ceil(std::log2(std::max(samples_.max_sample, 1e-300)))));
    const ImageLayers full = phong_render(scene_, true);
    report_.phong_seconds = seconds_since(t0);

    // Every POV-Ray pass the comparisons need, each rendered once (passes with the same SDL are
    // shared), all at once.
    const auto t1 = Clock::now();
    const pov::Export whole = export_passes(pov::ExportOptions::Terms::all, false, true);
    for (const pov::Approximation& a : whole.approximations) report_.approximations.push_back(a.what + ": " + a.bound);
    std::vector<std::size_t> image_passes;
    std::size_t id_pass = 0;
    for (const pov::Pass& pass : whole.passes) {
      const std::size_t k = plan_pass(pass, "image");
      if (pass.kind == pov::PassKind::id) id_pass = k;
      else image_passes.push_back(k);
    }
    const pov::Export split = export_passes(pov::ExportOptions::Terms::all, true, false);
    const pov::Export diffuse = export_passes(pov::ExportOptions::Terms::diffuse, true, false);
    const pov::Export specular = export_passes(pov::ExportOptions::Terms::specular, true, false);
    const std::size_t ambient_pass = plan_pass(find_pass(split, -1), "all");
    std::vector<std::size_t> light_pass, diffuse_pass, specular_pass;
    for (std::size_t i = 0; i < scene_.lights.size(); ++i) {
      const int light = static_cast<int>(i);
      light_pass.push_back(plan_pass(find_pass(split, light), "all"));
      diffuse_pass.push_back(plan_pass(find_pass(diffuse, light), "diffuse"));
      specular_pass.push_back(plan_pass(find_pass(specular, light), "specular"));
    }
    run_passes();
    report_.povray_seconds = seconds_since(t1);

    // Pixel classes: silhouettes from the id pass, the rest from phong's samples.
    const std::vector<std::uint8_t> silhouette = silhouettes(images_[id_pass].image);
    count_classes(silhouette);

    // Layer by layer: the ambient term, each light alone, its diffuse and specular terms,
    // then the whole image.
    Scene ambient_only = scene_;
    ambient_only.lights.clear();
    compare("ambient", -1, rgb_of(full, phong_render(ambient_only, false).color), images_[ambient_pass].image, 1,
            silhouette);
    for (std::size_t i = 0; i < scene_.lights.size(); ++i) {
      Scene one = scene_;
      one.lights = {scene_.lights[i]};
      one.ambient = Color(0);
      one.background = Color(0);
      const ImageLayers lit = phong_render(one, true);
      const int light = static_cast<int>(i);
      const std::string name = "light " + std::to_string(i);
      compare(name, light, rgb_of(lit, lit.color), images_[light_pass[i]].image, 1, silhouette);
      compare(name + " diffuse", light, rgb_of(lit, lit.diffuse), images_[diffuse_pass[i]].image, 1, silhouette);
      compare(name + " specular", light, rgb_of(lit, lit.specular), images_[specular_pass[i]].image, 1, silhouette);
    }
    ImageData pov_image;
    for (std::size_t k : image_passes) add(pov_image, images_[k].image);
    const ImageData phong_image = compare("image", kAllLights, rgb_of(full, full.color), pov_image,
                                          static_cast<int>(image_passes.size()), silhouette);

    // For people: both images as displayed, and where they differ.
    write_file(full, "phong.png", {});
    write_file(as_layers(pov_image), "povray.png", {});
    const Diagnostics heat =
        write_heatmap(phong_image, pov_image, report_.pixel_class, heatmap_classes(),
                      kHeatmapFullScaleLsb * report_.range * kLsb,
                      dir_ / "heatmap.png");
    if (!heat.empty()) throw Failure(format(heat));
    report_.files.push_back("heatmap.png");

    bool ok = true;
    for (const ClassCount& c : report_.classes) ok = ok && c.passed;
    for (const Comparison& c : report_.comparisons) ok = ok && c.passed;
    report_.passed = ok;
    report_.status = ok ? ValidationStatus::passed : ValidationStatus::failed;
  }

 private:
  ImageLayers phong_render(const Scene& s, bool layers) const {
    return render(compile(s, s.output), {.threads = options_.threads, .layers = layers});
  }

  void name_everything() {
    for (std::size_t k = 0; k < scene_.objects.size(); ++k) {
      report_.object_names.push_back(scene_.objects[k].name);
      report_.object_kinds.push_back(kind_name(scene_.objects[k].shape));
      object_labels_.push_back(object_label(scene_, k));
    }
    for (const Material& m : scene_.materials) report_.material_names.push_back(m.name);
    for (const Light& l : scene_.lights) report_.light_names.push_back(l.name);
  }

  // The passes of one export; its includes (the meshes, shared by every pass) are written
  // beside the pass files.
  pov::Export export_passes(pov::ExportOptions::Terms terms, bool per_light, bool id_pass) {
    pov::ExportOptions o;
    o.per_light = per_light;
    o.terms = terms;
    o.range = report_.range;
    o.id_pass = id_pass;
    o.threads = 1;
    pov::Export e = pov::export_scene(scene_, o);
    if (!e.errors.empty()) throw Failure(format(e.errors));
    for (const pov::SdlFile& inc : e.includes) {
      if (std::find(report_.files.begin(), report_.files.end(), inc.name) != report_.files.end()) continue;
      if (const Diagnostics errors = pov::write_includes(e, dir_); !errors.empty()) throw Failure(format(errors));
      for (const pov::SdlFile& written : e.includes) report_.files.push_back(written.name);
      break;
    }
    return e;
  }

  static const pov::Pass& find_pass(const pov::Export& e, int light) {
    for (const pov::Pass& pass : e.passes)
      if (pass.kind == pov::PassKind::beauty && pass.light == light) return pass;
    throw Failure("the export has no pass for " + (light < 0 ? std::string("the ambient term") : "light " + std::to_string(light)));
  }

  // Registers a POV-Ray run of `pass` (or finds the identical one already registered) and
  // returns the index of its image in images_.
  std::size_t plan_pass(const pov::Pass& pass, const std::string& tag) {
    const bool id = pass.kind == pov::PassKind::id;
    for (std::size_t k = 0; k < images_.size(); ++k)
      if (images_[k].id == id && sdl_[images_[k].job] == pass.sdl) return k;
    const std::string stem = "pov-" + tag + "-" + pass.name;
    const fs::path pov_file = dir_ / (stem + ".pov"), png = dir_ / (stem + ".png"), log = dir_ / (stem + ".log");
    {
      std::ofstream out(pov_file);
      out << pass.sdl;
      if (!out) throw Failure(pov_file.string() + ": error: cannot write");
    }
    report_.files.push_back(pov_file.filename().string());
    std::error_code ec;
    fs::remove(png, ec);
    jobs_.push_back({pov::povray_arguments(pass, pov_file, png), pov_file, png, log, {}});
    sdl_.push_back(pass.sdl);
    images_.push_back({jobs_.size() - 1, id, id ? 1.0 : report_.range, id ? 1 : scene_.output.samples, {}});
    return images_.size() - 1;
  }

  void run_passes() {
    const int jobs = options_.povray_jobs > 0 ? options_.povray_jobs
                                               : 4 * static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    std::size_t finished = 0;
    run_povray_jobs(povray_, jobs_, jobs, [&] {
      ++finished;
      if (options_.progress) options_.progress(report_.name, static_cast<int>(finished), static_cast<int>(jobs_.size()));
    });
    report_.povray_runs = static_cast<int>(jobs_.size());
    for (const PovrayJob& job : jobs_)
      if (!job.errors.empty()) throw Failure(format(job.errors));
    for (PovImage& im : images_) {
      const PovrayJob& job = jobs_[im.job];
      report_.files.push_back(job.output.filename().string());
      ImageData img = read_or_throw(job.output);
      if (!im.id) {
        scale(img, im.range);
        img = box_downsample(img, im.downsample);
      }
      im.image = std::move(img);
    }
  }

  // 1 where some sample of the pixel sees different objects in the two renderers.
  std::vector<std::uint8_t> silhouettes(const ImageData& pov_id) {
    const int n = scene_.output.samples, w = scene_.output.width, h = scene_.output.height;
    std::vector<std::uint8_t> differs(static_cast<std::size_t>(w) * static_cast<std::size_t>(h), 0);
    for (int y = 0; y < h * n; ++y)
      for (int x = 0; x < w * n; ++x) {
        const std::size_t fine = static_cast<std::size_t>(y) * static_cast<std::size_t>(w * n) + static_cast<std::size_t>(x);
        const float* px = &pov_id.pixels[fine * static_cast<std::size_t>(pov_id.channels)];
        const int pov = pov::decode_object_id(static_cast<std::uint16_t>(std::lround(px[0] * 65535.0)),
                                               static_cast<std::uint16_t>(std::lround(px[1] * 65535.0)));
        if (pov != samples_.ids[fine])
          differs[static_cast<std::size_t>(y / n) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x / n)] = 1;
      }
    return differs;
  }

  void count_classes(const std::vector<std::uint8_t>& silhouette) {
    const std::size_t pixels = silhouette.size();
    report_.pixel_class.assign(pixels, 0);
    std::vector<std::int64_t> count(kPixelClassCount, 0);
    for (std::size_t p = 0; p < pixels; ++p) {
      const PixelClass c = displayed_class(silhouette[p] != 0, samples_.classes_for(p, kAllLights));
      report_.pixel_class[p] = static_cast<std::uint8_t>(c);
      ++count[static_cast<std::size_t>(c)];
    }
    for (int k = 1; k < kPixelClassCount; ++k) {
      ClassCount c;
      c.pixel_class = static_cast<PixelClass>(k);
      c.pixels = count[static_cast<std::size_t>(k)];
      c.fraction = static_cast<double>(c.pixels) / static_cast<double>(std::max<std::size_t>(pixels, 1));
      c.limit = scene_.validation.max_class_percent > 0 ? scene_.validation.max_class_percent / 100
                                                        : kMaxSilhouetteFraction;
      c.passed = c.fraction <= c.limit;
      report_.classes.push_back(c);
      if (c.pixel_class == PixelClass::silhouette) {
        report_.silhouette_pixels = c.pixels;
        report_.silhouette_fraction = c.fraction;
      }
      if (!c.passed)
        for (std::size_t p = 0; p < pixels; ++p)
          if (report_.pixel_class[p] == k) {
            PixelFinding f;
            f.comparison = "pixel classes";
            f.pixel_class = to_string(c.pixel_class);
            f.x = static_cast<int>(p % static_cast<std::size_t>(report_.width));
            f.y = static_cast<int>(p / static_cast<std::size_t>(report_.width));
            f.objects = objects_seen(p);
            report_.findings.push_back(std::move(f));
            break;
          }
    }
  }

  // The names of the objects phong's samples of pixel p see.
  std::vector<std::string> objects_seen(std::size_t p) const {
    const int n = scene_.output.samples, w = scene_.output.width;
    const int px = static_cast<int>(p % static_cast<std::size_t>(w)), py = static_cast<int>(p / static_cast<std::size_t>(w));
    std::vector<int> ids;
    for (int l = 0; l < n; ++l)
      for (int k = 0; k < n; ++k)
        ids.push_back(samples_.ids[static_cast<std::size_t>(py * n + l) * static_cast<std::size_t>(w * n) +
                                   static_cast<std::size_t>(px * n + k)]);
    std::sort(ids.begin(), ids.end());
    ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
    std::vector<std::string> names;
    for (int id : ids)
      names.push_back(id < 0 ? std::string("background") : object_labels_[static_cast<std::size_t>(id)]);
    return names;
  }

  void write_file(const ImageLayers& im, const std::string& name, const WriteOptions& o) {
    write_or_throw(im, dir_ / name, o);
    report_.files.push_back(name);
  }

  // Compares phong's float image, quantised as a 16-bit file, with POV-Ray's sum of `passes`
  // quantised passes over the pixels no class excludes for `light`; returns the quantised
  // phong image.
  ImageData compare(const std::string& name, int light, const ImageData& phong_float, const ImageData& pov, int passes,
                    const std::vector<std::uint8_t>& silhouette) {
    std::string file = "phong-" + name + ".png";
    for (char& ch : file) if (ch == ' ') ch = '-';
    const double range = report_.range, lsb = range * kLsb;
    const ImageData phong_q = quantised(phong_float, range, dir_ / file);
    report_.files.push_back(file);
    Comparison c;
    c.name = name;
    c.light = light >= 0 ? light : -1;
    if (scene_.validation.tolerance_lsb > 0) {
      c.tolerance = scene_.validation.tolerance_lsb;
      c.tolerance_reason = "declared by the scene: " + scene_.validation.reason;
    } else {
      c.tolerance = (1.0 + passes) / 2.0 + kFloatSlack;
      c.tolerance_reason = "½ LSB of 16-bit rounding in phong's image and in each of POV-Ray's " +
                           std::to_string(passes) + " pass(es), plus POV-Ray's float32 colour arithmetic";
    }
    std::vector<std::uint8_t> keep(silhouette.size());
    for (std::size_t p = 0; p < keep.size(); ++p) keep[p] = !silhouette[p] && samples_.classes_for(p, light) == 0;
    c.stats = compare_images(phong_q, pov, keep, lsb, kThresholds);
    c.passed = c.stats.max <= c.tolerance;
    if (!c.passed) name_failing_pixels(c, phong_q, pov, keep);
    report_.comparisons.push_back(c);
    return phong_q;
  }

  // The worst interior pixels beyond the tolerance: "unexplained", since no class covers them.
  void name_failing_pixels(const Comparison& c, const ImageData& a, const ImageData& b, const std::vector<std::uint8_t>& keep) {
    constexpr std::size_t kNamed = 5;
    const double lsb = report_.range * kLsb;
    std::vector<PixelFinding> found;
    for (std::size_t p = 0; p < keep.size(); ++p) {
      if (!keep[p]) continue;
      for (std::size_t ch = 0; ch < 3; ++ch) {
        const double va = a.pixels[p * static_cast<std::size_t>(a.channels) + ch];
        const double vb = b.pixels[p * static_cast<std::size_t>(b.channels) + ch];
        const double e = std::abs(va - vb) / lsb;
        if (e <= c.tolerance) continue;
        PixelFinding f;
        f.comparison = c.name;
        f.pixel_class = "unexplained";
        f.x = static_cast<int>(p % static_cast<std::size_t>(report_.width));
        f.y = static_cast<int>(p / static_cast<std::size_t>(report_.width));
        f.channel = static_cast<int>(ch);
        f.error_lsb = e;
        f.phong = va;
        f.povray = vb;
        f.light = c.light;
        found.push_back(std::move(f));
      }
    }
    std::sort(found.begin(), found.end(), [](const PixelFinding& x, const PixelFinding& y) {
      return x.error_lsb != y.error_lsb ? x.error_lsb > y.error_lsb : (x.y != y.y ? x.y < y.y : x.x < y.x);
    });
    std::vector<std::pair<int, int>> named;
    for (PixelFinding& f : found) {
      if (named.size() == kNamed) break;
      if (std::find(named.begin(), named.end(), std::pair{f.x, f.y}) != named.end()) continue;
      named.emplace_back(f.x, f.y);
      f.objects = objects_seen(static_cast<std::size_t>(f.y) * static_cast<std::size_t>(report_.width) +
                               static_cast<std::size_t>(f.x));
      report_.findings.push_back(std::move(f));
    }
  }

  const ValidateOptions& options_;
  const std::function<void(Scene&)>& adjust_;
  SceneReport& report_;
  fs::path dir_, povray_;
  Scene scene_;
  SampleClasses samples_;
  std::vector<std::string> object_labels_;
  std::vector<PovrayJob> jobs_;
  std::vector<std::string> sdl_;   // per job, to share identical passes
  std::vector<PovImage> images_;
};

}  // namespace

std::string report_name(const fs::path& scene_file) { return scene_file.stem().string(); }

Diagnostics validate_report_problem(const std::vector<fs::path>& scenes, const ValidateOptions& options) {
  Diagnostics problems = report_folder_problem(options.report_dir);
  if (!problems.empty()) return problems;  // each scene's folder would only repeat it
  std::map<std::string, fs::path> first;  // report_name → the scene that has it
  for (const fs::path& scene : scenes) {
    const std::string name = report_name(scene);
    const fs::path folder = options.report_dir / name;
    const auto [it, fresh] = first.emplace(name, scene);
    if (fresh) {
      for (const Diagnostic& d : report_folder_problem(folder)) problems.push_back(d);
      continue;
    }
    // The same file twice (same_file: by another path or link too) is told apart from two files
    // that share a name, since the fix differs.
    if (same_file(scene, it->second))
      problems.push_back({scene.string(), "is given twice (also as " + it->second.string() +
                                              "), and both would write the report folder " + folder.string() +
                                              ": give each scene once"});
    else
      problems.push_back({scene.string(), "its report folder " + folder.string() + " is already written by this run from " +
                                              it->second.string() +
                                              " (a scene's report folder takes its file name without the extension): "
                                              "rename one of them, or validate them in runs with different --report "
                                              "folders"});
  }
  return problems;
}

std::string object_label(const Scene& scene, std::size_t k) {
  const Object& object = scene.objects[k];
  return object.name.empty() ? "objects/" + std::to_string(k) + " (" + kind_name(object.shape) + ")" : object.name;
}

std::string explain_options(const Output& own, const Output& used) {
  std::string s = size_options(own, used);
  if (!s.empty()) s = " " + s;
  if (used.samples != own.samples) s += " --samples " + std::to_string(used.samples);
  return s;
}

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
      return "a shadow verdict rests on an occluder within POV-Ray's 1e-3 band of the point or of the light, which "
             "POV-Ray ignores (or accepts through its shadow cache), or on a mesh whose nearest hit is that close "
             "(POV-Ray's mesh then casts no shadow on the ray)";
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
    report.status = ValidationStatus::error;
    report.error = e.what();
    while (!report.error.empty() && report.error.back() == '\n') report.error.pop_back();
  }
  return report;
}

}  // namespace phong
