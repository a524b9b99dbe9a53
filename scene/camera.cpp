// Camera frame construction; see camera.h for the conventions.
#include "scene/camera.h"

#include <cmath>

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

namespace phong {

CameraFrame make_camera_frame(const Camera& camera, int width, int height) {
  const double aspect = static_cast<double>(width) / static_cast<double>(height);
  const Vec3 forward = glm::normalize(camera.look_at - camera.position);
  const Vec3 right = glm::normalize(glm::cross(forward, camera.up));
  const Vec3 up = glm::cross(right, forward);

  CameraFrame frame;
  frame.origin = camera.position;
  switch (camera.type) {
    case CameraType::perspective:
      frame.orthographic = false;
      frame.D = forward * (0.5 / std::tan(glm::radians(camera.fov) * 0.5));
      frame.R = right * aspect;
      frame.U = up;
      break;
    case CameraType::orthographic:
      frame.orthographic = true;
      frame.D = forward;
      frame.R = right * (camera.height * aspect);
      frame.U = up * camera.height;
      break;
  }
  return frame;
}

}  // namespace phong
