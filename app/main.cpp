// The phong command line. The only place that prints diagnostics and decides exit codes:
//   phong render SCENE.json... -o OUT [--size WxH]... [--width W] [--height H] [--samples N]
//                                     [--threads T] [--bits B] [--layers] [--compression C]
//                                     [--stats [--json]] [--format F]     (SCENE or OUT "-": stdin/stdout)
//                                     [--crop X0,Y0,X1,Y1] [--shard I/N] [--progress P] [--quiet]
//   phong export-pov SCENE.json -o OUT.pov [--per-light] [--width W] [--height H] [--samples N]
//   phong validate SCENE.json... [--report DIR] [--threads T] [--jobs J] [--povray-jobs P]
//   phong explain SCENE.json X Y [--sample K] [--json] [--width W] [--height H] [--samples N]
//   phong compare SCENE.json IMAGE [--encoding linear|srgb] [--fail LSB] [--warn LSB] [--fail-percent P] [--report DIR]
//   phong import SCENE.gltf|glb -o SCENE.json [--camera NAME]
//   phong merge TILES.exr... -o OUT [--bits B] [--compression C]
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <mutex>
#include <new>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>


#include <CLI/CLI.hpp>

#include "app/cli.h"
#include "app/compare.h"
#include "app/explain.h"
#include "app/image_writer.h"
#include "app/import.h"
#include "app/interrupts.h"
#include "app/merge.h"
#include "app/progress.h"
#include "app/render_io.h"
#include "app/render_jobs.h"
#include "app/version.h"
#include "app/warnings.h"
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

struct RenderArgs {
  std::vector<std::string> scenes, sizes;
  std::string output, crop, shard;
  phong::OutputOverrides overrides;
  int threads = 0, bits = 0;
  bool layers = false, stats = false, no_warnings = false;
  phong::RenderIo io;  // standard streams, EXR compression, --json (app/render_io.h)
  phong::ProgressOptions progress;
};

// "--crop X0,Y0,X1,Y1": four integers; checked against each image's size when it is known.
std::optional<phong::PixelWindow> parse_crop(const std::string& text) {
  phong::PixelWindow w;
  char end = 0;
  if (std::sscanf(text.c_str(), "%d,%d,%d,%d%c", &w.x0, &w.y0, &w.x1, &w.y1, &end) != 4) return std::nullopt;
  return w;
}

// "--shard I/N", 0 ≤ I < N: this run renders the batch's images k with k % N == I.
struct Shard {
  long long index = 0, count = 1;
  bool has(long long image) const { return image % count == index; }
};
std::optional<Shard> parse_shard(const std::string& text) {
  Shard s;
  char end = 0;
  if (std::sscanf(text.c_str(), "%lld/%lld%c", &s.index, &s.count, &end) != 2 || s.count < 1 || s.index < 0 ||
      s.index >= s.count)
    return std::nullopt;
  return s;
}

// Which image of how many this run renders, for the progress line.
struct BatchPlace {
  long long done = 0, total = 1;
};

