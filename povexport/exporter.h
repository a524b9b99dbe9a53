// The POV-Ray exporter: turns a Scene into POV-Ray 3.7 SDL render passes whose images, combined
// by the validation harness, must equal our renderer's image pixel for pixel, together with an
// honest list of what is exact and what is approximated (with bounds). export_scene is pure
// (convert with pov_model.h, then format with sdl_writer.h); write_export puts it on disk.
// It does not run POV-Ray and does not read images: that is the harness's job.
//
// How the harness combines the passes:
//   * render each pass with `povray <povray_args>` ({input}, {output} replaced by the paths), at
//     width × height, 16-bit linear PNG; read raw uint16 samples and ignore the PNG's gAMA chunk;
//   * beauty image = range × Σ over the beauty passes of box_average(pass image / 65535, downsample),
//     box_average taking the mean of each downsample × downsample block (our N×N sample grid);
//   * id pass (PassKind::id): the pass is rendered at sample resolution (width × height = output
//     size × samples) and each output pixel owns a downsample × downsample block of samples; never
//     average ids. The object index seen by a sample is
//         id = round(R·65535) + 65536·round(G·65535) − 1 = R16 + 65536·G16 − 1   (−1 = background),
//     R16, G16 being the raw 16-bit samples (decode_object_id); it is ObjectCommon::object, the
//     index in the JSON "objects" array. Object k is drawn in rgb <(k+1) & 0xFFFF, (k+1) >> 16, 0>/65535.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "povexport/pov_model.h"
#include "scene/diagnostics.h"
#include "scene/scene.h"

namespace phong::pov {

enum class PassKind { beauty, id };

struct ExportOptions {
  bool per_light = false;   // always split into ambient + one pass per light (for per-light comparison)
  using Terms = TermSelection;
  Terms terms = Terms::all; // light passes: only this term (for per-term comparison); forces the split; the
                            // ambient pass is always ambient only
  double range = 1.0;       // light intensities, ambient and background are divided by this, so values up to
                            // `range` fit PNG16; the harness multiplies the image back
  bool id_pass = false;     // also emit an object-id pass
  int threads = 1;          // +WT
};

struct Pass {
  std::string name;          // "scene", "ambient", "light0", "id" ...
  PassKind kind = PassKind::beauty;
  int light = -1;            // the light this pass carries, -1 for none/all
  std::string sdl;           // complete SDL text
  int width = 0, height = 0; // POV-Ray render size (= output size × samples)
  int downsample = 1;        // box-average factor the harness applies (= samples)
  std::vector<std::string> povray_args;  // full argument list after "povray", with placeholders {input} and {output}
};

// Approximation { what, bound } is declared in pov_model.h, e.g.
// {"light 0: inverse_square via fade_distance 1e-05 …", "relative error <= (eps/d_min)^2 = 2.5e-11 …"}.

struct Export {
  double scale = 1.0;        // uniform factor applied to the scene for POV-Ray (a power of two)
  double range = 1.0;
  std::vector<Pass> passes;  // beauty image = range × Σ over beauty passes of box_average(pass image, downsample)
  std::vector<std::string> exact;                 // what is exact, one line per feature
  std::vector<Approximation> approximations;      // what is approximated, each with its bound
  std::string report_markdown;                    // human report of the two lists above plus scale and passes
  Diagnostics errors;                             // why the scene cannot be exported; then passes is empty
};

// Pure. Passes: one "scene" pass when a single render expresses the scene (no windowed light,
// every light with the same shadow flag, per_light off, terms all); otherwise "ambient" plus
// "light<i>" for each light. Then "id" if asked.
Export export_scene(const Scene& scene, const ExportOptions& options);

// File names write_export uses for a pass: OUT.pov / OUT.png when the export has a single pass,
// else OUT.<pass>.pov / OUT.<pass>.png (OUT = out_pov without its extension).
struct PassFiles {
  std::filesystem::path sdl;
  std::filesystem::path image;
};
PassFiles pass_files(const Export& e, const Pass& pass, const std::filesystem::path& out_pov);

// The pass's povray_args with {input} and {output} replaced.
std::vector<std::string> povray_arguments(const Pass& pass, const std::filesystem::path& input,
                                          const std::filesystem::path& output);

// Writes the SDL of every pass (pass_files), OUT.sh with the exact povray command lines (run from
// its own folder) and OUT.export.md (the report). Atomically: every file is written to a
// temporary name first and renamed only when all were written. Returns diagnostics on failure
// (e.errors included); never throws, never prints.
Diagnostics write_export(const Export& e, const std::filesystem::path& out_pov);

}  // namespace phong::pov
