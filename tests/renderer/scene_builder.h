// Scene builders for the renderer tests: the shared ones, plus a one-ray camera and a render
// of every layer.
#pragma once

#include "renderer/render.h"
#include "renderer/shading.h"
#include "../support/scene_builder.h"
#include "scene/scene.h"

namespace phong::test {

// A 1×1 orthographic camera at `position` looking along `dir`: its one ray starts at
// `position` exactly and travels along normalize(dir).
inline void one_ray_camera(Scene& s, Vec3 position, Vec3 dir, Vec3 up = Vec3(0, 1, 0)) {
  s.camera.type = CameraType::orthographic;
  s.camera.position = position;
  s.camera.look_at = position + dir;
  s.camera.up = up;
  s.camera.height = 1;
  s.output.width = 1;
  s.output.height = 1;
  s.output.samples = 1;
}

inline ImageLayers render_layers(const Scene& s, int threads = 1) {
  return render(compile(s, s.output), {.threads = threads, .layers = true});
}

}  // namespace phong::test
