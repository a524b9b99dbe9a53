// The cross-renderer validation harness: renders a scene with phong, exports it to POV-Ray
// (passes included), runs POV-Ray, and compares the two in layers (object id, then the
// ambient term, each light, each light's diffuse and specular terms, and the whole image),
// writing both images, a difference heatmap and a report per scene.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "image/compare.h"
#include "scene/scene.h"

namespace phong {

struct ValidateOptions {
  std::filesystem::path report_dir = "validation-report";
  int threads = 0;  // phong's render threads (POV-Ray runs single-threaded: +WT1)
  int povray_jobs = 0;  // POV-Ray processes at once for one scene's passes (0: 4 per hardware thread)
  // Called after each POV-Ray pass of a scene finishes (from the harness's threads, one call
  // at a time per scene): the scene's name, passes done, passes in all.
  std::function<void(const std::string& scene, int done, int total)> progress = {};
};

// Why a pixel is left out of the interior comparison. Each class is a documented tolerance of
// POV-Ray's that phong's own render shows the pixel depends on (sample by sample, see
// validation/pixel_classes.h); every other pixel must be within the format's tolerance.
enum class PixelClass : std::uint8_t {
  interior = 0,     // compared
  silhouette,       // the renderers see different objects in some sample
  shadow_band,      // a shadow decision rests on an occluder within POV-Ray's 1e-3 band (point or light end)
  terminator,       // some sample has 0 < N·L below POV-Ray's 1e-10 light skip (or its float32 error)
  grazing,          // a primary or shadow ray meets a surface within POV-Ray's grazing tolerances
  near_camera,      // a primary hit closer than POV-Ray's 1e-4 or farther than its 1e7
};
inline constexpr int kPixelClassCount = 6;
const char* to_string(PixelClass c);   // "interior", "silhouette", "shadow_band", …
const char* describe(PixelClass c);    // one sentence for reports

// How many pixels fell into one class, against its limit.
struct ClassCount {
  PixelClass pixel_class = PixelClass::silhouette;
  std::int64_t pixels = 0;
  double fraction = 0;       // of the image
  double limit = 0.001;      // largest fraction allowed
  bool passed = true;
};

// One pixel a failing comparison names: its class ("unexplained": interior and out of
// tolerance), the layer, the light, both values and the objects its samples see.
struct PixelFinding {
  std::string comparison;    // "light 0 diffuse", …
  std::string pixel_class;   // "unexplained", or a class whose count is over its limit
  int x = -1, y = -1;        // pixel, origin at the top-left corner, x right, y down
  int channel = -1;          // 0 R, 1 G, 2 B
  double error_lsb = 0;
  double phong = 0, povray = 0;   // the channel's values, in scene units (× range)
  int light = -1;                 // the comparison's light, -1 for ambient and the image
  std::vector<std::string> objects;  // names (or "objects/K sphere") seen by the pixel's samples
};

// One comparison: an image of phong's against POV-Ray's image of the same thing.
struct Comparison {
  std::string name;          // "image", "ambient", "light 0", "light 0 diffuse", …
  int light = -1;            // the light it is about, -1 for ambient and the image
  double tolerance = 0;      // largest allowed channel error, in LSB of 16-bit (× range)
  std::string tolerance_reason;
  ErrorStats stats;          // interior pixels only, errors in LSB
  bool passed = false;
};

enum class ValidationStatus { passed, failed, error };
const char* to_string(ValidationStatus s);  // "PASS", "FAIL", "ERROR"

struct SceneReport {
  std::filesystem::path scene;
  // What `phong explain SCENE X Y` needs to see the pixels compared: the --width, --height
  // and --samples that replaced the scene file's (explain_options), or "".
  std::string explain_options;
  std::string name;
  ValidationStatus status = ValidationStatus::error;
  bool passed = false;       // status == passed
  std::string error;         // set when the scene could not be validated at all (status error)
  int width = 0, height = 0, samples = 1;
  double range = 1;          // values compared in [0, range], one LSB = range/65535
  double export_scale = 1;
  std::int64_t pixels = 0;
  std::int64_t silhouette_pixels = 0;  // where the two renderers see different objects
  double silhouette_fraction = 0;
  std::vector<ClassCount> classes;     // every class but interior, silhouette included
  std::vector<std::uint8_t> pixel_class;  // per pixel (row 0 at the top), a PixelClass value
  std::vector<Comparison> comparisons;
  std::vector<PixelFinding> findings;  // the failing pixels named (worst first, capped)
  std::vector<std::string> approximations;  // from the exporter's report
  // Names from the scene ("" where it gives none), for reports.
  std::vector<std::string> object_names, material_names, light_names;
  std::vector<std::string> object_kinds;  // "sphere", "mesh", … per object
  std::vector<std::string> files;      // files written into the scene's report folder
  double phong_seconds = 0, povray_seconds = 0;
  int povray_runs = 0;
};

// The heatmap's full scale: black at 0, the colour map's end (yellow) at this many LSB and more.
inline constexpr double kHeatmapFullScaleLsb = 4;

// The heatmap's colour of each excluded class (entry k − 1 for PixelClass k).
std::span<const HeatmapClass> heatmap_classes();

// The largest share of the image where the renderers may see different objects.
inline constexpr double kMaxSilhouetteFraction = 0.001;

// How reports name object k: its "name", or "objects/k (kind)" when it has none.
std::string object_label(const Scene& scene, std::size_t k);

// " --width W --height H --samples N", each only where `used` differs from the scene file's own
// output, so that a printed `phong explain` command shows the pixel the comparison saw.
std::string explain_options(const Output& own, const Output& used);

// The name of a scene's report, and of its folder inside the report folder: the scene file's
// name without its extension (a.json → a), so a.json of two folders share one.
std::string report_name(const std::filesystem::path& scene_file);

// Why no report could be written into the folder `dir`, asked before the work whose results it
// holds, or nothing. The folder need not exist (writing the report makes it, and any missing
// folders above it), but then the nearest folder above it that exists must be one this process
// may make folders in; if it exists, it must be a folder this process may make files in.
Diagnostics report_folder_problem(const std::filesystem::path& dir);

// Why `phong validate` could not keep the reports of `scenes` apart in options.report_dir, asked
// before any scene is validated, or nothing: the report folder's problem, a scene's own folder
// in it that cannot be written, a scene given twice, or two scenes of one report_name (a.json of
// two folders), whose reports would overwrite each other. Every problem, in the scenes' order.
Diagnostics validate_report_problem(const std::vector<std::filesystem::path>& scenes, const ValidateOptions& options);

// `adjust` may change the loaded scene before anything is rendered (e.g. the output size).
SceneReport validate_scene(const std::filesystem::path& scene_file, const ValidateOptions& options,
                           const std::function<void(Scene&)>& adjust = {});

// One scene's report as its report.json holds it (JSON text).
std::string scene_report_json(const SceneReport& report);

// Writes report.json and report.md (with the images) for every scene, plus index.md.
Diagnostics write_reports(const std::vector<SceneReport>& reports, const ValidateOptions& options);

}  // namespace phong
