// Micro-benchmarks (Google Benchmark), outside ctest: BVH build, closest-hit and any-hit
// traversal in rays per second, and each shading specialisation against the generic path in
// the same run (CompileOptions off = baseline). Run build-perf/bench/micro_bench.
#include <random>

#include <benchmark/benchmark.h>
#include <glm/geometric.hpp>

#include "renderer/render.h"
#include "renderer/trace.h"

namespace phong {
namespace {

Scene random_triangles(int count) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> pos(-10, 10), size(0.05, 0.5);
  Scene s;
  s.materials.push_back({});
  for (int i = 0; i < count; ++i) {
    Triangle t;
    const Vec3 c(pos(rng), pos(rng), pos(rng));
    t.vertices[0] = c;
    t.vertices[1] = c + Vec3(size(rng), 0, size(rng));
    t.vertices[2] = c + Vec3(0, size(rng), size(rng));
    s.objects.push_back({t, Mat4(1.0), 0, ""});
  }
  return s;
}

void BM_BvhBuild(benchmark::State& state) {
  const Scene s = random_triangles(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(compile(s, {64, 64, 1}));
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_BvhBuild)->Arg(1 << 12)->Arg(1 << 16)->Arg(1 << 18)->Unit(benchmark::kMillisecond);

// build_bvh alone (BM_BvhBuild is all of compile()), over the same triangles' boxes: items/s.
void BM_BuildBvhFromBoxes(benchmark::State& state) {
  const RenderPlan plan = compile(random_triangles(static_cast<int>(state.range(0))), {64, 64, 1});
  std::vector<Aabb> boxes;
  for (const TrianglePrim& t : plan.of<TrianglePrim>()) boxes.push_back(bounds_of(geometry_of(plan, t)));
  for (auto _ : state) benchmark::DoNotOptimize(build_bvh(boxes));
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_BuildBvhFromBoxes)->Arg(1 << 12)->Arg(1 << 16)->Arg(1 << 18)->Unit(benchmark::kMillisecond);

std::vector<Ray> random_rays(int count) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Ray> rays;
  for (int i = 0; i < count; ++i)
    rays.push_back({Vec3(u(rng), u(rng), u(rng)) * 12.0, glm::normalize(Vec3(u(rng), u(rng), u(rng)))});
  return rays;
}

void BM_ClosestHit(benchmark::State& state) {
  const Scene s = random_triangles(static_cast<int>(state.range(0)));
  const RenderPlan plan = compile(s, {64, 64, 1});
  const std::vector<Ray> rays = random_rays(4096);
  for (auto _ : state)
    for (const Ray& r : rays) benchmark::DoNotOptimize(closest_hit(plan, r, plan.epsilon));
  state.SetItemsProcessed(state.iterations() * static_cast<long>(rays.size()));  // rays/s
}
BENCHMARK(BM_ClosestHit)->Arg(1 << 12)->Arg(1 << 18);

void BM_AnyHit(benchmark::State& state) {
  const Scene s = random_triangles(static_cast<int>(state.range(0)));
  const RenderPlan plan = compile(s, {64, 64, 1});
  const std::vector<Ray> rays = random_rays(4096);
  for (auto _ : state)
    for (const Ray& r : rays) benchmark::DoNotOptimize(occluded(plan, r, plan.epsilon, 30.0, {}));
  state.SetItemsProcessed(state.iterations() * static_cast<long>(rays.size()));
}
BENCHMARK(BM_AnyHit)->Arg(1 << 12)->Arg(1 << 18);

// Spheres on a plane under `lights` point lights; arg 1 selects the path: 0 generic
// (baseline), 1 specialised, 2 specialised + light culling, 3 specialised + occluder hints.
// Every light has `model`'s attenuation (a windowed one with radius 1.5).
Scene lit_field(int lights, const Attenuation& model, double ks, bool shadows) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-6, 6);
  Scene s;
  s.output = {160, 90, 1};
  s.camera.position = {0, 6, 10};
  s.camera.look_at = {0, -1, 0};
  Material m;
  m.ks = ks;
  s.materials.push_back(m);
  Plane p;
  p.point = {0, -1, 0};
  s.objects.push_back({p, Mat4(1.0), 0, ""});
  for (int i = 0; i < 100; ++i) {
    Sphere sp;
    sp.center = {u(rng), -0.6, u(rng)};
    sp.radius = 0.4;
    s.objects.push_back({sp, Mat4(1.0), 0, ""});
  }
  for (int i = 0; i < lights; ++i) {
    Light l;
    l.position = {u(rng), 0.5, u(rng)};
    l.intensity = Color(0.3);
    l.shadows = shadows;
    l.attenuation = model;
    if (Windowed* w = std::get_if<Windowed>(&l.attenuation)) w->radius = 1.5;
    s.lights.push_back(l);
  }
  return s;
}

void run_render(benchmark::State& state, const Scene& s) {
  const int path = static_cast<int>(state.range(0));
  const RenderPlan plan = compile(
      s, s.output,
      {.specialise = path >= 1, .cull_lights = path == 2, .occluder_hints = path == 3, .one_kind_items = path >= 1});
  for (auto _ : state) benchmark::DoNotOptimize(render(plan, {.threads = 1}));
  state.SetItemsProcessed(state.iterations() * s.output.width * s.output.height);  // pixels/s
}

void BM_ShadeNoSpecularNoAttenuation(benchmark::State& state) {
  run_render(state, lit_field(4, NoAttenuation{}, 0.0, true));
}
BENCHMARK(BM_ShadeNoSpecularNoAttenuation)->Arg(0)->Arg(1)->Arg(3);

void BM_ShadeNoShadows(benchmark::State& state) { run_render(state, lit_field(4, NoAttenuation{}, 0.5, false)); }
BENCHMARK(BM_ShadeNoShadows)->Arg(0)->Arg(1);

void BM_Shade1000WindowedLights(benchmark::State& state) {
  run_render(state, lit_field(1000, Windowed{}, 0.5, true));
}
BENCHMARK(BM_Shade1000WindowedLights)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace phong

BENCHMARK_MAIN();
