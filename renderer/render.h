// Renders a RenderPlan into image layers: N×N samples per pixel with equal weights, tiles
// shared out to threads with no shared mutable state, so the image is bit-identical for any
// thread count. Knows nothing of files (image/ writes them).
#pragma once

#include <array>
#include <atomic>
#include <functional>
#include <optional>
#include <vector>

#include <glm/geometric.hpp>

#include "renderer/lanes.h"
#include "renderer/large_buffer.h"
#include "renderer/render_plan.h"
#include "renderer/shade_lanes.h"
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
  // Set (by any thread) to stop the render: no tile is begun after the threads see it, and the
  // image is then incomplete, for the caller to discard.
  const std::atomic<bool>* stop = nullptr;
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

// Camera rays in lanes, L = double (one ray), Lanes2 (two, SSE2) or Lanes4 (four, in code
// compiled for AVX2; renderer/lanes.h): each lane does the scalar operations of the one-ray
// form in the same order (glm's normalize: v · (1 / sqrt(v·v)), v·v summed x, y then z; this
// project never compiles with FMA), so a lane's ray is bit for bit the ray camera_ray() makes
// alone. Sharing the square root and the divisions of several rays keeps the divider busy
// (tests/renderer/render_test.cpp compares them).
template <class L>
struct CameraRaysOf {
  L origin[3], direction[3];
  Ray at(int i) const {
    return {{lane(origin[0], i), lane(origin[1], i), lane(origin[2], i)},
            {lane(direction[0], i), lane(direction[1], i), lane(direction[2], i)}};
  }
};
template <class L>
[[gnu::always_inline]] inline CameraRaysOf<L> camera_rays(const CameraFrame& camera, L fx, L fy) {
  const L x0 = fx - 0.5, y0 = 0.5 - fy;
  CameraRaysOf<L> rays;
  L v[3];
  for (int a = 0; a < 3; ++a) {
    if (camera.orthographic) {
      rays.origin[a] = camera.origin[a] + x0 * camera.R[a] + y0 * camera.U[a];
      v[a] = L{} + camera.D[a];
    } else {
      rays.origin[a] = L{} + camera.origin[a];
      v[a] = camera.D[a] + x0 * camera.R[a] + y0 * camera.U[a];
    }
  }
  const L length2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
  const L scale = 1.0 / lanes_sqrt(length2);
  for (int a = 0; a < 3; ++a) rays.direction[a] = v[a] * scale;
  return rays;
}

// The camera ray through continuous image position (px, py) ∈ [0, W] × [0, H], given as the
// fractions px/W and py/H.
inline Ray camera_ray(const CameraFrame& camera, double fx, double fy) { return camera_rays(camera, fx, fy).at(0); }

// ---- one pixel, as render() forms it (shared with explain_pixel, renderer/explain.h) ----------

// Sample (k, l) of pixel (i, j), k the column and l the row of the N×N grid, sits at
// (i + (k+0.5)/N, j + (l+0.5)/N): written as the pixel centre of an N× larger image, which is
// how POV-Ray computes it at N·W × N·H. These are the fractions camera_ray() takes.
struct SamplePosition {
  double fx = 0, fy = 0;
};
// The numerator, exact: sample k of pixel i's centre in the N× larger image (N·i + k + 0.5).
inline double sample_coordinate(int n, int i, int k) { return static_cast<double>(n) * i + k + 0.5; }
inline SamplePosition sample_position(const RenderPlan& plan, int i, int j, int k, int l) {
  const int n = plan.samples;
  const double nw = static_cast<double>(n) * plan.width, nh = static_cast<double>(n) * plan.height;
  return {sample_coordinate(n, i, k) / nw, sample_coordinate(n, j, l) / nh};
}

struct PixelSums {
  Color color{0}, ambient{0}, diffuse{0}, specular{0};
};

// Sample (k, l)'s camera ray and its slab-test constants, which render() makes for a few rows
// of a tile at a time, before tracing any of them: the square roots and divisions of independent rays
// then overlap, where one ray's chain of them would stall its own trace.
// Made by a constructor where it is kept (emplace_back): copied from a temporary, its sign
// words, written one int at a time, were read back as one 16-byte load that the CPU could not
// forward from the stores (~11 % of sphere-plane's trace).
struct PrimaryRay {
  Ray ray;
  RayBoxTest test;
  PrimaryRay(const RenderPlan& plan, int i, int j, int k, int l) : ray(sample_ray(plan, i, j, k, l)), test(ray) {}
  // `inverse`: 1 / each component of ray.direction (RayBoxTest).
  PrimaryRay(const Ray& r, const Vec3& inverse) : ray(r), test(ray, inverse) {}

