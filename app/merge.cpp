// phong merge: reads the tiles, checks they cover the whole image exactly, writes it (app/merge.h).
#include "app/merge.h"

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "app/cli.h"
#include "image/image_io.h"
#include "image/image_library.h"
#include "scene/file_io.h"
#include "scene/loader.h"
#include "scene/text.h"

namespace phong {

struct MergeCommand {
  CLI::App* cmd = nullptr;
  std::vector<std::string> tiles;
  std::string output, compression;
  int bits = 0;
};

std::shared_ptr<MergeCommand> add_merge_command(CLI::App& app) {
  auto c = std::make_shared<MergeCommand>();
  c->cmd = app.add_subcommand("merge", "assemble tiles rendered with render --crop into the whole image");
  c->cmd->add_option("tiles", c->tiles, "the tiles (OpenEXR files written by phong render --crop)")->required();
  c->cmd->add_option("-o,--output", c->output, "the whole image (format from its extension)")->required();
  c->cmd->add_option("--bits", c->bits, "bits per channel of OUT (default: the tiles' for EXR, else the format's)")
      ->check(whole_number())
      ->check(CLI::IsMember({8, 16, 32}));
  std::vector<std::string> compressions(kExrCompressions.begin(), kExrCompressions.end());
  c->cmd->add_option("--compression", c->compression, "EXR compression of OUT (default: the tiles')")
      ->check(CLI::IsMember(compressions));
  return c;
}

bool parsed(const MergeCommand& command) { return command.cmd->parsed(); }

namespace {

std::string window_text(const ImageData& t) {
  return std::to_string(t.x) + "," + std::to_string(t.y) + "," + std::to_string(t.x + t.width) + "," +
         std::to_string(t.y + t.height);
}

bool overlap(const ImageData& a, const ImageData& b) {
  return a.x < b.x + b.width && b.x < a.x + a.width && a.y < b.y + b.height && b.y < a.y + a.height;
}

// The tiles' common description, taken from the first; each other tile must match it.
struct Whole {
  int width = 0, height = 0;
  std::vector<std::string> channel_names;
  std::string data_type, compression, identity;
  bool layers = false;
};

// Empty when `tile` can be part of `whole` (set from the first tile); else what is wrong.
std::string mismatch(const ImageData& tile, const Whole& whole, const std::string& first) {
  if (tile.full_width != whole.width || tile.full_height != whole.height)
    return "is a tile of a " + std::to_string(tile.full_width) + "x" + std::to_string(tile.full_height) + " image; " +
           first + " of a " + std::to_string(whole.width) + "x" + std::to_string(whole.height) + " one";
  if (tile.channel_names != whole.channel_names)
    return "has " + std::to_string(tile.channels) + " channels, " + first + " " +
           std::to_string(whole.channel_names.size()) + ": render every tile with the same --layers";
  if (tile.data_type != whole.data_type)
    return "holds " + tile.data_type + " samples, " + first + " " + whole.data_type +
           ": render every tile with the same --bits";
  if (tile.identity != whole.identity)
    return "is a tile of another image than " + first + " (" + (tile.identity.empty() ? "none" : tile.identity) +
           " against " + (whole.identity.empty() ? "none" : whole.identity) +
           ": scene file hash, size, samples): every tile must come from one scene file at one --size and --samples";
  if (tile.compression != whole.compression)
    return "is compressed with " + tile.compression + ", " + first + " with " + whole.compression +
           ": render every tile with the same --compression";
  if (tile.x < 0 || tile.y < 0 || tile.x + tile.width > whole.width || tile.y + tile.height > whole.height)
    return "its window " + window_text(tile) + " is not inside the " + std::to_string(whole.width) + "x" +
           std::to_string(whole.height) + " image";
  return {};
}

}  // namespace

int run_merge(const MergeCommand& c) {
  const auto fail = [](const Diagnostics& errors) {
    std::fputs(format(errors).c_str(), stderr);
    return 1;
  };
  if (Diagnostics missing = image_library_ready(); !missing.empty()) return fail(missing);
  for (const std::string& tile : c.tiles)
    if (same_file(c.output, tile))
      return fail({{c.output, "is the tile " + tile + ": write the whole image to another file"}});

  // Read every tile into the whole image as it comes; keep only each tile's window.
  Whole whole;
  ImageLayers merged;
  std::vector<ImageData> windows;  // the tiles read so far, without their pixels
  std::vector<ImageChannel> channels;
  for (const std::string& path : c.tiles) {
    ImageData tile;
    Diagnostics errors;
    if (!read_image(path, tile, errors)) return fail(errors);
    if (tile.file_format != "openexr")
      return fail({{path, "a tile must be an OpenEXR file, which records the tile's place in the whole image (this is " +
                              tile.file_format + "): render the tiles with --crop X0,Y0,X1,Y1 -o TILE.exr"}});
    if (windows.empty()) {
      whole = {tile.full_width, tile.full_height, tile.channel_names, tile.data_type, tile.compression, tile.identity,
               false};
      // The file's channels in its own order (OpenEXR sorts layers by name), each matched to
      // its buffer: the colour alone, or every layer.
      for (const bool layers : {false, true}) {
        const std::vector<ImageChannel> known = image_channels(layers);
        std::vector<ImageChannel> found;
        for (const std::string& name : tile.channel_names)
          for (const ImageChannel& ch : known)
            if (ch.name == name) found.push_back(ch);
        if (found.size() == known.size() && tile.channel_names.size() == known.size()) {
          whole.layers = layers;
          channels = std::move(found);
        }
      }
      if (channels.empty())
        return fail({{path, "is not an image phong writes (channels R, G, B, and with --layers ambient.R … id)"}});
      // The whole image's size comes from the file: held to the renderer's limit before anything
      // is allocated for it.
      const bool sides = whole.width >= 1 && whole.height >= 1 && whole.width <= kMaxImageSide &&
                         whole.height <= kMaxImageSide;
      const std::string e = sides ? image_size_error(whole.width, whole.height)
                                  : "sides must be 1 to " + std::to_string(kMaxImageSide) + " pixels";
      if (!e.empty())
        return fail({{path, "its whole image (display window) is " + std::to_string(whole.width) + "x" +
                                std::to_string(whole.height) + ": " + e}});
      merged.width = whole.width;
      merged.height = whole.height;
      const auto pixels = static_cast<std::size_t>(whole.width) * static_cast<std::size_t>(whole.height);
      for (const ImageChannel& ch : channels)
        (merged.*ch.buffer).assign(pixels * static_cast<std::size_t>(ch.stride), 0.0f);
    }
    if (const std::string e = mismatch(tile, whole, windows.empty() ? path : c.tiles.front()); !e.empty())
      return fail({{path, e}});
    for (std::size_t k = 0; k < windows.size(); ++k)
      if (overlap(tile, windows[k]))
        return fail({{path, "its window " + window_text(tile) + " overlaps " + c.tiles[k] + "'s " +
                                window_text(windows[k]) + ": every pixel must come from one tile"}});
    const auto nc = static_cast<std::size_t>(tile.channels);
    for (int j = 0; j < tile.height; ++j)
      for (int i = 0; i < tile.width; ++i) {
        const std::size_t from = (static_cast<std::size_t>(j) * static_cast<std::size_t>(tile.width) +
                                  static_cast<std::size_t>(i)) * nc;
        const std::size_t to = static_cast<std::size_t>(tile.y + j) * static_cast<std::size_t>(whole.width) +
                               static_cast<std::size_t>(tile.x + i);
        for (std::size_t k = 0; k < nc; ++k) {
          const ImageChannel& ch = channels[k];
          (merged.*ch.buffer)[to * static_cast<std::size_t>(ch.stride) + static_cast<std::size_t>(ch.offset)] =
              tile.pixels[from + k];
        }
      }
    tile.pixels = std::vector<float>();  // freed (`= {}` would keep its memory)
    windows.push_back(std::move(tile));
  }

  // No overlaps: the tiles cover the image exactly when their areas add up to it.
  long long covered = 0;
  for (const ImageData& t : windows) covered += static_cast<long long>(t.width) * t.height;
  const long long all = static_cast<long long>(whole.width) * whole.height;
  if (covered != all) {
    std::vector<bool> hit(static_cast<std::size_t>(all));
    for (const ImageData& t : windows)
      for (int j = t.y; j < t.y + t.height; ++j)
        std::fill_n(hit.begin() + static_cast<long long>(j) * whole.width + t.x, t.width, true);
    const auto gap = std::find(hit.begin(), hit.end(), false) - hit.begin();  // the first pixel left out
    const long long gap_x = gap % whole.width, gap_y = gap / whole.width;
    return fail({{c.output, "the tiles cover " + std::to_string(covered) + " of the image's " + std::to_string(all) +
                                " pixels; the first left out is (" + std::to_string(gap_x) + ", " +
                                std::to_string(gap_y) + "): nothing written"}});
  }

  // As the tiles were written: their sample type and compression, unless asked otherwise.
  const std::string ext = lower_extension(c.output);
  WriteOptions options;
  options.bits = c.bits;
  options.identity = whole.identity;  // the whole image's, so that its file is the whole render's
  if (ext == ".exr") {
    if (options.bits == 0) options.bits = whole.data_type == "half" ? 16 : 32;
    options.layers = whole.layers;
    options.compression = c.compression.empty() ? whole.compression : c.compression;
  } else if (!c.compression.empty()) {
    options.compression = c.compression;  // write_image names the mistake
  }
  if (Diagnostics errors = write_image(merged, c.output, options); !errors.empty()) return fail(errors);
  return 0;
}

}  // namespace phong
