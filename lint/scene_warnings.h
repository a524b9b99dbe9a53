// Warnings for likely mistakes in a scene that loads and renders: things the format allows
// but that hardly anyone means (scenes/README.md, "Warnings", lists them with their exact
// conditions). The command line prints one line per warning on stderr and still exits 0;
// --no-warnings silences them. Every condition is conservative: it warns only where the
// mistake's consequence (no pixel changes, the camera sees only an inside, …) is certain up to
// the documented tolerances, never on a guess.
#pragma once

#include <string>
#include <vector>

#include "scene/scene.h"

namespace phong {

struct SceneWarning {
  std::string code;      // one of the kWarning* codes below
  std::string location;  // "scene.json#/camera/fov", "scene.json#/objects/3", "scene.json#/lights/1"
  std::string message;

  std::string format() const { return location + ": warning: " + message; }
};

// The codes, in the order scene_warnings() reports them.
inline constexpr const char* kWarningFovInDegrees = "fov_in_degrees";
inline constexpr const char* kWarningCameraInside = "camera_inside_object";
inline constexpr const char* kWarningLightInside = "light_inside_object";
inline constexpr const char* kWarningLightAddsNothing = "light_adds_nothing";
inline constexpr const char* kWarningObjectUnseen = "object_affects_no_pixel";
inline constexpr const char* kWarningMeshScale = "mesh_scale";

// The scene's warnings when rendered at `output`'s size (the view's aspect ratio decides what
// the camera sees), in the order above, each kind in document order.
std::vector<SceneWarning> scene_warnings(const Scene& scene, const Output& output);

// The thresholds the conditions use (documented in scenes/README.md).
inline constexpr double kMinFovDegrees = 1;
inline constexpr double kMeshScaleRatio = 100;  // a mesh ≥ 100× or ≤ 1/100 of its reference size

}  // namespace phong
