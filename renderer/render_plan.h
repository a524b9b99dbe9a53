// The render plan: everything that depends only on the scene, computed once before the first
// ray ("compile once, render many", docs/model.md): the camera frame for the output size, the
// primitives baked into world space, the BVH over the bounded ones, the lights with their
// culling radii, and the self-intersection tolerance derived from the scene's size.
#pragma once

#include <optional>
#include <vector>

#include "renderer/bvh.h"
#include "renderer/kinds.h"
#include "renderer/light_buffer.h"
#include "scene/camera.h"
#include "scene/scene.h"

namespace phong {

struct LightPlan {
  LightType type = LightType::point;
  Vec3 position{0, 0, 0};
  Vec3 to_light{0, 1, 0};     // directional lights: −direction (unit)
  Color intensity{1, 1, 1};
  Attenuation attenuation;
  bool shadows = true;
  // Shadow-casting lights (CompileOptions::light_buffers): the BVH's subtrees by direction from
  // the light, or by line along a directional one, which its shadow rays walk instead of the
  // whole tree (light_buffer.h).
  LightBuffer cells;
};

// What the scene uses, decided once at compile time so the shading loop can be specialised
// (shade_function in shading.h): a false flag means the term can never be non-zero or the
// branch never taken, so dropping its code cannot change a single bit of the image.
struct SceneFeatures {
  bool specular = true;     // some material has ks > 0
  bool attenuation = true;  // some point light has an attenuation model other than none
  bool shadows = true;      // some light casts shadows
};

// Switches for the compile-time skips, all on by default. Turning one off gives the generic
// path, which the identity tests (tests/renderer/specialisation_test.cpp) and the benchmarks
// compare against.
struct CompileOptions {
  bool specialise = true;   // choose the shading path for the scene's features
  bool cull_lights = true;  // find windowed point lights in range through a light BVH
  bool occluder_hints = true;  // shadow rays try their light's last occluder first (trace.h)
  bool one_kind_items = true;  // BVH items all of one kind: slots index its array (RenderPlan::bvh_kind)
  bool ray_pairs = true;  // camera rays traced two at a time where their signs agree (trace.h closest_hits)
  bool ray_packets = true;  // and kPacketRays at a time (trace.h closest_hits_of_packet)
  bool light_buffers = true;  // shadow rays walk only the subtrees in their light's cell (light_buffer.h)
  // a few rows of a tile's shadow rays traced ahead, a light at a time, kPacketRays at a time
  // (trace.h occluded_rays), where every BVH item is a triangle and the lights are not culled
  bool shadow_packets = true;
  // the packet walks and the camera rays compiled for AVX2 (renderer/simd.h), where the CPU
  // has it, else for SSE2: the same bits
  bool avx2 = true;
  // and then the packets' leaves test their triangles four rays at a time in lanes
  // (renderer/lanes.h), where every BVH item is a triangle
  bool triangle_lanes = true;
  // each row of a tile's samples (up to 4 a side) shaded four at a time in lanes
  // (renderer/shade_lanes.h), with avx2
  bool shade_lanes = true;
  WorkerPool* pool = nullptr;  // threads for the BVH build (build_bvh); none: the caller's alone
};

// One entry of the BVH: which array and which element.
struct PrimRef {
  PrimKind kind{};
  int index = 0;
};

struct RenderPlan {
  int width = 0, height = 0, samples = 1;
  CameraFrame camera;
  Color ambient{1, 1, 1};
  Color background{0, 0, 0};
  std::vector<Material> materials;
  std::vector<LightPlan> lights;

  // One store per kind of renderer/kinds.h: store<P>().prims is the array of kind P (PrimRef
  // and Hit index it), in BVH leaf order for the bounded kinds; the triangles' store also holds
  // the vertex arrays and the triangles' owners (renderer/kinds/triangle.h). Unbounded kinds
  // (planes) are outside the BVH and tested by every ray, in object order.
  KindStores stores;
  template <class P>
  KindStore<P>& store() { return std::get<KindStore<P>>(stores); }
  template <class P>
  const KindStore<P>& store() const { return std::get<KindStore<P>>(stores); }
  template <class P>
  const std::vector<P>& of() const { return store<P>().prims; }

