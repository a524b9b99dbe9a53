// The phong command line. The only place that prints diagnostics and decides exit codes:
//   phong render SCENE.json... -o OUT [--size WxH]... [--width W] [--height H] [--samples N]
//                                     [--threads T] [--bits B] [--layers] [--stats]
//   phong export-pov SCENE.json -o OUT.pov [--per-light] [--width W] [--height H] [--samples N]
//   phong validate SCENE.json... [--report DIR] [--threads T]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <new>
#include <optional>
#include <stdexcept>
#include <string>

#include <CLI/CLI.hpp>

#include "app/render_jobs.h"
#include "image/image_io.h"
#include "image/image_library.h"
#include "povexport/exporter.h"
#include "renderer/render.h"
#include "renderer/worker_pool.h"
#include "scene/loader.h"
#include "validation/harness.h"

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

int report(const phong::Diagnostics& errors) {
  std::fputs(phong::format(errors).c_str(), stderr);
  return errors.empty() ? 0 : 1;
}

// Command-line overrides of the scene's "output".
struct OutputOverrides {
  std::optional<int> width, height, samples;

  void add_to(CLI::App* cmd) {
    cmd->add_option("--width", width, "override output.width")->check(CLI::Range(1, phong::kMaxImageSide));
    cmd->add_option("--height", height, "override output.height")->check(CLI::Range(1, phong::kMaxImageSide));
    cmd->add_option("--samples", samples, "override output.samples (N×N per pixel)")->check(CLI::Range(1, 64));
  }
  void apply(phong::Scene& scene) const {
    if (width) scene.output.width = *width;
    if (height) scene.output.height = *height;
    if (samples) scene.output.samples = *samples;
  }
};

struct RenderArgs {
  std::vector<std::string> scenes, sizes;
  std::string output;
  OutputOverrides overrides;
  int threads = 0, bits = 0;
  bool layers = false, stats = false;
};

// One image: compile the loaded scene for `output`, render, write; prints its --stats lines.
// A scene too big for this machine's memory (or for the renderer's 32-bit indices) is an
// error naming the scene, not a crash; nothing is written then.
bool render_image(const phong::Scene& scene, const std::string& scene_file, const phong::Output& output,
                  const std::string& path, const RenderArgs& args, phong::WorkerPool& pool, double load_s) {
  const auto t1 = Clock::now();
  phong::RenderPlan plan;
  phong::ImageLayers image;
  double build_s = 0, trace_s = 0;
  try {
    plan = phong::compile(scene, output);
    build_s = seconds_since(t1);
    const auto t2 = Clock::now();
    image = phong::render(plan, {.layers = args.layers, .pool = &pool});
    trace_s = seconds_since(t2);
  } catch (const std::bad_alloc&) {
    report({{scene_file, "out of memory compiling or rendering it at " + std::to_string(output.width) + "x" +
                             std::to_string(output.height) + (args.layers ? " with --layers" : "") +
                             ": render it smaller, without --layers, or on a machine with more memory"}});
    return false;
  } catch (const std::length_error& e) {
    report({{scene_file, e.what()}});
    return false;
  }

  const auto waited = Clock::now();
  if (const phong::Diagnostics missing = phong::image_library_ready(); !missing.empty()) {
    report(missing);
    return false;
  }
  const double wait_s = seconds_since(waited);  // OpenImageIO still loading (image_library.h)

  const auto t3 = Clock::now();
  const phong::Diagnostics errors = phong::write_image(image, path, {.bits = args.bits, .layers = args.layers});
  if (!errors.empty()) {
    report(errors);
    return false;
  }
  const double write_s = seconds_since(t3);

  if (args.stats) {
    std::fprintf(stderr,
                 "phong: %s: %dx%d, %d×%d samples, %zu triangles, %zu BVH nodes (%.1f MiB), %zu lights (%zu in the "
                 "light BVH), shading: specular %s, attenuation %s, shadows %s\n"
                 "phong: load %.4f s, build %.4f s, trace %.4f s, write %.4f s, total %.4f s; waited %.4f s for "
                 "OpenImageIO to load\n",
                 path.c_str(), plan.width, plan.height, plan.samples, plan.samples, plan.triangles.size(),
                 plan.bvh.nodes.size(),
                 static_cast<double>(plan.bvh.nodes.size() * sizeof(phong::BvhNode) +
                                     plan.bvh.items.size() * sizeof(std::int32_t)) / (1 << 20),
                 plan.lights.size(), plan.culled_lights.size(), plan.features.specular ? "on" : "off",
                 plan.features.attenuation ? "on" : "off", plan.features.shadows ? "on" : "off", load_s, build_s,
                 trace_s, write_s, load_s + build_s + trace_s + write_s, wait_s);
  }
  return true;
}

