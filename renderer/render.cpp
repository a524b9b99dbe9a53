// The pixel loop: tiles, threads, the N×N sample grid and the layer buffers.
#include "renderer/render.h"

#include <algorithm>
#include <atomic>
#include <functional>

#include <glm/geometric.hpp>

#include "renderer/shading.h"
#include "renderer/worker_pool.h"

namespace phong {

namespace {

constexpr int kTileSize = 16;

struct PixelResult {
  Color color{0}, ambient{0}, diffuse{0}, specular{0};
};

void store(FloatBuffer& buffer, std::size_t pixel, const Vec3& v) {
  buffer[pixel * 3 + 0] = static_cast<float>(v.x);
  buffer[pixel * 3 + 1] = static_cast<float>(v.y);
  buffer[pixel * 3 + 2] = static_cast<float>(v.z);
}

class Renderer {
 public:
  Renderer(const RenderPlan& plan, const RenderSettings& settings, ImageLayers& out)
      : plan_(plan), settings_(settings), out_(out), shade_(shade_function(plan)) {}

  void render_tile(int tile) {
    const int tiles_x = (plan_.width + kTileSize - 1) / kTileSize;
    const int x0 = (tile % tiles_x) * kTileSize, y0 = (tile / tiles_x) * kTileSize;
    const int x1 = std::min(x0 + kTileSize, plan_.width), y1 = std::min(y0 + kTileSize, plan_.height);
    for (int j = y0; j < y1; ++j)
      for (int i = x0; i < x1; ++i) render_pixel(i, j);
  }

 private:
  void render_pixel(int i, int j) {
    const int n = plan_.samples;
    const double nw = static_cast<double>(n) * plan_.width, nh = static_cast<double>(n) * plan_.height;
    PixelResult sum;
    // Sample (k, l) of pixel (i, j) sits at (i + (k+0.5)/N, j + (l+0.5)/N): written as the
    // pixel centre of an N× larger image, which is how POV-Ray computes it at N·W × N·H.
    for (int l = 0; l < n; ++l) {
      for (int k = 0; k < n; ++k) {
        const Ray ray = camera_ray(plan_.camera, (static_cast<double>(n) * i + k + 0.5) / nw,
                                   (static_cast<double>(n) * j + l + 0.5) / nh);
        const Hit hit = closest_hit(plan_, ray, plan_.epsilon);
        if (!hit.found()) {
          sum.color += plan_.background;
          continue;
        }
        const Terms t = shade_(plan_, ray, hit, surface_at(plan_, ray, hit));
        sum.color += t.ambient + t.diffuse + t.specular;
        sum.ambient += t.ambient;
        sum.diffuse += t.diffuse;
        sum.specular += t.specular;
      }
    }
    const double w = 1.0 / (static_cast<double>(n) * n);
    const auto pixel = static_cast<std::size_t>(j) * static_cast<std::size_t>(plan_.width) + static_cast<std::size_t>(i);
    store(out_.color, pixel, sum.color * w);
    if (!settings_.layers) return;
    store(out_.ambient, pixel, sum.ambient * w);
    store(out_.diffuse, pixel, sum.diffuse * w);
    store(out_.specular, pixel, sum.specular * w);
    const Ray centre = camera_ray(plan_.camera, (i + 0.5) / plan_.width, (j + 0.5) / plan_.height);
    const Hit hit = closest_hit(plan_, centre, plan_.epsilon);
    if (hit.found()) {
      const Surface s = surface_at(plan_, centre, hit);
      store(out_.normal, pixel, s.normal);
      out_.depth[pixel] = static_cast<float>(hit.t);
      out_.id[pixel] = static_cast<float>(s.object);
    } else {
      out_.id[pixel] = -1.0f;
    }
  }

  const RenderPlan& plan_;
  const RenderSettings& settings_;
  ImageLayers& out_;
  const ShadeFunction shade_;  // chosen once per render for the scene's features
};

}  // namespace

Ray camera_ray(const CameraFrame& camera, double fx, double fy) {
  const double x0 = fx - 0.5, y0 = 0.5 - fy;
  Ray ray;
  if (camera.orthographic) {
    ray.origin = camera.origin + x0 * camera.R + y0 * camera.U;
    ray.direction = glm::normalize(camera.D);
  } else {
    ray.origin = camera.origin;
    ray.direction = glm::normalize(camera.D + x0 * camera.R + y0 * camera.U);
  }
  return ray;
}

ImageLayers render(const RenderPlan& plan, const RenderSettings& settings) {
  ImageLayers out;
  out.width = plan.width;
  out.height = plan.height;
  const auto pixels = static_cast<std::size_t>(plan.width) * static_cast<std::size_t>(plan.height);
  out.color.assign(pixels * 3, 0.0f);
  if (settings.layers) {
    out.ambient.assign(pixels * 3, 0.0f);
    out.diffuse.assign(pixels * 3, 0.0f);
    out.specular.assign(pixels * 3, 0.0f);
    out.normal.assign(pixels * 3, 0.0f);
    out.depth.assign(pixels, 0.0f);
    out.id.assign(pixels, -1.0f);
  }
  const int tiles = ((plan.width + kTileSize - 1) / kTileSize) * ((plan.height + kTileSize - 1) / kTileSize);
  Renderer renderer(plan, settings, out);
  std::atomic<int> next{0};
  const std::function<void()> work = [&] {
    for (int tile = next++; tile < tiles; tile = next++) renderer.render_tile(tile);
  };
  if (settings.pool != nullptr) {
    settings.pool->run(work);
  } else {
    // No more threads than tiles (a tiny image at --threads 1024).
    WorkerPool(settings.threads > 0 ? std::min(settings.threads, std::max(tiles, 1)) : 0).run(work);
  }
  return out;
}

}  // namespace phong
