// The render plan: everything that depends only on the scene, computed once before the first
// ray (style.md "compile once, render many"): the camera frame for the output size, the
// primitives baked into world space, the BVH over the bounded ones, the lights with their
// culling radii, and the self-intersection tolerance derived from the scene's size.
#pragma once

#include <vector>

#include "renderer/bvh.h"
#include "renderer/primitives.h"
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
};

// One entry of the BVH: which array and which element.
struct PrimRef {
  PrimKind kind = PrimKind::sphere;
  int index = 0;
};

struct RenderPlan {
  int width = 0, height = 0, samples = 1;
  CameraFrame camera;
  Color ambient{1, 1, 1};
  Color background{0, 0, 0};
  std::vector<Material> materials;
  std::vector<LightPlan> lights;

  std::vector<SpherePrim> spheres;
  std::vector<EllipsoidPrim> ellipsoids;
  std::vector<BoxPrim> boxes;
  std::vector<OrientedBoxPrim> oriented_boxes;
  std::vector<TrianglePrim> triangles;
  std::vector<PlanePrim> planes;  // unbounded: tested by every ray, outside the BVH

  std::vector<PrimRef> bvh_prims;
  Bvh bvh;

  // Length of the diagonal of the box holding the bounded objects, the camera and the point
  // lights; and the tolerance below which a hit distance counts as the ray's own origin.
  double scene_size = 1;
  double epsilon = 1e-9;
};

// Relative self-intersection tolerance: epsilon = kEpsilonRelative × scene_size, so the
// renderer behaves the same at any scene scale.
inline constexpr double kEpsilonRelative = 1e-9;

RenderPlan compile(const Scene& scene, const Output& output);

}  // namespace phong