// Every scene at every --size (or at its own size): one image each. A scene that fails to load
// or an image that fails to write is reported and the others still render; exit code 1 then.
int run_render(const RenderArgs& args, phong::WorkerPool& pool) {
  const auto start = Clock::now();
  phong::Diagnostics errors;
  std::vector<std::optional<phong::ImageSize>> sizes;
  for (const std::string& text : args.sizes) {
    sizes.push_back(phong::parse_image_size(text));
    if (!sizes.back())
      errors.push_back({"--size " + text, "expected WIDTHxHEIGHT, e.g. 1920x1080 (sides 1…" +
                                              std::to_string(phong::kMaxImageSide) + ")"});
  }
  if (sizes.empty()) sizes.emplace_back();  // the scene's own (or --width/--height) size
  const auto pattern = phong::OutputPattern::parse(args.output, args.scenes.size(), sizes.size(), errors);
  if (!errors.empty()) return report(errors);

  std::map<std::filesystem::path, std::string> written;  // output → the scene it came from
  int images = 0, failed = 0;
  for (const std::string& scene_file : args.scenes) {
    const auto t0 = Clock::now();
    phong::LoadResult loaded = phong::load_scene_file(scene_file);
    if (!loaded.ok()) {
      report(loaded.errors);
      failed += static_cast<int>(sizes.size());
      continue;
    }
    args.overrides.apply(loaded.scene);
    double load_s = seconds_since(t0);  // counted in the first image of the scene only
    for (const auto& size : sizes) {
      phong::Output output = loaded.scene.output;
      if (size) {
        output.width = size->width;
        output.height = size->height;
      }
      const std::string path = pattern->expand(scene_file, output.width, output.height, output.samples);
      // The loader checked the scene's own size; an override gets the same limit.
      if (const std::string e = phong::image_size_error(output.width, output.height); !e.empty()) {
        report({{scene_file, e}});
        ++failed;
        continue;
      }
      std::error_code ec;
      const auto [it, fresh] = written.emplace(std::filesystem::weakly_canonical(path, ec), scene_file);
      if (!fresh) {
        report({{path, "already written by this run from " + it->second +
                           ": make the -o pattern tell the images apart ({scene}, {width}, {height}, {samples})"}});
        ++failed;
        continue;
      }
      (render_image(loaded.scene, scene_file, output, path, args, pool, load_s) ? images : failed)++;
      load_s = 0;
    }
  }
  if (args.stats && images + failed > 1)
    std::fprintf(stderr, "phong: %d images written, %d failed, %.4f s in all (%.4f s per image)\n", images, failed,
                 seconds_since(start), seconds_since(start) / std::max(images, 1));
  return failed == 0 ? 0 : 1;
}

struct ExportArgs {
  std::string scene, output;
  OutputOverrides overrides;
  bool per_light = false;
};

int run_export(const ExportArgs& args) {
  phong::LoadResult loaded = phong::load_scene_file(args.scene);
  if (!loaded.ok()) return report(loaded.errors);
  args.overrides.apply(loaded.scene);
  phong::pov::ExportOptions options;
  options.per_light = args.per_light;
  const phong::pov::Export e = phong::pov::export_scene(loaded.scene, options);
  if (!e.errors.empty()) return report(e.errors);
  return report(phong::pov::write_export(e, args.output));
}

struct ValidateArgs {
  std::vector<std::string> scenes;
  OutputOverrides overrides;
  phong::ValidateOptions options;
};