  // The BVH's items, in its leaf order: slot k of the tree is bvh_prims[k] (bvh.items is empty),
  // or, where every item is of one kind (bvh_kind), that kind's primitive k, and bvh_prims is
  // empty: a mesh's traversal then intersects triangles without a per-item lookup and dispatch.
  std::vector<PrimRef> bvh_prims;
  std::optional<PrimKind> bvh_kind;
  Bvh bvh;

  SceneFeatures features;
  // Light culling (options.cull_lights and at least one windowed point light): the lights a
  // point may receive are always_lit ∪ {windowed lights whose padded bounding box holds it},
  // visited in ascending index order so the sum is formed exactly as over every light.
  bool cull_lights = false;
  bool occluder_hints = false;  // CompileOptions::occluder_hints
  bool ray_pairs = false;       // CompileOptions::ray_pairs
  bool ray_packets = false;     // CompileOptions::ray_packets
  // CompileOptions::shadow_packets, where every BVH item is a triangle, some light casts
  // shadows and none is culled
  bool shadow_packets = false;
  bool avx2 = false;            // CompileOptions::avx2, where the CPU has AVX2
  // CompileOptions::triangle_lanes, where they run: with avx2 (SSE2 lanes were slower), every
  // BVH item a triangle and some rays in packets
  bool triangle_lanes = false;
  bool shade_lanes = false;  // CompileOptions::shade_lanes, with avx2
  std::vector<int> always_lit;   // ascending: the lights that are not windowed point lights
  std::vector<int> culled_lights;  // light index per item of light_bvh
  Bvh light_bvh;                 // over the boxes of the windowed lights' spheres of influence

  // Length of the diagonal of the box holding the bounded objects, the camera and the point
  // lights; and the tolerance below which a hit distance counts as the ray's own origin.
  double scene_size = 1;
  double epsilon = 1e-9;
};

// Relative self-intersection tolerance: epsilon = kEpsilonRelative × scene_size, so the
// renderer behaves the same at any scene scale.
inline constexpr double kEpsilonRelative = 1e-9;

// Throws std::length_error for a scene beyond the 32-bit indices of the triangle corners and
// the BVH (2^30 or more bounded objects and triangles, or triangle vertices), std::bad_alloc
// when memory runs out.
RenderPlan compile(const Scene& scene, const Output& output, const CompileOptions& options = {});
// The same plan from a scene that is not needed afterwards: its objects are released as soon as
// they are compiled, before the BVH is built, so a big mesh's scene arrays (positions, normals,
// faces: ~50 MB at 1.3 M triangles) are not resident beside the BVH build and the trace. The
// rest of the scene (camera, lights, materials, output) is left as it was.
RenderPlan compile(Scene&& scene, const Output& output, const CompileOptions& options = {});

// What --stats reports of a plan, so callers need not reach into the BVH.
struct PlanStats {
  std::size_t triangles = 0;
  std::size_t bvh_nodes = 0;
  std::size_t bvh_bytes = 0;      // nodes and item references (bvh_prims; the tree keeps no item array)
  std::size_t lights = 0;
  std::size_t culled_lights = 0;  // windowed lights in the light BVH
  std::size_t light_buffers = 0;  // lights with a light buffer (LightPlan::cells)
  std::size_t light_buffer_bytes = 0;
  SceneFeatures features;
  // The paths taken (CompileOptions): camera rays in packets, shadow rays traced ahead in
  // packets, the packet walks and camera rays compiled for AVX2, the packets' leaves' triangles
  // in lanes (only where every BVH item is a triangle), and the shading in lanes.
  bool ray_packets = false, shadow_packets = false, avx2 = false, triangle_lanes = false, shade_lanes = false;
};
PlanStats stats_of(const RenderPlan& plan);

// The triangle's vertex 0 and edges, computed from its corners as compile() computes them.
inline TriangleGeom geometry_of(const RenderPlan& plan, const TrianglePrim& t) {
  return geometry_of(plan.store<TrianglePrim>(), t);
}

}  // namespace phong
