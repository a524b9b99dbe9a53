// The conversion of the scene's camera, materials and lights into POV-Ray's terms
// (docs/model.md, "POV-Ray 3.7 semantics"). Shapes are converted by the kinds table
// (kinds.cpp), attenuation by the models table (attenuation.cpp).
#include "povexport/pov_model.h"

#include <algorithm>
#include <cfloat>
#include <string>

#include <glm/geometric.hpp>

#include "povexport/attenuation.h"
#include "povexport/pov_math.h"
#include "scene/camera.h"

namespace phong::pov {

PovCamera convert_camera(const Camera& camera, const Output& output, double scale) {
  const CameraFrame frame = make_camera_frame(camera, output.width, output.height);
  PovCamera c;
  c.orthographic = frame.orthographic;
  c.location = frame.origin * scale;
  c.direction = frame.D;
  c.right = frame.orthographic ? frame.R * scale : frame.R;
  c.up = frame.orthographic ? frame.U * scale : frame.U;
  return c;
}

PovFinish convert_finish(const Material& material, bool ambient, bool lit, TermSelection terms) {
  PovFinish f;
  f.ambient = ambient ? material.ka : 0;
  f.phong_size = material.n > 0 ? std::min(material.n, static_cast<double>(FLT_MAX)) : 1;
  if (!lit) return f;
  if (terms != TermSelection::specular) f.diffuse = material.kd;
  if (terms != TermSelection::diffuse) {
    if (material.n > 0) {
      f.phong = material.ks;
    } else {
      f.specular = material.ks;
      f.roughness = zero_exponent_roughness;
    }
  }
  return f;
}

PovLight convert_light(const Scene& scene, const ScenePlan& plan, int index, double range) {
  const Light& light = scene.lights[static_cast<std::size_t>(index)];
  const double s = plan.scale;
  PovLight l;
  l.origin = "lights/" + std::to_string(index);
  l.color = light.intensity / range;
  if (light.type == LightType::directional) {
    const Vec3 dir = glm::normalize(light.direction);
    const Vec3 c = center_or_origin(plan.bounds) * s;
    l.parallel = true;
    l.point_at = c;
    l.location = c - dir * plan.parallel_distance;
    l.comment = "light " + std::to_string(index) + ": directional";
    return l;
  }
  l.location = light.position * s;
  convert_attenuation(scene, plan, index, l);
  return l;
}

PovWindow convert_window(const Light& light, double scale) { return attenuation_window(light, scale).value(); }

}  // namespace phong::pov
