// Renders a RenderPlan into image layers: N×N samples per pixel with equal weights, tiles
// shared out to threads with no shared mutable state, so the image is bit-identical for any
// thread count. Knows nothing of files (image/ writes them).
#pragma once

#include <array>
#include <functional>
#include <optional>
#include <vector>

#include <glm/geometric.hpp>

#include "renderer/large_buffer.h"
#include "renderer/render_plan.h"
#include "renderer/shading.h"
#include "renderer/trace.h"

namespace phong {

class WorkerPool;

// A rectangle of pixels: columns x0 ≤ x < x1, rows y0 ≤ y < y1 (half-open, as OpenImageIO's ROI).
struct PixelWindow {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;

  int width() const { return x1 - x0; }
  int height() const { return y1 - y0; }
  // A non-empty window inside an image of width × height pixels.
  bool fits(int image_width, int image_height) const {
    return x0 >= 0 && y0 >= 0 && x1 <= image_width && y1 <= image_height && width() > 0 && height() > 0;
  }
  bool operator==(const PixelWindow&) const = default;
};

struct RenderSettings {
  int threads = 0;      // 0: one per hardware thread; ignored when `pool` is given
  bool layers = false;  // also fill the per-term and auxiliary layers
  WorkerPool* pool = nullptr;  // threads made by the caller (worker_pool.h), else made here
  // Only these pixels of the plan's image (--crop); each has the value it has in the whole
  // render, bit for bit, as no pixel depends on another. Must lie inside the image.
  std::optional<PixelWindow> crop = {};
  // Called after each finished tile by the thread that rendered it (so from several threads at
  // once), with the tiles finished so far and the total: for progress reports. Must be cheap.
  std::function<void(int done, int total)> tile_done = {};
};

// All float, row 0 at the top, channels interleaved. `color` is always filled; the others
// only with RenderSettings::layers. color = ambient + diffuse + specular where a sample hits,
// the background where it misses. normal, depth and id come from the ray through the pixel
// centre: normal is the face-forwarded unit normal (0 for background), depth the distance
// along the ray (0 for background), id the index in the scene's "objects" (−1 for background).
struct ImageLayers {
  int width = 0, height = 0;
  // Where these pixels sit (the data window): columns x … x+width−1 and rows y … y+height−1 of
  // an image of full_width × full_height (the display window). A whole image: x = y = 0 and
  // full_width, full_height 0 or its own size; a --crop: the window and the whole image's size.
  int x = 0, y = 0, full_width = 0, full_height = 0;
  FloatBuffer color;     // RGB
  FloatBuffer ambient;   // RGB
  FloatBuffer diffuse;   // RGB
  FloatBuffer specular;  // RGB
  FloatBuffer normal;    // XYZ
  FloatBuffer depth;     // 1 channel
  FloatBuffer id;        // 1 channel

  bool has_layers() const { return !ambient.empty(); }
  int display_width() const { return full_width > 0 ? full_width : width; }
  int display_height() const { return full_height > 0 ? full_height : height; }
};

// Throws std::invalid_argument if settings.crop is empty or not inside the image. `recycled`
// is an earlier image whose buffers are reused where they are big enough (a batch passes the
// image it has written): fresh memory costs a page fault per 2 MiB, which the kernel zeroes,
// ~50 ms for a 1080p colour layer on this project's VM, single-threaded before the first ray.
// The result does not depend on it.
ImageLayers render(const RenderPlan& plan, const RenderSettings& settings, ImageLayers recycled = {});

// The camera ray through continuous image position (px, py) ∈ [0, W] × [0, H], given as the
// fractions px/W and py/H.
inline Ray camera_ray(const CameraFrame& camera, double fx, double fy) {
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

// ---- one pixel, as render() forms it (shared with explain_pixel, renderer/explain.h) ----------

// Sample (k, l) of pixel (i, j), k the column and l the row of the N×N grid, sits at
// (i + (k+0.5)/N, j + (l+0.5)/N): written as the pixel centre of an N× larger image, which is
// how POV-Ray computes it at N·W × N·H. These are the fractions camera_ray() takes.
struct SamplePosition {
  double fx = 0, fy = 0;
};
inline SamplePosition sample_position(const RenderPlan& plan, int i, int j, int k, int l) {
  const int n = plan.samples;
  const double nw = static_cast<double>(n) * plan.width, nh = static_cast<double>(n) * plan.height;
  return {(static_cast<double>(n) * i + k + 0.5) / nw, (static_cast<double>(n) * j + l + 0.5) / nh};
}

struct PixelSums {
  Color color{0}, ambient{0}, diffuse{0}, specular{0};
};

// Sample (k, l)'s camera ray and its slab-test constants, which render() makes for a tile row
// at a time, before tracing any of them: the square roots and divisions of independent rays
// then overlap, where one ray's chain of them would stall its own trace.
struct PrimaryRay {
  Ray ray;
  RayBoxTest test;
};
inline PrimaryRay primary_ray(const RenderPlan& plan, int i, int j, int k, int l) {
  const SamplePosition p = sample_position(plan, i, j, k, l);
  const Ray ray = camera_ray(plan.camera, p.fx, p.fy);
  return {ray, RayBoxTest(ray)};
}

// Every sample of a pixel, rows l then columns k, summed in that order: ray_of(k, l) gives
// sample (k, l)'s PrimaryRay; a sample that hits has the value ambient + diffuse + specular of
// shade_fn(ray, hit, surface) (which returns Terms), one that misses the background.
// observe(k, l, ray, hit, surface, terms, value) follows each sample, with null surface and
// terms where it missed.
template <class RayOf, class ShadeFn, class Observe>
inline PixelSums sum_samples_of(const RenderPlan& plan, RayOf&& ray_of, ShadeFn&& shade_fn, Observe&& observe) {
  const int n = plan.samples;
  PixelSums sum;
  for (int l = 0; l < n; ++l) {
    for (int k = 0; k < n; ++k) {
      const PrimaryRay& primary = ray_of(k, l);
      const Ray& ray = primary.ray;
      const Hit hit = closest_hit(plan, ray, primary.test, plan.epsilon);
      if (!hit.found()) {
        sum.color += plan.background;
        observe(k, l, ray, hit, static_cast<const Surface*>(nullptr), static_cast<const Terms*>(nullptr),
                plan.background);
        continue;
      }
      const Surface surface = surface_at(plan, ray, hit);
      const Terms t = shade_fn(ray, hit, surface);
      const Color value = t.ambient + t.diffuse + t.specular;
      sum.color += value;
      sum.ambient += t.ambient;
      sum.diffuse += t.diffuse;
      sum.specular += t.specular;
      observe(k, l, ray, hit, &surface, &t, value);
    }
  }
  return sum;
}

// sum_samples_of over pixel (i, j)'s samples, each ray made as it is traced.
template <class ShadeFn, class Observe>
inline PixelSums sum_samples(const RenderPlan& plan, int i, int j, ShadeFn&& shade_fn, Observe&& observe) {
  return sum_samples_of(
      plan, [&](int k, int l) { return primary_ray(plan, i, j, k, l); }, shade_fn, observe);
}

// The mean of N×N sample sums with equal weights, as render() forms it.
inline Color pixel_mean(const RenderPlan& plan, const Color& sum) {
  const int n = plan.samples;
  const double w = 1.0 / (static_cast<double>(n) * n);
  return sum * w;
}

// A double RGB (or XYZ) as render() stores it in a float layer.
inline std::array<float, 3> as_stored(const Vec3& v) {
  return {static_cast<float>(v.x), static_cast<float>(v.y), static_cast<float>(v.z)};
}

}  // namespace phong
