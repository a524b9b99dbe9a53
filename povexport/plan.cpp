// What depends only on the scene and is shared by every pass: the bounds and the rescale, the
// lights' clearances and fade epsilons, which meshes share a declaration, and the errors that
// stop an export.
#include "povexport/pov_model.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <glm/matrix.hpp>

#include "povexport/attenuation.h"
#include "povexport/kinds.h"
#include "povexport/pov_math.h"
#include "scene/camera.h"

namespace phong::pov {

Aabb scene_bounds(const Scene& scene) {
  Aabb b;
  for (const Object& object : scene.objects) b.grow(object_bounds(object));
  if (scene.output.width > 0 && scene.output.height > 0) {
    const CameraFrame frame = make_camera_frame(scene.camera, scene.output.width, scene.output.height);
    grow_finite(b, frame.origin);
    if (frame.orthographic)
      for (double x : {-0.5, 0.5})
        for (double y : {-0.5, 0.5}) grow_finite(b, frame.origin + x * frame.R + y * frame.U);
  } else {
    grow_finite(b, scene.camera.position);
  }
  for (const Light& light : scene.lights)
    if (light.type == LightType::point) grow_finite(b, light.position);
  return b;
}

double choose_scale(double extent) {
  if (!(extent > 0) || !std::isfinite(extent)) return 1;
  if (extent >= comfortable_extent_min && extent <= comfortable_extent_max) return 1;
  int k = 0;
  while (k < 1000 && std::ldexp(extent, k) < comfortable_extent_min) ++k;
  while (k > -1000 && std::ldexp(extent, k) > comfortable_extent_max) --k;
  return std::ldexp(1.0, k);
}

double inverse_square_epsilon(double clearance_pov, double extent_pov) {
  double reference = 1;
  if (clearance_pov > 0 && std::isfinite(clearance_pov)) reference = clearance_pov;
  else if (extent_pov > 0 && std::isfinite(extent_pov)) reference = extent_pov;
  int e = 0;
  std::frexp(1e-5 * reference, &e);  // 1e-5·reference in [2^(e−1), 2^e)
  return std::ldexp(1.0, std::clamp(e - 1, -30, 20));
}

namespace {

// The transform must be finite, affine (POV-Ray's matrix has no projective row) and invertible.
void check_transform(const Mat4& m, const std::string& where, const ErrorSink& error) {
  bool finite = true;
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) finite = finite && std::isfinite(m[c][r]);
  const double det = glm::determinant(glm::dmat3(m));
  if (!finite) error(where + "/transform", "transform is not finite");
  else if (!is_affine(m)) error(where + "/transform", "transform is not affine: POV-Ray's matrix has no projective row");
  else if (!(std::abs(det) > 0) || !std::isfinite(det)) error(where + "/transform", "transform is singular");
}

// Equal meshes (the same OBJ file used by several objects) share one declaration: per object,
// the first object with equal positions, normals and indices, -1 for non-meshes and meshes
// without triangles.
std::vector<int> share_meshes(const Scene& scene) {
  std::vector<int> declaration(scene.objects.size(), -1);
  std::vector<int> distinct;
  for (std::size_t k = 0; k < scene.objects.size(); ++k) {
    const Mesh* mesh = std::get_if<Mesh>(&scene.objects[k].shape);
    if (mesh == nullptr || mesh->indices.empty()) continue;
    int same = static_cast<int>(k);
    for (int d : distinct) {
      const Mesh& other = std::get<Mesh>(scene.objects[static_cast<std::size_t>(d)].shape);
      if (other.indices == mesh->indices && other.positions == mesh->positions && other.normals == mesh->normals) {
        same = d;
        break;
      }
    }
    if (same == static_cast<int>(k)) distinct.push_back(same);
    declaration[k] = same;
  }
  return declaration;
}

}  // namespace

ScenePlan plan_scene(const Scene& scene) {
  ScenePlan plan;
  const std::string src = scene.source.empty() ? std::string("scene") : scene.source.string();
  const ErrorSink error = [&](const std::string& where, const std::string& message) {
    plan.errors.push_back({src + "#/" + where, message});
  };

  plan.bounds = scene_bounds(scene);
  plan.scale = choose_scale(plan.bounds.extent());

  if (scene.output.width <= 0 || scene.output.height <= 0 || scene.output.samples <= 0)
    error("output", "expected width, height and samples > 0");
  for (std::size_t k = 0; k < scene.objects.size(); ++k) {
    const Object& object = scene.objects[k];
    const std::string where = object_origin(static_cast<int>(k));
    if (object.material < 0 || static_cast<std::size_t>(object.material) >= scene.materials.size())
      error(where + "/material", "material index " + std::to_string(object.material) + " out of range");
    check_transform(object.transform, where, error);
    check_shape(object, static_cast<int>(k), plan.scale, error);
  }

  plan.mesh_declaration = share_meshes(scene);

  // Directional lights sit this far behind the scene centre: beyond every bounded object by
  // more than POV-Ray's 1e7 ray limit plus the longest primary ray, so that POV-Ray's light
  // plane (objects behind it do not shadow) never cuts a shadow ray it could trace.
  const double needed = 2 * pov_max_distance + plan.scale * plan.bounds.half_diagonal() + 1;
  plan.parallel_distance = std::ldexp(1.0, static_cast<int>(std::ceil(std::log2(needed))));

  plan.light_clearance.assign(scene.lights.size(), inf);
  plan.fade_epsilon.assign(scene.lights.size(), 0);
  for (std::size_t i = 0; i < scene.lights.size(); ++i) {
    const Light& light = scene.lights[i];
    if (light.type != LightType::point) continue;
    double clearance = inf;
    for (const Object& object : scene.objects) clearance = std::min(clearance, distance_lower_bound(object, light.position));
    plan.light_clearance[i] = clearance;
    plan.fade_epsilon[i] = fade_epsilon(light.attenuation, plan.scale * clearance, plan.scale * plan.bounds.extent());
  }
  return plan;
}

}  // namespace phong::pov
