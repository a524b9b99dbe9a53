// The POV-Ray exporter: turns a Scene into POV-Ray 3.7 SDL render passes whose images, combined
// by the validation harness, must equal our renderer's image pixel for pixel, together with an
// honest list of what is exact and what is approximated (with bounds). export_scene is pure
// (convert with pov_model.h, then format with sdl_writer.h); write_export puts it on disk.
// It does not run POV-Ray and does not read images: that is the harness's job (and OUT.sh's).
//
// Shared meshes: each distinct mesh is declared once, `#declare Phong_Mesh_<k> = mesh2 {…}`, in an
// include file (Export::includes) that every pass #includes; a pass writes
// `object { Phong_Mesh_<k> matrix <…> texture {…} }`. The include is named
// phong-mesh<k>-<h>.inc, k the first object (JSON index) with that mesh and h 16 hex digits of a
// hash of the file's text: the name depends neither on the output name nor on the pass, so
// every export of one scene names it alike, and exports of other scenes written into the same
// folder never replace it with another mesh. The pass texts name it relative to their own
// folder, and povray_arguments adds that folder to POV-Ray's library path (+L), so the
// includes must lie beside the pass files: write_export puts them there; a caller that writes
// the pass texts itself calls write_includes(e, that folder).
//
// How the harness combines the passes:
//   * write the includes beside the pass files (write_includes) and render each pass with
//     `povray <povray_arguments(pass, pov_file, png)>`, at width × height, 16-bit linear PNG;
//     read raw uint16 samples and ignore the PNG's gAMA chunk;
//   * beauty image = range × Σ over the beauty passes of box_average(pass image / 65535, downsample),
//     box_average taking the mean of each downsample × downsample block (our N×N sample grid);
//   * id pass (PassKind::id): the pass is rendered at sample resolution (width × height = output
//     size × samples) and each output pixel owns a downsample × downsample block of samples; never
//     average ids. The object index seen by a sample is
//         id = round(R·65535) + 65536·round(G·65535) − 1 = R16 + 65536·G16 − 1   (−1 = background),
//     R16, G16 being the raw 16-bit samples (decode_object_id); it is the object's index in Scene::objects, the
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
  std::vector<std::string> povray_args;  // full argument list after "povray", with placeholders {input}, {output}
                                         // and {input_dir} (the library path where POV-Ray finds the includes)
};

// A file the passes #include, named relative to the pass files' folder (no directory part).
struct SdlFile {
  std::string name;  // phong-mesh<k>-<hash>.inc
  std::string text;
};

// Approximation { what, bound } is declared in pov_model.h, e.g.
// {"light 0: inverse_square via fade_distance 1e-05 …", "relative error <= (eps/d_min)^2 = 2.5e-11 …"}.

struct Export {
  double scale = 1.0;        // uniform factor applied to the scene for POV-Ray (a power of two)
  double range = 1.0;
  std::vector<Pass> passes;  // beauty image = range × Σ over beauty passes of box_average(pass image, downsample)
  std::vector<SdlFile> includes;  // every pass #includes all of them (one per distinct mesh)
  std::vector<std::string> exact;                 // what is exact, one line per feature
  std::vector<Approximation> approximations;      // what is approximated, each with its bound
  std::string report_markdown;                    // human report of the two lists above plus scale and passes
  Diagnostics errors;                             // why the scene cannot be exported; then passes is empty
};

// Pure. Passes: one "scene" pass when a single render expresses the scene (no windowed light,
// every light with the same shadow flag, per_light off, terms all); otherwise "ambient" plus
// "light<i>" for each light. Then "id" if asked.
Export export_scene(const Scene& scene, const ExportOptions& options);

// File names write_export and OUT.sh use for a pass (OUT = out_pov without its extension):
//   single pass: sdl OUT.pov, image OUT.png;
//   several:     sdl OUT.<pass>.pov, image OUT.frame<k>.png, the name POV-Ray gives frame k of the
//                driver OUT.pov (k = 1 + the pass's index, zero-padded to the digits of the pass count).
struct PassFiles {
  std::filesystem::path sdl;
  std::filesystem::path image;
};
PassFiles pass_files(const Export& e, const Pass& pass, const std::filesystem::path& out_pov);

// The pass's povray_args with {input}, {output} and {input_dir} (input's folder, "." if it has
// none) replaced; a path with white space is put in double quotes, as POV-Ray's command line needs.
std::vector<std::string> povray_arguments(const Pass& pass, const std::filesystem::path& input,
                                          const std::filesystem::path& output);

// The arguments that render `input` = OUT.pov: a single pass's povray_arguments, or for several
// passes those of the first (every pass has the same) plus +KFI1 +KFF<passes>, so one POV-Ray
// process renders every pass, frame k being pass k, written to `output` with k inserted before
// its extension (pass_files(...).image when output is OUT.frame.png).
std::vector<std::string> driver_arguments(const Export& e, const std::filesystem::path& input,
                                          const std::filesystem::path& output);

// The oiiotool arguments with which OUT.sh makes the beauty image from the images of pass_files:
//   OUT.final.exr = range × box_N(Σ over the beauty passes of image / 65535), float, linear;
//   OUT.final.png = the same, sRGB-encoded 8-bit (clipped at 1), for display;
// box_N the mean of each N×N block (N = downsample); the id pass is not summed.
std::vector<std::string> oiiotool_arguments(const Export& e, const std::filesystem::path& out_pov);

// Writes, beside OUT.pov:
//   OUT.pov        single pass: the scene; several: a driver that #includes pass k as animation
//                  frame k (`#switch (frame_number)`), rendered by driver_arguments;
//   OUT.<pass>.pov every pass of a multi-pass export (each also renders alone);
//   the includes   (Export::includes), by their names;
//   OUT.sh         renders every pass in one POV-Ray process (driver_arguments), then runs
//                  oiiotool once (oiiotool_arguments), writing OUT.final.exr and OUT.final.png;
//                  it may be run from any folder (it works in its own);
//   OUT.export.md  the report.
// Atomically: every file is written to a temporary name first and renamed only when all were
// written; a failure (write or rename) puts back every file it replaced and leaves no new
// file. A multi-pass OUT must be printable ASCII without '"' or '\' (the driver names the pass
// files in SDL strings). Returns diagnostics on failure (e.errors included); never throws,
// never prints.
// Nothing is written where a file of the export would replace one of `inputs` (same_file,
// scene/file_io.h): the scene file it came from; nor where out_pov is not named OUT.pov (an
// out.txt would be written as out.pov).
Diagnostics write_export(const Export& e, const std::filesystem::path& out_pov,
                         const std::vector<std::filesystem::path>& inputs = {});

// Writes Export::includes into `dir` (atomically, as write_export), for a caller that writes
// the pass texts there itself, as the validation harness does. Nothing to do without meshes.
Diagnostics write_includes(const Export& e, const std::filesystem::path& dir);

}  // namespace phong::pov
