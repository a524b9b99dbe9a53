// `phong compare`: another renderer's image of a scene against phong's reference. phong renders
// the scene at the image's size; the image is decoded to linear (the exact sRGB curve where it
// is sRGB-encoded) and both are compared in the image's own format, in its LSB: phong's
// reference is encoded and quantised exactly as a correct renderer writing that file would.
// Edge pixels (phong's samples in the pixel or in one of its 8 neighbours see different
// objects) are counted and left out, since every renderer antialiases edges its own way;
// interior pixels are held to the thresholds. Exit status as OpenImageIO's idiff defines it.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "image/compare.h"
#include "scene/diagnostics.h"
#include "scene/scene.h"
#include "validation/diagnose.h"

namespace phong {

enum class ImageEncoding { automatic, linear, srgb };
const char* to_string(ImageEncoding e);  // "auto", "linear", "srgb"

struct CompareOptions {
  ImageEncoding encoding = ImageEncoding::automatic;  // automatic: from the format (8-bit: sRGB, else linear)
  std::optional<double> fail_lsb, warn_lsb;  // in LSB of the image's format; default: its error floor
  double fail_percent = 0;   // fail only if more than this % of interior pixels exceed fail_lsb
  std::optional<int> samples;  // overrides the scene's output.samples
  int threads = 0;             // phong's render threads (0: all)
  std::filesystem::path report_dir;  // empty: no report files
  bool diagnose = true;        // run diagnose() when the image warns or fails
  std::function<void(int done, int total)> tile_done = {};  // the reference render's progress (RenderSettings)
  std::function<void(int done, int total)> diagnosis_step_done = {};  // the diagnosis' progress (diagnose())
};

// idiff's exit status.
enum class CompareStatus { pass = 0, warning = 1, failure = 2, sizes_differ = 3, unreadable = 4 };
const char* to_string(CompareStatus s);  // "PASS", "WARNING", "FAILURE", "SIZES DIFFER", "UNREADABLE"

// One interior pixel beyond the warn threshold (the worst channel of it).
struct ComparePixel {
  int x = -1, y = -1;        // from the top-left corner, 0-based
  int channel = -1;          // 0 R, 1 G, 2 B
  double error_lsb = 0;
  double phong = 0, image = 0;  // the channel's values, linear (the image decoded)
  bool over_fail = false;
  std::vector<std::string> objects;  // seen by phong's samples of the pixel
};

struct CompareReport {
  CompareStatus status = CompareStatus::unreadable;
  Diagnostics errors;        // why the image could not be compared (status sizes_differ / unreadable), or the report written
  std::filesystem::path scene, image;
  std::string scene_name;
  int width = 0, height = 0, samples = 1;      // the comparison (the image's size)
  int scene_width = 0, scene_height = 0;       // the scene's own output size
  // The image's format: OIIO's name ("png", "openexr", …), stored type ("uint8", "half", …).
  std::string file_format, data_type;
  bool float_format = false;
  int bits = 0;              // integer formats: 8, 16, …; float formats: 16 (half) or 32
  ImageEncoding encoding = ImageEncoding::linear;  // as decoded (never automatic)
  std::string encoding_reason;
  // One LSB: integer formats 1/(2^bits − 1) of encoded full scale; float formats `lsb` relative
  // to the pixel's largest reference channel (at least `lsb_floor`).
  double lsb = 0, lsb_floor = 0;
  std::string lsb_meaning;
  double fail_lsb = 1, warn_lsb = 1, fail_percent = 0;
  std::string threshold_reason;
  std::int64_t pixels = 0, edge_pixels = 0, interior_pixels = 0;
  std::int64_t over_warn = 0, over_fail = 0;   // interior pixels with some channel over the threshold
  ErrorStats stats;                            // interior pixels, errors in LSB
  double max_linear = 0;                       // largest interior channel difference, linear
  std::vector<std::uint8_t> edge;              // per pixel, 1 for an edge pixel
  std::vector<ComparePixel> worst;             // the worst interior pixels (worst first, capped)
  std::vector<DiagnosisFinding> diagnosis;     // when the image warns or fails
  std::vector<std::string> object_names, light_names;
  std::vector<std::string> files;              // written into the report folder
  double phong_seconds = 0, diagnose_seconds = 0;
  std::string explain_suffix;                  // extra options for `phong explain` (size, samples)
};

// Loads the scene and the image, renders phong's reference and compares. Never throws: a file
// that cannot be read gives status unreadable with its diagnostics (located for scene errors).
CompareReport compare_image(const std::filesystem::path& scene_file, const std::filesystem::path& image_file,
                            const CompareOptions& options);
// The same for a scene already loaded (its `source` names it in the report).
CompareReport compare_image(Scene scene, const std::filesystem::path& image_file, const CompareOptions& options);

// Every file a comparison writes into its report folder: the images (compare_image) and the
// reports (write_compare_report).
inline constexpr const char* kCompareReportFiles[] = {"phong.png",   "image.png", "heatmap.png",
                                                      "report.json", "report.md", "report.html"};

// Why the report of comparing `scene_file` with `image_file` could not be written into `dir`,
// asked before the comparison, or nothing: the folder's problem (report_folder_problem,
// validation/harness.h), or a report file that would replace the scene or the image
// (same_file, scene/file_io.h: symbolic links, second names and ".." count). compare_image
// asks it itself.
Diagnostics compare_report_problem(const std::filesystem::path& dir, const std::filesystem::path& scene_file,
                                   const std::filesystem::path& image_file);

// The report as report.json holds it (JSON text).
std::string compare_report_json(const CompareReport& report);

// Writes report.json, report.md, report.html and the images (phong.png, image.png, heatmap.png)
// into `dir` (validation/report.cpp). Returns what could not be written.
Diagnostics write_compare_report(CompareReport& report, const std::filesystem::path& dir);

// The command to inspect a pixel: `phong explain SCENE X Y` (+ size and samples where needed).
std::string compare_explain_command(const CompareReport& report, int x, int y);

}  // namespace phong