 private:
  static Ray sample_ray(const RenderPlan& plan, int i, int j, int k, int l) {
    const SamplePosition p = sample_position(plan, i, j, k, l);
    return camera_ray(plan.camera, p.fx, p.fy);
  }
};

// The fractions px/W of the samples of pixels x0 … x1−1 (sample_position's fx), sample k of
// pixel i at (i − x0)·N + k: the rows of a tile share them.
void column_fractions(const RenderPlan& plan, int x0, int x1, std::vector<double>& fx);
// Appends to `rays` the PrimaryRay of every sample of pixels x0 … x1−1 of row j, pixel by
// pixel, each pixel's in sum_samples_of's order (rows l, then columns k), `fx` their
// column_fractions: four at a time where plan.avx2, else two (camera_rays), each bit for bit
// PrimaryRay(plan, i, j, k, l). For up to 4 samples a side, as render() makes rows of rays
// ahead (std::invalid_argument beyond, or for an `fx` of other pixels).
void primary_rays_of_row(const RenderPlan& plan, int x0, int x1, int j, const std::vector<double>& fx,
                         std::vector<PrimaryRay>& rays);

// A sample's camera ray and its closest hit (closest_hit, or closest_hits two at a time), and
// where render() made them ahead, the surface at the hit and the lights' shadow answers
// (ShadeScratch::shadowed).
struct TracedSample {
  const Ray& ray;
  const Hit& hit;
  const Surface* surface = nullptr;       // null: surface_at(ray, hit)
  const std::uint8_t* shadowed = nullptr;  // null: each shadow ray traced as the shading comes to it
  const ShadedTerms* shaded = nullptr;  // where the sample was shaded ahead (shade_in_lanes, with
  std::size_t shaded_at = 0;           // `surface`): its Terms are shaded->at(shaded_at)
};

// Every sample of a pixel, rows l then columns k, summed in that order: sample_of(k, l) gives
// sample (k, l)'s TracedSample; a sample that hits has the value ambient + diffuse + specular of
// shade_fn(sample, surface) (which returns Terms), one that misses the background.
// observe(k, l, ray, hit, surface, terms, value) follows each sample, with null surface and
// terms where it missed. Without kTermSums only the colour is summed (the others stay 0).
template <bool kTermSums = true, class SampleOf, class ShadeFn, class Observe>
inline PixelSums sum_samples_of(const RenderPlan& plan, SampleOf&& sample_of, ShadeFn&& shade_fn, Observe&& observe) {
  const int n = plan.samples;
  // Summed in locals, returned at the end: a zero-initialised PixelSums on the stack was
  // cleared with `rep stos` (~8 % of sphere-plane's trace) and summed through memory.
  Color color{0}, ambient{0}, diffuse{0}, specular{0};
  for (int l = 0; l < n; ++l) {
    for (int k = 0; k < n; ++k) {
      const TracedSample sample = sample_of(k, l);
      const Ray& ray = sample.ray;
      const Hit& hit = sample.hit;
      if (!hit.found()) {
        color += plan.background;
        observe(k, l, ray, hit, static_cast<const Surface*>(nullptr), static_cast<const Terms*>(nullptr),
                plan.background);
        continue;
      }
      const auto shade_at = [&](const Surface& surface) {
        const Terms t = sample.shaded != nullptr ? sample.shaded->at(sample.shaded_at) : shade_fn(sample, surface);
        const Color value = t.ambient + t.diffuse + t.specular;
        color += value;
        if constexpr (kTermSums) {
          ambient += t.ambient;
          diffuse += t.diffuse;
          specular += t.specular;
        }
        observe(k, l, ray, hit, &surface, &t, value);
      };
      if (sample.surface != nullptr)
        shade_at(*sample.surface);
      else
        shade_at(surface_at(plan, ray, hit));
    }
  }
  return {color, ambient, diffuse, specular};
}

// sample_of for sum_samples_of that makes each sample's ray and traces it alone when asked.
class SampleTracer {
 public:
  SampleTracer(const RenderPlan& plan, int i, int j) : plan_(plan), i_(i), j_(j) {}
  TracedSample operator()(int k, int l) {
    primary_.emplace(plan_, i_, j_, k, l);
    hit_ = closest_hit(plan_, primary_->ray, primary_->test, plan_.epsilon);
    return {primary_->ray, hit_};
  }

 private:
  const RenderPlan& plan_;
  int i_, j_;
  std::optional<PrimaryRay> primary_;
  Hit hit_;
};

// sum_samples_of over pixel (i, j)'s samples, each ray made and traced alone.
template <class ShadeFn, class Observe>
inline PixelSums sum_samples(const RenderPlan& plan, int i, int j, ShadeFn&& shade_fn, Observe&& observe) {
  return sum_samples_of(plan, SampleTracer(plan, i, j), shade_fn, observe);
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
