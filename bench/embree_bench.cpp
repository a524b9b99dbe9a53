// Embree 3 on the same triangles, camera rays and shadow rays as phong, for the mesh
// benchmarks (bench/run.py): a reference point for traversal speed, not a renderer. It loads
// the scene with phong's loader and compiler (so the triangles are phong's world-space
// triangles, rounded to float as Embree stores them), adds each plane as two large
// triangles, traces one camera ray per pixel and one shadow ray to the first light where
// N·L > 0, with rtcIntersect1/rtcOccluded1 and with 16-wide packets (rtcIntersect16 /
// rtcOccluded16 over 4×4 pixel blocks), over 2 threads. Prints one JSON line of seconds.
#include <embree3/rtcore.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include <glm/geometric.hpp>

#include "renderer/render.h"
#include "scene/loader.h"

namespace {

using phong::Vec3;
using Clock = std::chrono::steady_clock;

double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

struct Setup {
  phong::RenderPlan plan;
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  Vec3 light{0, 0, 0};
};

RTCScene build_scene(RTCDevice device, const phong::RenderPlan& plan) {
  RTCScene scene = rtcNewScene(device);
  RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  const std::size_t n = plan.of<phong::TrianglePrim>().size() + 2 * plan.of<phong::PlanePrim>().size();
  auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                        3 * sizeof(float), 3 * n));
  auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                             3 * sizeof(unsigned), n));
  std::size_t k = 0;
  auto put = [&](const Vec3& a, const Vec3& b, const Vec3& c) {
    const Vec3 p[3] = {a, b, c};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) v[9 * k + 3 * static_cast<std::size_t>(i) + static_cast<std::size_t>(j)] = static_cast<float>(p[i][j]);
    for (unsigned i = 0; i < 3; ++i) idx[3 * k + i] = static_cast<unsigned>(3 * k + i);
    ++k;
  };
  for (const phong::TrianglePrim& t : plan.of<phong::TrianglePrim>()) {
    const phong::TriangleGeom tri = phong::geometry_of(plan, t);
    put(tri.p0, tri.p0 + tri.e1, tri.p0 + tri.e2);
  }
  for (const phong::PlanePrim& p : plan.of<phong::PlanePrim>()) {
    // A square of side 2e3 scene sizes around the plane's point stands in for the plane.
    const Vec3 a = glm::normalize(glm::cross(p.normal, std::abs(p.normal.x) < 0.9 ? Vec3(1, 0, 0) : Vec3(0, 1, 0)));
    const Vec3 b = glm::cross(p.normal, a);
    const double s = 1e3 * plan.scene_size;
    put(p.point - s * a - s * b, p.point + s * a - s * b, p.point + s * a + s * b);
    put(p.point - s * a - s * b, p.point + s * a + s * b, p.point - s * a + s * b);
  }
  rtcCommitGeometry(g);
  rtcAttachGeometry(scene, g);
  rtcReleaseGeometry(g);
  rtcSetSceneBuildQuality(scene, RTC_BUILD_QUALITY_HIGH);
  rtcCommitScene(scene);
  return scene;
}

template <typename Body>
void parallel_rows(int height, int threads, int step, Body body) {
  std::atomic<int> next{0};
  auto work = [&] {
    for (int y = next.fetch_add(step); y < height; y = next.fetch_add(step)) body(y);
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
}

void fill_ray(RTCRay& r, const phong::Ray& ray, float tfar) {
  r.org_x = static_cast<float>(ray.origin.x);
  r.org_y = static_cast<float>(ray.origin.y);
  r.org_z = static_cast<float>(ray.origin.z);
  r.dir_x = static_cast<float>(ray.direction.x);
  r.dir_y = static_cast<float>(ray.direction.y);
  r.dir_z = static_cast<float>(ray.direction.z);
  r.tnear = 0;
  r.tfar = tfar;
  r.time = 0;
  r.mask = 0xFFFFFFFF;
  r.flags = 0;
}

// One ray at a time: camera ray, then the shadow ray if the light is in front of the surface.
double trace_single(const Setup& s, int threads, std::atomic<long>& lit) {
  const phong::RenderPlan& p = s.plan;
  const auto t0 = Clock::now();
  parallel_rows(p.height, threads, 1, [&](int y) {
    RTCIntersectContext ctx;
    long count = 0;
    for (int x = 0; x < p.width; ++x) {
      const phong::Ray ray = phong::camera_ray(p.camera, (x + 0.5) / p.width, (y + 0.5) / p.height);
      rtcInitIntersectContext(&ctx);
      RTCRayHit rh;
      fill_ray(rh.ray, ray, 1e30f);
      rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
      rtcIntersect1(s.scene, &ctx, &rh);
      if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) continue;
      Vec3 n = glm::normalize(Vec3(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z));
      if (glm::dot(n, ray.direction) > 0) n = -n;
      const Vec3 P = ray.origin + static_cast<double>(rh.ray.tfar) * ray.direction;
      const Vec3 to = s.light - P;
      const double d = glm::length(to);
      const Vec3 L = to / d;
      if (glm::dot(n, L) <= 0) continue;
      RTCRay sr;
      fill_ray(sr, {P, L}, static_cast<float>(d) * 0.9999f);
      sr.tnear = 1e-4f;
      rtcInitIntersectContext(&ctx);
      rtcOccluded1(s.scene, &ctx, &sr);
      count += sr.tfar >= 0;
    }
    lit += count;
  });
  return since(t0);
}