// One image: compile the loaded scene for `output`, render, and hand the image to the writer
// (its errors and --stats lines come back from it, report_written). A scene too big for this
// machine's memory (or for the renderer's 32-bit indices) is an error naming the scene, not a
// crash; nothing is written then, and false returned. The scene's last image (`last`) consumes
// its objects (compile(Scene&&)), so a big mesh is not held twice.
bool render_image(phong::Scene& scene, bool last, const std::string& scene_file, const phong::Output& output,
                  const std::string& path, const std::string& identity, const RenderArgs& args,
                  phong::WorkerPool& pool, phong::ImageWriter& writer, phong::ImageLayers& spare, double load_s,
                  const std::optional<phong::PixelWindow>& crop, phong::Progress& progress, BatchPlace place) {
  // A spare image too small for this one would only be freed by the render: free it before the
  // compile, which may need the memory.
  const std::size_t pixels = crop ? static_cast<std::size_t>(crop->width()) * static_cast<std::size_t>(crop->height())
                                  : static_cast<std::size_t>(output.width) * static_cast<std::size_t>(output.height);
  if (spare.color.capacity() < 3 * pixels || (args.layers && spare.depth.capacity() < pixels)) spare = {};
  const phong::WriteOptions options{.bits = args.bits, .layers = args.layers, .identity = identity};
  // An image that cannot be written is not traced: its folder is checked now, its format and
  // options as soon as OpenImageIO has loaded (now, or by the first render thread to finish a
  // tile after the load, which then stops the render).
  for (const phong::Diagnostics& e :
       {phong::render_output_replaces_a_scene(path, args.scenes), phong::render_output_folder_problem(path)}) {
    if (!e.empty()) {
      report(e);
      return false;
    }
  }
  std::atomic<bool> output_checked{false}, stop{false};
  phong::Diagnostics refused;  // written once, by whoever checks first
  const auto check_output = [&] {
    if (output_checked.exchange(true)) return;
    refused = phong::render_output_problem(path, options, args.io);
    if (!refused.empty()) stop = true;
  };
  if (phong::image_library_loaded()) check_output();
  if (!refused.empty()) {
    report(refused);
    return false;
  }
  const auto t1 = Clock::now();
  phong::ImageWriter::Job job;
  phong::RenderFigures figures;
  const auto counts = [&](int done, int total) {
    std::vector<phong::ProgressCount> c = {{"tiles", done, total}};
    if (place.total > 1) c.push_back({"images", place.done, place.total});
    return c;
  };
  std::atomic<int> tiles{0}, tiles_done{0};  // set by the render threads
  try {
    const phong::RenderPlan plan =
        last ? phong::compile(std::move(scene), output, {.pool = &pool}) : phong::compile(scene, output, {.pool = &pool});
    const double build_s = seconds_since(t1);
    const auto t2 = Clock::now();
    progress.begin(path);
    job.image = phong::render(plan, {.layers = args.layers,
                                     .pool = &pool,
                                     .crop = crop,
                                     .tile_done =
                                         [&](int done, int total) {
                                           tiles = total;
                                           // the largest count any thread has reported
                                           for (int seen = tiles_done.load(); seen < done &&
                                                !tiles_done.compare_exchange_weak(seen, done);) {
                                           }
                                           if (!output_checked.load(std::memory_order_relaxed) &&
                                               phong::image_library_loaded())
                                             check_output();
                                           progress.update(counts(done, total));
                                         },
                                     .stop = &stop},
                              std::move(spare));
    if (!refused.empty()) {  // the threads are done: `refused` is as the checking one left it
      progress.finish(counts(tiles_done, tiles));  // how far it got
      report(refused);
      spare = std::move(job.image);
      return false;
    }
    figures = {scene_file, path, plan.width, plan.height, plan.samples, phong::stats_of(plan), load_s, build_s,
               seconds_since(t2)};
    ++place.done;
    progress.finish(counts(tiles, tiles));
  } catch (const std::bad_alloc&) {
    report({{scene_file, "out of memory compiling or rendering it at " + std::to_string(output.width) + "x" +
                             std::to_string(output.height) + (args.layers ? " with --layers" : "") +
                             ": render it smaller, without --layers, or on a machine with more memory"}});
    return false;
  } catch (const std::length_error& e) {
    report({{scene_file, e.what()}});
    return false;
  }
  job.write = [figures, path, options, io = args.io](const phong::ImageLayers& image) mutable {
    const auto waited = Clock::now();
    phong::Diagnostics errors = phong::image_library_ready(), warnings;
    figures.wait_s = seconds_since(waited);  // OpenImageIO still loading (image_library.h)
    if (errors.empty()) {
      const auto t3 = Clock::now();
      phong::WriteOptions write_options = options;
      write_options.warnings = &warnings;
      try {
        errors = phong::write_render_output(image, path, write_options, io);
      } catch (const std::bad_alloc&) {
        errors = {{path, "out of memory writing the image: write it without --layers, or on a machine with more memory"}};
      }
      figures.write_s = seconds_since(t3);
    }
    return phong::ImageWriter::Result{std::move(errors), std::move(warnings), std::move(figures), {}};
  };
  writer.submit(std::move(job));  // the plan is gone now; the image is the writer's
  return true;
}

