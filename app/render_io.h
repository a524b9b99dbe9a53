// `phong render` in pipelines: the scene from standard input (`-`), the image to standard output
// (`-o - --format png|exr|tif|…`), the EXR compression (`--compression`), and the --stats
// figures as text or, with --json, as one JSON object per image on stderr (stdout may carry
// the image).
#pragma once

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
// its relative mesh paths are then relative to the current directory.
LoadResult load_render_scene(const std::string& scene_file);

// write_image, or for `-` the image's bytes in --format to standard output.
Diagnostics write_render_output(const ImageLayers& image, const std::string& path, WriteOptions options,
                                const RenderIo& io);

// One image's --stats figures.
struct RenderFigures {
  std::string scene, path;
  const RenderPlan* plan = nullptr;
  double load_s = 0, build_s = 0, trace_s = 0, write_s = 0, wait_s = 0;
};
// Two lines of text, or one JSON object on one line (docs in the README), on stderr.
void print_render_stats(const RenderFigures& figures, bool json);
// A batch's closing line: images written, failed, seconds in all and per image.
void print_batch_stats(int images, int failed, double seconds, bool json);

}  // namespace phong
