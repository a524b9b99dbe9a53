// `phong merge TILES.exr... -o OUT`: tiles rendered with `render --crop` (OpenEXR files that
// record their place, the data window, in the whole image, the display window) assembled into
// the whole image. The tiles must cover it exactly: of one image (the same "phong:image"
// identity: scene file, size and samples, app/render_io.h), with the same channels, sample type
// and compression, inside it, no two overlapping, no pixel left out. The merged image is
// the whole render's bit for bit (a merged .exr is byte-identical to `render -o whole.exr`
// with the same options; a .png from float tiles to `render -o whole.png`).
#pragma once

#include <memory>

#include <CLI/CLI.hpp>

namespace phong {

struct MergeCommand;

// Adds the subcommand to `app`; the returned handle lives as long as the program.
std::shared_ptr<MergeCommand> add_merge_command(CLI::App& app);
bool parsed(const MergeCommand& command);
// Exit status 0 when OUT is written, 1 when the tiles cannot be merged or OUT not written
// (nothing is written then).
int run_merge(const MergeCommand& command);

}  // namespace phong
