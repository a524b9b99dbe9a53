// The phong command line. The only place that prints diagnostics and decides exit codes:
//   phong render SCENE.json -o OUT [--width W] [--height H] [--samples N] [--threads T]
//                                  [--bits B] [--layers] [--stats]
#include <chrono>
#include <cstdio>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "image/image_io.h"
#include "renderer/render.h"
#include "scene/loader.h"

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
  std::string scene, output;
  std::optional<int> width, height, samples;
  int threads = 0, bits = 0;
  bool layers = false, stats = false;
};

int run_render(const RenderArgs& args) {
  const auto t0 = Clock::now();
  phong::LoadResult loaded = phong::load_scene_file(args.scene);
  if (!loaded.ok()) return report(loaded.errors);
  phong::Scene& scene = loaded.scene;
  if (args.width) scene.output.width = *args.width;
  if (args.height) scene.output.height = *args.height;
  if (args.samples) scene.output.samples = *args.samples;
  const double load_s = seconds_since(t0);

  const auto t1 = Clock::now();
  const phong::RenderPlan plan = phong::compile(scene, scene.output);
  const double build_s = seconds_since(t1);

  const auto t2 = Clock::now();
  const phong::ImageLayers image = phong::render(plan, {.threads = args.threads, .layers = args.layers});
  const double trace_s = seconds_since(t2);

  const auto t3 = Clock::now();
  const phong::Diagnostics errors = phong::write_image(image, args.output, {.bits = args.bits, .layers = args.layers});
  if (!errors.empty()) return report(errors);
  const double write_s = seconds_since(t3);

  if (args.stats) {
    std::fprintf(stderr,
                 "phong: %dx%d, %d×%d samples, %zu triangles, %zu BVH nodes\n"
                 "phong: load %.4f s, build %.4f s, trace %.4f s, write %.4f s, total %.4f s\n",
                 plan.width, plan.height, plan.samples, plan.samples, plan.triangles.size(), plan.bvh.nodes.size(),
                 load_s, build_s, trace_s, write_s, seconds_since(t0));
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"phong: exact Phong-model images from JSON scenes, validated against POV-Ray 3.7"};
  app.require_subcommand(1);

  RenderArgs render;
  CLI::App* cmd = app.add_subcommand("render", "render a scene to an image (format from OUT's extension)");
  cmd->add_option("scene", render.scene, "scene file (JSON)")->required();
  cmd->add_option("-o,--output", render.output, "output image: .exr (float), .png (8-bit sRGB), ...")->required();
  cmd->add_option("--width", render.width, "override output.width")->check(CLI::Range(1, 16384));
  cmd->add_option("--height", render.height, "override output.height")->check(CLI::Range(1, 16384));
  cmd->add_option("--samples", render.samples, "override output.samples (N×N per pixel)")->check(CLI::Range(1, 64));
  cmd->add_option("--threads", render.threads, "render threads (0: all hardware threads)")->check(CLI::Range(0, 1024));
  cmd->add_option("--bits", render.bits, "bits per channel: 8 (sRGB), 16 (linear; half in EXR), 32 (float)")
      ->check(CLI::IsMember({8, 16, 32}));
  cmd->add_flag("--layers", render.layers, "EXR: also write ambient, diffuse, specular, normal, depth and id layers");
  cmd->add_flag("--stats", render.stats, "print load, build, trace and write times");

  CLI11_PARSE(app, argc, argv);
  if (cmd->parsed()) return run_render(render);
  return 2;
}