int run_validate(const ValidateArgs& args) {
  if (const phong::Diagnostics missing = phong::image_library_ready(); !missing.empty()) return report(missing);
  std::vector<phong::SceneReport> reports;
  int passed = 0, failed = 0;
  for (const std::string& scene : args.scenes) {
    phong::SceneReport r = phong::validate_scene(scene, args.options, [&](phong::Scene& s) { args.overrides.apply(s); });
    double image_max = 0;
    for (const phong::Comparison& c : r.comparisons) {
      if (c.name == "image") image_max = c.stats.max;
      if (!c.passed)
        std::fprintf(stderr, "  %s: %s max %.3f LSB at (%d, %d) > tolerance %.2f\n", r.name.c_str(), c.name.c_str(),
                     c.stats.max, c.stats.max_x, c.stats.max_y, c.tolerance);
    }
    if (!r.error.empty()) std::fprintf(stderr, "%s", r.error.c_str());
    std::printf("%s %s: image max %.3f LSB, silhouette %.3f%% of %lld pixels\n", r.passed ? "PASS" : "FAIL",
                r.name.c_str(), image_max, 100 * r.silhouette_fraction, static_cast<long long>(r.pixels));
    (r.passed ? passed : failed)++;
    reports.push_back(std::move(r));
  }
  const phong::Diagnostics errors = phong::write_reports(reports, args.options);
  report(errors);
  std::printf("report: %s\n%d passed, %d failed\n", (args.options.report_dir / "index.md").c_str(), passed, failed);
  return failed == 0 && errors.empty() ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"phong: exact Phong-model images from JSON scenes, validated against POV-Ray 3.7"};
  app.require_subcommand(1);

  RenderArgs render;
  CLI::App* cmd = app.add_subcommand("render", "render a scene to an image (format from OUT's extension)");
  cmd->add_option("scenes", render.scenes, "scene files (JSON)")->required();
  cmd->add_option("-o,--output", render.output,
                  "output image: .exr (float), .png (8-bit sRGB), ...; with several scenes or sizes a pattern "
                  "with {scene}, {width}, {height}, {samples}")
      ->required();
  render.overrides.add_to(cmd);
  cmd->add_option("--size", render.sizes, "render at WIDTHxHEIGHT (repeat for several sizes)")
      ->excludes("--width")
      ->excludes("--height");
  cmd->add_option("--threads", render.threads, "render threads (0: all hardware threads)")->check(CLI::Range(0, 1024));
  cmd->add_option("--bits", render.bits, "bits per channel: 8 (sRGB), 16 (linear; half in EXR), 32 (float)")
      ->check(CLI::IsMember({8, 16, 32}));
  cmd->add_flag("--layers", render.layers, "EXR: also write ambient, diffuse, specular, normal, depth and id layers");
  cmd->add_flag("--stats", render.stats, "print load, build, trace and write times");

  ExportArgs exp;
  CLI::App* export_cmd = app.add_subcommand("export-pov", "write POV-Ray 3.7 SDL that renders the same image");
  export_cmd->add_option("scene", exp.scene, "scene file (JSON)")->required();
  export_cmd->add_option("-o,--output", exp.output, "output .pov (passes get OUT.<pass>.pov)")->required();
  export_cmd->add_flag("--per-light", exp.per_light, "one pass per light plus an ambient pass");
  exp.overrides.add_to(export_cmd);

  ValidateArgs val;
  CLI::App* validate_cmd = app.add_subcommand("validate", "render with phong and POV-Ray and compare, pixel by pixel");
  validate_cmd->add_option("scenes", val.scenes, "scene files (JSON)")->required();
  validate_cmd->add_option("--report", val.options.report_dir, "report folder")->capture_default_str();
  validate_cmd->add_option("--threads", val.options.threads, "phong render threads (0: all)");
  val.overrides.add_to(validate_cmd);

  CLI11_PARSE(app, argc, argv);
  // OpenImageIO loads on its own thread while the scene is parsed, compiled and traced; the
  // render threads are made first, as no thread can start while it loads (worker_pool.h).
  std::optional<phong::WorkerPool> pool;
  if (cmd->parsed())
    pool.emplace(render.threads);
  if (cmd->parsed() || validate_cmd->parsed()) phong::start_loading_image_library();
  if (cmd->parsed()) return run_render(render, *pool);
  if (export_cmd->parsed()) return run_export(exp);
  if (validate_cmd->parsed()) return run_validate(val);
  return 2;
}
