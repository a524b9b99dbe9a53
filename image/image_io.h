// Writing and reading images through OpenImageIO. The output file's extension picks the
// format; integer formats hold [0,1] clipped and rounded to nearest (8-bit: sRGB-encoded,
// 16-bit: linear), float formats hold linear unclipped values. Every write goes to a
// temporary file in the same folder and is renamed over the target only when complete, so a
// failed write never leaves a partial file or harms an existing one.
#pragma once

#include <array>
#include <filesystem>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "renderer/render.h"
#include "scene/diagnostics.h"

namespace phong {

// The OpenEXR compressions OpenImageIO 2.4 writes (OpenEXR 3.1), and phong's default, chosen by
// bench/exr_compression.py (docs/benchmarks.md). Lossless: none, rle, zips, zip, piz; lossy:
// pxr24 (float → 24 bits), b44, b44a (half channels only), dwaa, dwab.
inline constexpr std::array<std::string_view, 10> kExrCompressions = {"none", "rle",  "zips", "zip",  "piz",
                                                                      "pxr24", "b44", "b44a", "dwaa", "dwab"};
inline constexpr std::string_view kDefaultExrCompression = "none";

struct WriteOptions {
  int bits = 0;         // 0: the format's default (PNG/TIFF/…: 8, EXR: 32 float); 8, 16 or 32
  bool layers = false;  // write every layer (EXR only)
  bool display_encoded = false;  // values are sRGB-encoded already (e.g. a colour map): write as is
  std::string compression{};     // EXR only, one of kExrCompressions; "": kDefaultExrCompression
  std::string identity{};        // written as the attribute "phong:image" unless empty (app/render_io.h)
  // Receives the write's warnings, if set: the +inf colour values an integer format clips.
  Diagnostics* warnings = nullptr;
};

// The channels of an image file as phong writes them, in this order: R, G, B, then with the
// layers ambient.R/G/B, diffuse.R/G/B, specular.R/G/B, normal.X/Y/Z, depth.Z, id. Each names
// the ImageLayers buffer it comes from and its place there (channel `offset` of `stride`).
struct ImageChannel {
  std::string name;
  FloatBuffer ImageLayers::*buffer;
  int stride, offset;
};
inline std::vector<ImageChannel> image_channels(bool layers) {
  std::vector<ImageChannel> c = {{"R", &ImageLayers::color, 3, 0}, {"G", &ImageLayers::color, 3, 1},
                                 {"B", &ImageLayers::color, 3, 2}};
  if (!layers) return c;
  const std::pair<const char*, FloatBuffer ImageLayers::*> triples[] = {{"ambient.", &ImageLayers::ambient},
                                                                        {"diffuse.", &ImageLayers::diffuse},
                                                                        {"specular.", &ImageLayers::specular}};
  for (const auto& [prefix, buffer] : triples)
    for (int k = 0; k < 3; ++k) c.push_back({std::string(prefix) + "RGB"[k], buffer, 3, k});
  for (int k = 0; k < 3; ++k) c.push_back({std::string("normal.") + "XYZ"[k], &ImageLayers::normal, 3, k});
  c.push_back({"depth.Z", &ImageLayers::depth, 1, 0});
  c.push_back({"id", &ImageLayers::id, 1, 0});
  return c;
}

// Refuses images holding NaN or Inf, naming the first such pixel, but for +inf colour values
// in an integer format (8 or 16 bits), which clip to its largest value as any value above 1
// does: those are written, and counted in one warning (WriteOptions::warnings). The file holds
// no time or host stamp (OpenImageIO would add a DateTime to EXR and TIFF): the same image is
// the same bytes, so golden files can be compared by hash.
Diagnostics write_image(const ImageLayers& image, const std::filesystem::path& path, const WriteOptions& options);

// What write_image(path) or encode_image(format) would refuse before looking at a pixel (the
// format for the extension, the options for that format, and for a file its folder:
// folder_problem, scene/file_io.h), with the messages they give: asked before a render, so
// that an image that cannot be written is not traced first.
Diagnostics check_image_output(const std::filesystem::path& path, const WriteOptions& options);
Diagnostics check_image_encoding(const std::string& format, const WriteOptions& options, const std::string& where);

// The same file's bytes in memory, for standard output: `format` is an extension without its
// dot ("png", "exr", "tif", …). Refused, naming the format, where OpenImageIO's writer for it
// needs a real file (no "ioproxy" support). `where` names the output in messages.
Diagnostics encode_image(const ImageLayers& image, const std::string& format, const WriteOptions& options,
                         std::vector<unsigned char>& bytes, const std::string& where);

// The OpenImageIO that does the writing: its version at run time ("2.4.7") and the one its
// headers declared at build time ("2.4.7.1").
struct ImageLibraryVersion {
  std::string runtime, built;
};
ImageLibraryVersion image_library_version();

// A decoded image: float values per channel, as stored (16-bit PNG 32768 → 32768/65535; the
// file's gamma metadata is ignored, as POV-Ray's linear PNGs need; colour beside alpha is not
// multiplied by it). Channel names as in file.
struct ImageData {
  int width = 0, height = 0, channels = 0;
  // The data window's place in the display window (full_width × full_height), as the file
  // records it: 0, 0 and the image's own size unless it is a --crop (OpenEXR keeps both).
  int x = 0, y = 0, full_width = 0, full_height = 0;
  std::vector<std::string> channel_names;
  std::vector<float> pixels;  // interleaved
  // Set by read_image only: the file's format as OIIO names it ("png", "openexr", "jpeg", …)
  // and its first channel's stored sample type ("uint8", "uint16", "half", "float", …): the
  // colour's, where a half EXR with layers keeps depth and id in float.
  std::string file_format, data_type;
  // The colour space the file declares, as OIIO reads it ("linear" for a PNG with gAMA 1, as
  // phong writes 16-bit PNGs; "sRGB"; …), or "" when it declares none.
  std::string color_space;
  // OpenEXR: the file's compression ("none", "zip", …); "" for other formats.
  std::string compression;
  // The attribute "phong:image" (WriteOptions::identity), or "" if the file has none.
  std::string identity;
};

// Reads the whole image, or returns false with a diagnostic.
bool read_image(const std::filesystem::path& path, ImageData& out, Diagnostics& errors);

}  // namespace phong
