// phong's own trace time on a scene: loaded and compiled once with the renderer's loader and
// compiler, then rendered `renders` times in this process on a pool of `threads`, each render
// into the last one's buffers as a batch does (renderer/render.h), with no image written and
// no OpenImageIO in the process: what bench/run.py reports as "phong trace" beside POV-Ray's
// own Trace Time. Prints one JSON line: every render's seconds, the first one included (it
// alone faults in its image's memory). --layers also fills every layer (as `phong render
// --layers` and `phong validate` do). --avx2 0, --lanes 0 and --shade-lanes 0 turn off
// CompileOptions::avx2, ::triangle_lanes and ::shade_lanes (renderer/render_plan.h), to weigh
// one path against another in one build.
//   trace_bench SCENE.json [--renders N] [--threads T] [--layers 1] [--avx2 0] [--lanes 0] [--shade-lanes 0]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "renderer/render.h"
#include "renderer/worker_pool.h"
#include "scene/loader.h"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr,
                 "usage: trace_bench SCENE.json [--renders N] [--threads T] [--layers 1] [--avx2 0] [--lanes 0] "
                 "[--shade-lanes 0]\n");
    return 2;
  }
  int renders = 3, threads = 2;
  bool layers = false, lanes = true, avx2 = true, shade_lanes = true;
  for (int i = 2; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    if (flag == "--renders") renders = std::atoi(argv[i + 1]);
    else if (flag == "--threads") threads = std::atoi(argv[i + 1]);
    else if (flag == "--layers") layers = std::atoi(argv[i + 1]) != 0;
    else if (flag == "--lanes") lanes = std::atoi(argv[i + 1]) != 0;
    else if (flag == "--shade-lanes") shade_lanes = std::atoi(argv[i + 1]) != 0;
    else if (flag == "--avx2") avx2 = std::atoi(argv[i + 1]) != 0;
  }
  const phong::LoadResult loaded = phong::load_scene_file(argv[1]);
  if (!loaded.ok()) {
    for (const auto& d : loaded.errors) std::fprintf(stderr, "%s\n", d.format().c_str());
    return 1;
  }
  phong::WorkerPool pool(threads);
  const phong::RenderPlan plan =
      phong::compile(loaded.scene, loaded.scene.output, {.avx2 = avx2, .triangle_lanes = lanes, .shade_lanes = shade_lanes, .pool = &pool});
  phong::ImageLayers image;
  std::string seconds;
  for (int k = 0; k < renders; ++k) {
    const auto t0 = std::chrono::steady_clock::now();
    image = phong::render(plan, {.layers = layers, .pool = &pool}, std::move(image));
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    seconds += (k ? ", " : "") + std::to_string(s);
  }
  std::printf("{\"threads\": %d, \"trace_s\": [%s]}\n", pool.threads(), seconds.c_str());
  return 0;
}
