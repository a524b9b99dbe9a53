// The camera's ray frame for a given image size: the vectors D, R, U of POV-Ray's camera model
// (docs/model.md, "Camera rays and sampling"), shared by the renderer and the exporter so that both shoot
// exactly the same rays. A pure function of the scene description.
#pragma once

#include "scene/scene.h"

namespace phong {

// For pixel coordinates (px, py) in [0, W] × [0, H] (row 0 at the top), with
// x0 = px/W − 0.5 and y0 = 0.5 − py/H:
//   perspective:  origin = position,                  direction = normalize(D + x0·R + y0·U)
//   orthographic: origin = position + x0·R + y0·U,    direction = D (unit)
// Perspective: |U| = 1, |D| = 1/(2·tan(fov/2)), |R| = W/H. Orthographic: |U| = height,
// |R| = height·W/H, |D| = 1. R points to the image's right, U up, D forward.
struct CameraFrame {
  bool orthographic = false;
  Vec3 origin{0, 0, 0};
  Vec3 D{0, 0, -1};
  Vec3 R{1, 0, 0};
  Vec3 U{0, 1, 0};
};

// Requires a valid camera (the loader rejects up ∥ view direction, look_at = position, bad fov).
CameraFrame make_camera_frame(const Camera& camera, int width, int height);

}  // namespace phong
