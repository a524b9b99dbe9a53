// Everything the renderer decided for one pixel (`phong explain`): each sample's position, ray,
// hit and normals, each light's L, d, N·L, V·R, f_att, shadow ray and terms, the ambient term,
// the sample's value and the pixel's. Nothing here is computed a second way: the samples come
// from sum_samples() (render.h), the pixel loop render() runs, and the terms from
// shade_recorded() (shading.h), the generic shading path with its recorder on, so the value
// is the rendered pixel bit for bit (tests/renderer/explain_test.cpp checks it against
// render() through the specialised paths). Only the occluder's identity is looked up after
// the fact (the render only asks whether there is one).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "renderer/render_plan.h"
#include "renderer/shading.h"

namespace phong {

struct LightExplanation {
  LightRecord record;  // the shading path's own record: L, d, N·L, V·R, f_att, outcome, terms
  // The nearest object on a traced shadow ray in (ε, t_max), the skipped origin primitive
  // left out; -1 when none. The render's verdict (record.outcome == shadowed) rests on
  // occluded(), which stops at the first blocker it finds; this one is the nearest.
  int occluder = -1;
  double occluder_t = 0;
  std::string name;           // the light's "name" (add_names), may be empty
  std::string occluder_name;  // the occluder's "name" (add_names), may be empty
};

struct SampleExplanation {
  int k = 0, l = 0;          // column and row in the N×N grid; the sample's index is l·N + k
  double px = 0, py = 0;     // the sample's position on the image, pixels from the top-left corner
  double fx = 0, fy = 0;     // the fractions camera_ray() took (px/W, py/H, as render() computes them)
  Ray ray;
  bool hit = false;
  int object = -1;           // index in the scene's "objects"; -1: background
  int prim = -1;             // the compiled primitive (renderer-internal index of its kind)
  int material = -1;
  double t = 0;
  Vec3 point{0, 0, 0};
  Vec3 normal_before{0, 0, 0};  // the shading normal before face-forwarding
  Vec3 normal{0, 0, 0};         // after: N, facing the viewer (N·D ≤ 0)
  Vec3 outward{0, 0, 0};        // the outward normal the shadow rule uses (geometric on meshes)
  bool flipped = false;         // face-forwarding turned the normal
  std::vector<LightExplanation> lights;  // every light, in index order (empty on background)
  Terms terms;                  // ambient, Σ diffuse, Σ specular, as shade returned them
  Color value{0, 0, 0};         // ambient + diffuse + specular as render() adds them, or the background
  std::string name, kind;       // the object's "name" and JSON "type" (add_names)
};

struct PixelExplanation {
  int x = 0, y = 0, n = 1;      // the pixel and the N of its N×N samples
  std::vector<SampleExplanation> samples;  // row-major: index l·N + k
  Color sum{0, 0, 0};           // Σ sample values in that order
  Color mean{0, 0, 0};          // sum / N², in double
  std::array<float, 3> value{}; // the colour layer's floats: the rendered pixel
};

// Requires 0 ≤ x < plan.width, 0 ≤ y < plan.height (std::out_of_range otherwise).
PixelExplanation explain_pixel(const RenderPlan& plan, int x, int y);

// Fills the objects' and lights' names and kinds from the scene the plan was compiled from.
void add_names(PixelExplanation& e, const Scene& scene);

}  // namespace phong
