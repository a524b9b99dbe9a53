// Renders a RenderPlan into image layers: N×N samples per pixel with equal weights, tiles
// shared out to threads with no shared mutable state, so the image is bit-identical for any
// thread count. Knows nothing of files (image/ writes them).
#pragma once

#include <vector>

#include "renderer/large_buffer.h"
#include "renderer/render_plan.h"

namespace phong {

class WorkerPool;

struct RenderSettings {
  int threads = 0;      // 0: one per hardware thread; ignored when `pool` is given
  bool layers = false;  // also fill the per-term and auxiliary layers
  WorkerPool* pool = nullptr;  // threads made by the caller (worker_pool.h), else made here
};

// All float, row 0 at the top, channels interleaved. `color` is always filled; the others
// only with RenderSettings::layers. color = ambient + diffuse + specular where a sample hits,
// the background where it misses. normal, depth and id come from the ray through the pixel
// centre: normal is the face-forwarded unit normal (0 for background), depth the distance
// along the ray (0 for background), id the index in the scene's "objects" (−1 for background).
struct ImageLayers {
  int width = 0, height = 0;
  FloatBuffer color;     // RGB
  FloatBuffer ambient;   // RGB
  FloatBuffer diffuse;   // RGB
  FloatBuffer specular;  // RGB
  FloatBuffer normal;    // XYZ
  FloatBuffer depth;     // 1 channel
  FloatBuffer id;        // 1 channel

  bool has_layers() const { return !ambient.empty(); }
};

ImageLayers render(const RenderPlan& plan, const RenderSettings& settings);

// The camera ray through continuous image position (px, py) ∈ [0, W] × [0, H], given as the
// fractions px/W and py/H.
Ray camera_ray(const CameraFrame& camera, double fx, double fy);

}  // namespace phong