// 16-wide packets over 4×4 pixel blocks: camera packet, then a shadow packet.
double trace_packet16(const Setup& s, int threads, std::atomic<long>& lit) {
  const phong::RenderPlan& p = s.plan;
  const auto t0 = Clock::now();
  parallel_rows(p.height, threads, 4, [&](int y0) {
    RTCIntersectContext ctx;
    long count = 0;
    alignas(64) int valid[16];
    alignas(64) int shadow_valid[16];
    for (int x0 = 0; x0 < p.width; x0 += 4) {
      RTCRayHit16 rh;
      phong::Ray rays[16];
      for (int k = 0; k < 16; ++k) {
        const int x = x0 + k % 4, y = y0 + k / 4;
        valid[k] = x < p.width && y < p.height ? -1 : 0;
        rays[k] = phong::camera_ray(p.camera, (x + 0.5) / p.width, (y + 0.5) / p.height);
        rh.ray.org_x[k] = static_cast<float>(rays[k].origin.x);
        rh.ray.org_y[k] = static_cast<float>(rays[k].origin.y);
        rh.ray.org_z[k] = static_cast<float>(rays[k].origin.z);
        rh.ray.dir_x[k] = static_cast<float>(rays[k].direction.x);
        rh.ray.dir_y[k] = static_cast<float>(rays[k].direction.y);
        rh.ray.dir_z[k] = static_cast<float>(rays[k].direction.z);
        rh.ray.tnear[k] = 0;
        rh.ray.tfar[k] = 1e30f;
        rh.ray.time[k] = 0;
        rh.ray.mask[k] = 0xFFFFFFFF;
        rh.ray.flags[k] = 0;
        rh.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
      }
      rtcInitIntersectContext(&ctx);
      ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
      rtcIntersect16(valid, s.scene, &ctx, &rh);
      RTCRay16 sr;
      for (int k = 0; k < 16; ++k) {
        shadow_valid[k] = 0;
        if (!valid[k] || rh.hit.geomID[k] == RTC_INVALID_GEOMETRY_ID) continue;
        Vec3 n = glm::normalize(Vec3(rh.hit.Ng_x[k], rh.hit.Ng_y[k], rh.hit.Ng_z[k]));
        if (glm::dot(n, rays[k].direction) > 0) n = -n;
        const Vec3 P = rays[k].origin + static_cast<double>(rh.ray.tfar[k]) * rays[k].direction;
        const Vec3 to = s.light - P;
        const double d = glm::length(to);
        const Vec3 L = to / d;
        if (glm::dot(n, L) <= 0) continue;
        shadow_valid[k] = -1;
        sr.org_x[k] = static_cast<float>(P.x);
        sr.org_y[k] = static_cast<float>(P.y);
        sr.org_z[k] = static_cast<float>(P.z);
        sr.dir_x[k] = static_cast<float>(L.x);
        sr.dir_y[k] = static_cast<float>(L.y);
        sr.dir_z[k] = static_cast<float>(L.z);
        sr.tnear[k] = 1e-4f;
        sr.tfar[k] = static_cast<float>(d) * 0.9999f;
        sr.time[k] = 0;
        sr.mask[k] = 0xFFFFFFFF;
        sr.flags[k] = 0;
      }
      rtcInitIntersectContext(&ctx);
      rtcOccluded16(shadow_valid, s.scene, &ctx, &sr);
      for (int k = 0; k < 16; ++k) count += shadow_valid[k] && sr.tfar[k] >= 0;
    }
    lit += count;
  });
  return since(t0);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: embree_bench SCENE.json [--threads T]\n");
    return 2;
  }
  int threads = 2;
  for (int i = 2; i + 1 < argc; ++i)
    if (std::string(argv[i]) == "--threads") threads = std::stoi(argv[i + 1]);
  phong::LoadResult loaded = phong::load_scene_file(argv[1]);
  if (!loaded.ok()) {
    std::fprintf(stderr, "%s", phong::format(loaded.errors).c_str());
    return 1;
  }
  Setup s;
  s.plan = phong::compile(loaded.scene, loaded.scene.output);
  for (const phong::LightPlan& l : s.plan.lights)
    if (l.type == phong::LightType::point) {
      s.light = l.position;
      break;
    }
  const std::string config = "threads=" + std::to_string(threads);
  s.device = rtcNewDevice(config.c_str());
  const auto tb = Clock::now();
  s.scene = build_scene(s.device, s.plan);
  const double build = since(tb);
  std::atomic<long> lit1{0}, lit16{0};
  const double single = trace_single(s, threads, lit1);
  const double packet = trace_packet16(s, threads, lit16);
  std::printf("{\"triangles\": %zu, \"build\": %.4f, \"single\": %.4f, \"packet16\": %.4f, \"lit_single\": %ld, "
              "\"lit_packet16\": %ld}\n",
              s.plan.of<phong::TrianglePrim>().size(), build, single, packet, lit1.load(), lit16.load());
  rtcReleaseScene(s.scene);
  rtcReleaseDevice(s.device);
  return 0;
}
