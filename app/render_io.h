// `phong render` in pipelines: the scene from standard input (`-`), the image to standard output
// (`-o - --format png|exr|tif|…`), the EXR compression (`--compression`), and the --stats
// figures as text or, with --json, as one JSON object per image on stderr (stdout may carry
// the image).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "image/image_io.h"
#include "renderer/render.h"
#include "scene/loader.h"

namespace phong {

inline constexpr const char* kStandardStream = "-";

struct RenderIo {
  std::string format;       // with -o -: the image format, as an extension without its dot
  std::string compression;  // EXR: one of kExrCompressions ("": kDefaultExrCompression)
  bool json = false;        // --stats as JSON
};

// Registers --format, --compression and --json on `render`.
void add_render_io_options(CLI::App& render, RenderIo& io);

// What the options cannot do together: `-` more than once among the scenes (standard input
// is read once) or from a terminal, `-o -` without --format or with several images
// (OutputPattern refuses those already: one output for several), --format with a file, an
// image to a terminal.
Diagnostics check_render_io(const std::vector<std::string>& scenes, const std::string& output, const RenderIo& io);

// The scene file, or for `-` the scene read from standard input, named "<stdin>" in messages;
// its relative mesh paths are then relative to the current directory. `text_hash` receives the
// FNV-1a hash of the scene's bytes (for image_identity).
LoadResult load_render_scene(const std::string& scene_file, std::uint64_t& text_hash);

// What makes two renders one image, written into its file (WriteOptions::identity): the scene
// file's bytes (their hash, not its path, so nodes with other folders agree) and the output's
// size and samples; "3f2a…c1 1920x1080 2x2". Every --crop of an image has the whole image's, so
// phong merge can refuse tiles of another scene or size or sample count. Mesh files the scene
// refers to are not part of it.
std::string image_identity(std::uint64_t text_hash, const Output& output);

// write_image, or for `-` the image's bytes in --format to standard output.
Diagnostics write_render_output(const ImageLayers& image, const std::string& path, WriteOptions options,
                                const RenderIo& io);

// What write_render_output would refuse before looking at a pixel, asked before the render so
// that an image that cannot be written is not traced first: the output's folder
// (folder_problem; nothing for `-`), which needs no OpenImageIO; and, once OpenImageIO has
// loaded (this waits for it), the format and the options for it (check_image_output,
// check_image_encoding), or the load's own failure.
Diagnostics render_output_folder_problem(const std::string& path);
// `path` names one of the run's scene files (same_file): it would be replaced by the image.
Diagnostics render_output_replaces_a_scene(const std::string& path, const std::vector<std::string>& scenes);
Diagnostics render_output_problem(const std::string& path, WriteOptions options, const RenderIo& io);

// One image's --stats figures.
struct RenderFigures {
  std::string scene, path;
  int width = 0, height = 0, samples = 1;  // the plan's
  PlanStats plan;                          // stats_of(the plan)
  double load_s = 0, build_s = 0, trace_s = 0, write_s = 0, wait_s = 0;
};
// Two lines of text, or one JSON object on one line (docs in the README), on stderr.
void print_render_stats(const RenderFigures& figures, bool json);
// A batch's closing line: images written, failed, seconds in all and per image written (none
// when none was written: JSON null).
void print_batch_stats(int images, int failed, double seconds, bool json);

}  // namespace phong