// The writer's results in order: errors reported, warnings printed (as the scene's are, unless
// --no-warnings or --quiet), --stats lines printed, each image counted; the last image is kept
// as the next render's `spare` buffers.
void report_written(std::vector<phong::ImageWriter::Result> results, const RenderArgs& args, int& images,
                    int& failed, phong::ImageLayers& spare) {
  for (phong::ImageWriter::Result& r : results) {
    spare = std::move(r.image);
    if (!args.no_warnings && !args.progress.quiet)
      for (const phong::Diagnostic& w : r.warnings) std::fprintf(stderr, "%s\n", w.format("warning").c_str());
    if (!r.errors.empty()) {
      report(r.errors);
      ++failed;
      continue;
    }
    ++images;
    if (args.stats) phong::print_render_stats(r.figures, args.io.json);
  }
}

// Every scene at every --size (or at its own size): one image each. A scene that fails to load
// or an image that fails to write is reported and the others still render; exit code 1 then.
int run_render(const RenderArgs& args, phong::WorkerPool& pool, phong::ImageWriter& writer) {
  const auto start = Clock::now();
  phong::Diagnostics errors = phong::check_render_io(args.scenes, args.output, args.io);
  // --crop, --shard and --size are well-formed: the command line checked them (value_of_form).
  std::optional<phong::PixelWindow> crop;
  if (!args.crop.empty()) crop = parse_crop(args.crop);
  Shard shard;
  if (!args.shard.empty()) shard = *parse_shard(args.shard);
  std::vector<std::optional<phong::ImageSize>> sizes;
  for (const std::string& text : args.sizes) sizes.push_back(phong::parse_image_size(text));
  if (sizes.empty()) sizes.emplace_back();  // the scene's own (or --width/--height) size
  const auto pattern = phong::OutputPattern::parse(args.output, args.scenes.size(), sizes.size(), errors);
  if (!errors.empty()) return report(errors);

  std::map<std::filesystem::path, std::string> written;  // output → the scene it came from
  phong::Progress progress(args.progress, "render");
  phong::WarningPrinter warnings(!args.no_warnings && !args.progress.quiet);
  // The batch's images are numbered scene by scene, size by size; this run renders its shard's.
  const auto per_scene = static_cast<long long>(sizes.size());
  BatchPlace place{0, 0};
  for (long long k = 0; k < static_cast<long long>(args.scenes.size()) * per_scene; ++k) place.total += shard.has(k);
  if (place.total == 0 && !args.progress.quiet)
    std::fprintf(stderr, "phong: --shard %s: no image of this batch of %lld is this shard's; nothing to render\n",
                 args.shard.c_str(), static_cast<long long>(args.scenes.size()) * per_scene);
  int images = 0, failed = 0;
  phong::ImageLayers spare;  // a written image, whose buffers the next render reuses
  for (std::size_t scene_index = 0; scene_index < args.scenes.size(); ++scene_index) {
    const std::string& scene_file = args.scenes[scene_index];
    std::vector<std::size_t> mine;  // the scene's sizes whose images are this shard's
    for (std::size_t size_index = 0; size_index < sizes.size(); ++size_index)
      if (shard.has(static_cast<long long>(scene_index) * per_scene + static_cast<long long>(size_index)))
        mine.push_back(size_index);
    if (mine.empty()) continue;  // another shard's scene: not even loaded
    const auto t0 = Clock::now();
    std::uint64_t text_hash = 0;
    phong::LoadResult loaded = phong::load_render_scene(scene_file, text_hash);  // "-": standard input
    if (!loaded.ok()) {
      report(loaded.errors);
      failed += static_cast<int>(mine.size());
      continue;
    }
    args.overrides.apply(loaded.scene);
    double load_s = seconds_since(t0);  // counted in the first image of the scene only
    for (const std::size_t size_index : mine) {
      const auto& size = sizes[size_index];
      phong::Output output = loaded.scene.output;
      if (size) {
        output.width = size->width;
        output.height = size->height;
      }
      const std::string path = pattern->expand(scene_file, output.width, output.height, output.samples);
      const std::string asked = size ? "--size " + args.sizes[size_index] : args.overrides.size_options();
      if (const phong::Diagnostics e = phong::image_size_problem(loaded.scene.source, output, asked); !e.empty()) {
        report(e);
        ++failed;
        continue;
      }
      if (crop && !crop->fits(output.width, output.height)) {
        report({{"--crop " + args.crop, "is not a window of " + path + "'s " + std::to_string(output.width) + "x" +
                                            std::to_string(output.height) + " pixels: need 0 ≤ X0 < X1 ≤ " +
                                            std::to_string(output.width) + " and 0 ≤ Y0 < Y1 ≤ " +
                                            std::to_string(output.height)}});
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
      warnings.print(loaded.scene, output);
      if (!render_image(loaded.scene, size_index == mine.back(), scene_file, output, path,
                        phong::image_identity(text_hash, output), args, pool, writer, spare, load_s, crop, progress,
                        place))
        ++failed;
      report_written(writer.take_done(), args, images, failed, spare);
      ++place.done;
      load_s = 0;
    }
  }
  report_written(writer.finish(), args, images, failed, spare);
  if (args.stats && images + failed > 1) phong::print_batch_stats(images, failed, seconds_since(start), args.io.json);
  return failed == 0 ? 0 : 1;
}

struct ExportArgs {
  std::string scene, output;
  phong::OutputOverrides overrides;
  bool per_light = false;
};

int run_export(const ExportArgs& args) {
  phong::LoadResult loaded = phong::load_scene_file(args.scene);
  if (!loaded.ok()) return report(loaded.errors);
  args.overrides.apply(loaded.scene);
  // POV-Ray would render it, but phong could neither render nor validate the image.
  if (const phong::Diagnostics e =
          phong::image_size_problem(loaded.scene.source, loaded.scene.output, args.overrides.size_options());
      !e.empty())
    return report(e);
  phong::pov::ExportOptions options;
  options.per_light = args.per_light;
  const phong::pov::Export e = phong::pov::export_scene(loaded.scene, options);
  if (!e.errors.empty()) return report(e.errors);
  return report(phong::pov::write_export(e, args.output, {args.scene}));
}

struct ValidateArgs {
  std::vector<std::string> scenes;
  phong::OutputOverrides overrides;
  phong::ValidateOptions options;
  int jobs = 0;
  bool no_warnings = false;
  phong::ProgressOptions progress;
};

// Validates every scene, `jobs` at a time; prints one line per scene as it finishes (PASS,
// FAIL with the failing comparisons and classes, ERROR with its cause). Exit status 0 when all
// passed, 1 when some failed, 2 when some could not be validated (or the reports not written,
// or, found before any scene is loaded, could not be: validate_report_problem).
int run_validate(ValidateArgs& args) {
  const std::vector<std::filesystem::path> scenes(args.scenes.begin(), args.scenes.end());
  if (const phong::Diagnostics e = phong::validate_report_problem(scenes, args.options); !e.empty()) {
    report(e);
    return 2;
  }
  if (const phong::Diagnostics missing = phong::image_library_ready(); !missing.empty()) {
    report(missing);
    return 2;
  }
  const std::size_t count = args.scenes.size();
  phong::WarningPrinter warnings(!args.no_warnings && !args.progress.quiet);
  for (const std::string& scene : args.scenes) warnings.print_file(scene, [&](phong::Scene& s) { args.overrides.apply(s); });
  // Progress: scenes finished of all, and POV-Ray passes finished of those planned so far.
  phong::Progress progress(args.progress, "validate");
  std::mutex mutex;  // the counts below and the lines printed
  std::map<std::string, std::pair<int, int>> passes;
  std::size_t scenes_done = 0;
  const auto counts = [&] {
    long long done = 0, total = 0;
    for (const auto& [scene, p] : passes) done += p.first, total += p.second;
    return std::vector<phong::ProgressCount>{{"scenes", static_cast<long long>(scenes_done), static_cast<long long>(count)},
                                             {"passes", done, total}};
  };
  progress.begin("");
  args.options.progress = [&](const std::string& scene, int done, int total) {
    const std::lock_guard lock(mutex);
    passes[scene] = {done, total};
    progress.update(counts());
  };
  std::vector<phong::SceneReport> reports(count);
  std::atomic<std::size_t> next{0};
  int passed = 0, failed = 0, errors = 0;
  const auto work = [&] {
    for (std::size_t i = next++; i < count; i = next++) {
      phong::SceneReport r = phong::validate_scene(args.scenes[i], args.options,
                                                   [&](phong::Scene& s) { args.overrides.apply(s); });
      std::unique_lock lock(mutex);
      progress.clear();
      if (r.status == phong::ValidationStatus::error) {
        std::printf("ERROR %s: %s\n", r.name.c_str(), r.error.c_str());
        ++errors;
      } else {
        double image_max = 0;
        for (const phong::Comparison& c : r.comparisons)
          if (c.name == "image") image_max = c.stats.max;
        for (const phong::ClassCount& c : r.classes)
          if (!c.passed)
            std::fprintf(stderr, "  %s: %s pixels %.3f%% of the image > limit %.3f%%\n", r.name.c_str(),
                         phong::to_string(c.pixel_class), 100 * c.fraction, 100 * c.limit);
        for (const phong::PixelFinding& f : r.findings)
          if (f.pixel_class == "unexplained")
            std::fprintf(stderr, "  %s: %s: unexplained pixel (%d, %d) channel %d: phong %.6g, POV-Ray %.6g, %.3f LSB "
                                 "(inspect: phong explain %s %d %d%s)\n",
                         r.name.c_str(), f.comparison.c_str(), f.x, f.y, f.channel, f.phong, f.povray, f.error_lsb,
                         r.scene.c_str(), f.x, f.y, r.explain_options.c_str());
        std::int64_t excluded = 0;
        for (const phong::ClassCount& c : r.classes) excluded += c.pixels;
        std::printf("%s %s: image max %.3f LSB, %lld of %lld pixels explained by a class (silhouette %lld)\n",
                    phong::to_string(r.status), r.name.c_str(), image_max, static_cast<long long>(excluded),
                    static_cast<long long>(r.pixels), static_cast<long long>(r.silhouette_pixels));
        (r.passed ? passed : failed)++;
      }
      std::fflush(stdout);
      ++scenes_done;
      progress.update(counts());
      lock.unlock();
      reports[i] = std::move(r);
    }
  };
  {
    const int jobs = args.jobs > 0 ? args.jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    std::vector<std::jthread> workers;
    for (int t = 1; t < std::min<int>(jobs, static_cast<int>(count)); ++t) workers.emplace_back(work);
    work();
  }
  progress.finish(counts());
  const phong::Diagnostics written = phong::write_reports(reports, args.options);
  if (written.empty())
    std::printf("report: %s (and index.md)\n", (args.options.report_dir / "index.html").c_str());
  else report(written);
  if (errors > 0) std::printf("%d could not be validated\n", errors);
  std::printf("%d passed, %d failed\n", passed, failed);
  if (errors > 0 || !written.empty()) return 2;
  return failed == 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"phong: exact Phong-model images from JSON scenes, validated against POV-Ray 3.7"};
  app.require_subcommand(1);
  app.set_version_flag("--version", phong::version_text, "print phong's version, git revision and OpenImageIO's");

  RenderArgs render;
  CLI::App* cmd = app.add_subcommand("render", "render a scene to an image (format from OUT's extension)");
  cmd->add_option("scenes", render.scenes, "scene files (JSON; - reads one from standard input)")->required();
  cmd->add_option("-o,--output", render.output,
                  "output image: .exr (float), .png (8-bit sRGB), ...; with several scenes or sizes a pattern "
                  "with {scene}, {width}, {height}, {samples}; - writes to standard output (with --format)")
      ->required();
  render.overrides.add_to(cmd);
  cmd->add_option("--size", render.sizes, "render at WIDTHxHEIGHT (repeat for several sizes)")
      ->excludes("--width")
      ->excludes("--height")
      ->check(phong::value_of_form([](const std::string& s) { return phong::parse_image_size(s).has_value(); },
                                   "WIDTHxHEIGHT, e.g. 1920x1080 (sides 1…" + std::to_string(phong::kMaxImageSide) +
                                       ")"));
  cmd->add_option("--threads", render.threads, "render threads (0: all hardware threads)")->check(phong::whole_number_in(0, 1024));
  cmd->add_option("--bits", render.bits, "bits per channel: 8 (sRGB), 16 (linear; half in EXR), 32 (float)")
      ->check(phong::whole_number())
      ->check(CLI::IsMember({8, 16, 32}));
  cmd->add_flag("--layers", render.layers, "EXR: also write ambient, diffuse, specular, normal, depth and id layers");
  cmd->add_flag("--stats", render.stats,
                "print the compiled scene's size and paths (shading, traversal) and the load, build, trace and "
                "write times");
  cmd->add_option("--crop", render.crop,
                  "render only the pixels X0 <= x < X1, Y0 <= y < Y1 (EXR: the whole image stays the display "
                  "window; phong merge assembles the tiles)")
      ->type_name("X0,Y0,X1,Y1")
      ->check(phong::value_of_form([](const std::string& s) { return parse_crop(s).has_value(); },
                                   "X0,Y0,X1,Y1: the pixels X0 ≤ x < X1, Y0 ≤ y < Y1, e.g. 0,0,960,540"));
  cmd->add_option("--shard", render.shard,
                  "render only the batch's images k (numbered from 0, scene by scene, size by size) with k % N == I")
      ->type_name("I/N")
      ->check(phong::value_of_form([](const std::string& s) { return parse_shard(s).has_value(); },
                                   "I/N with 0 ≤ I < N, e.g. 0/4 … 3/4"));
  phong::add_no_warnings_flag(cmd, render.no_warnings);
  phong::add_render_io_options(*cmd, render.io);
  phong::add_progress_options(*cmd, render.progress);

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
  validate_cmd->add_option("--threads", val.options.threads, "phong render threads per scene (0: all)")
      ->check(phong::whole_number_in(0, 1024));
  validate_cmd->add_option("--jobs", val.jobs, "scenes validated at once (0: one per hardware thread)")
      ->check(phong::whole_number_in(0, 256));
  validate_cmd->add_option("--povray-jobs", val.options.povray_jobs,
                           "POV-Ray processes at once per scene (0: four per hardware thread)")
      ->check(phong::whole_number_in(0, 256));
  val.overrides.add_to(validate_cmd);
  phong::add_no_warnings_flag(validate_cmd, val.no_warnings);
  phong::add_progress_options(*validate_cmd, val.progress);

  const phong::ExplainCommand explain(app);
  const auto compare = phong::add_compare_command(app);
  const auto import_cmd = phong::add_import_command(app);
  const auto merge = phong::add_merge_command(app);

  if (const std::optional<int> status = phong::parse_command_line(app, argc, argv)) return *status;
  // OpenImageIO loads on its own thread while the scene is parsed, compiled and traced; the
  // render threads are made first, as no thread can start while it loads (worker_pool.h).
  phong::undo_writes_on_interrupt();  // Ctrl-C or a cancel leaves no partial file (app/interrupts.h)
  std::optional<phong::WorkerPool> pool;
  std::optional<phong::ImageWriter> writer;
  if (cmd->parsed()) {
    pool.emplace(render.threads);
    writer.emplace();
  }
  if (cmd->parsed() || validate_cmd->parsed() || phong::parsed(*compare) || phong::parsed(*merge))
    phong::start_loading_image_library();
  if (cmd->parsed()) return run_render(render, *pool, *writer);
  if (export_cmd->parsed()) return run_export(exp);
  if (validate_cmd->parsed()) return run_validate(val);
  if (explain.parsed()) return explain.run();
  if (phong::parsed(*compare)) return phong::run_compare(*compare);
  if (phong::parsed(*import_cmd)) return phong::run_import(*import_cmd);
  if (phong::parsed(*merge)) return phong::run_merge(*merge);
  return 2;
}
