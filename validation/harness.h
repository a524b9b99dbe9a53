// The cross-renderer validation harness: renders a scene with phong, exports it to POV-Ray
// (passes included), runs POV-Ray, and compares the two in layers (object id, then the
// ambient term, each light, each light's diffuse and specular terms, and the whole image),
// writing both images, a difference heatmap and a report per scene.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "image/compare.h"
#include "scene/scene.h"

namespace phong {

struct ValidateOptions {
  std::filesystem::path report_dir = "validation-report";
  int threads = 0;  // phong's render threads (POV-Ray runs single-threaded: +WT1)
};

// One comparison: an image of phong's against POV-Ray's image of the same thing.
struct Comparison {
  std::string name;          // "image", "ambient", "light 0", "light 0 diffuse", …
  double tolerance = 0;      // largest allowed channel error, in LSB of 16-bit (× range)
  std::string tolerance_reason;
  ErrorStats stats;          // interior pixels only, errors in LSB
  bool passed = false;
};

struct SceneReport {
  std::filesystem::path scene;
  std::string name;
  bool passed = false;
  std::string error;         // set when the scene could not be validated at all
  int width = 0, height = 0, samples = 1;
  double range = 1;          // values compared in [0, range], one LSB = range/65535
  double export_scale = 1;
  std::int64_t pixels = 0;
  std::int64_t silhouette_pixels = 0;  // where the two renderers see different objects
  double silhouette_fraction = 0;
  std::vector<Comparison> comparisons;
  std::vector<std::string> approximations;  // from the exporter's report
  double phong_seconds = 0, povray_seconds = 0;
};

// The largest share of the image where the renderers may see different objects.
inline constexpr double kMaxSilhouetteFraction = 0.001;

// `adjust` may change the loaded scene before anything is rendered (e.g. the output size).
SceneReport validate_scene(const std::filesystem::path& scene_file, const ValidateOptions& options,
                           const std::function<void(Scene&)>& adjust = {});

// Writes report.json and report.md (with the images) for every scene, plus index.md.
Diagnostics write_reports(const std::vector<SceneReport>& reports, const ValidateOptions& options);

}  // namespace phong
