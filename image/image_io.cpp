// OpenImageIO stays behind this file: nothing else in phong includes its headers.
#include "image/image_io.h"
#include "image/oiio_image_data.h"

#include <cmath>
#include "scene/file_io.h"
#include <system_error>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>

namespace phong {

namespace fs = std::filesystem;
namespace OIIO = OIIO_NAMESPACE;

namespace {

struct Channel {
  std::string name;
  const FloatBuffer* buffer;
  int stride;  // channels in that buffer
  int offset;
};

std::vector<Channel> channels_of(const ImageLayers& image, bool layers) {
  std::vector<Channel> c = {{"R", &image.color, 3, 0}, {"G", &image.color, 3, 1}, {"B", &image.color, 3, 2}};
  if (!layers) return c;
  const char* rgb[] = {"R", "G", "B"};
  const char* xyz[] = {"X", "Y", "Z"};
  for (int k = 0; k < 3; ++k) c.push_back({std::string("ambient.") + rgb[k], &image.ambient, 3, k});
  for (int k = 0; k < 3; ++k) c.push_back({std::string("diffuse.") + rgb[k], &image.diffuse, 3, k});
  for (int k = 0; k < 3; ++k) c.push_back({std::string("specular.") + rgb[k], &image.specular, 3, k});
  for (int k = 0; k < 3; ++k) c.push_back({std::string("normal.") + xyz[k], &image.normal, 3, k});
  c.push_back({"depth.Z", &image.depth, 1, 0});
  c.push_back({"id", &image.id, 1, 0});
  return c;
}

std::string lower_extension(const fs::path& p) {
  std::string e = p.extension().string();
  for (char& ch : e) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  return e;
}


}  // namespace

Diagnostics write_image(const ImageLayers& image, const fs::path& path, const WriteOptions& options) {
  const std::string where = path.string();
  const std::string ext = lower_extension(path);
  const bool exr = ext == ".exr";
  if (options.layers && !exr) return {{where, "--layers needs an OpenEXR output (.exr), got \"" + ext + "\""}};
  if (options.layers && !image.has_layers()) return {{where, "the render holds no layers"}};

  const fs::path folder = path.parent_path().empty() ? fs::path(".") : path.parent_path();
  std::error_code folder_error;
  if (!fs::is_directory(folder, folder_error)) return {{where, "cannot write: no folder " + folder.string()}};

  auto out = OIIO::ImageOutput::create(where);
  if (!out) return {{where, "no image format for extension \"" + ext + "\": " + OIIO::geterror()}};
  const bool float_format = exr || ext == ".hdr" || ext == ".pfm";
  int bits = options.bits;
  if (bits == 0) bits = float_format ? 32 : 8;
  if (bits != 8 && bits != 16 && bits != 32) return {{where, "--bits must be 8, 16 or 32, got " + std::to_string(bits)}};
  OIIO::TypeDesc format = bits == 8 ? OIIO::TypeDesc::UINT8 : bits == 16 ? OIIO::TypeDesc::UINT16 : OIIO::TypeDesc::FLOAT;
  if (exr && bits == 16) format = OIIO::TypeDesc::HALF;
  if (float_format && bits == 8) return {{where, ext + " stores floating point: use --bits 16 (half, EXR only) or 32"}};
  const bool srgb = format == OIIO::TypeDesc::UINT8;  // 8-bit files are display-encoded
  const bool convert_to_srgb = srgb && !options.display_encoded;

  const std::vector<Channel> channels = channels_of(image, options.layers);
  const int nc = static_cast<int>(channels.size());
  const auto pixels = static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height);
  for (std::size_t p = 0; p < pixels; ++p) {
    for (const Channel& ch : channels) {
      const float v = (*ch.buffer)[p * static_cast<std::size_t>(ch.stride) + static_cast<std::size_t>(ch.offset)];
      if (!std::isfinite(v)) {
        return {{where, "refusing to write a non-finite value (" + std::to_string(v) + ") in channel " + ch.name +
                            " at pixel (" + std::to_string(p % static_cast<std::size_t>(image.width)) + ", " +
                            std::to_string(p / static_cast<std::size_t>(image.width)) + ")"}};
      }
    }
  }

  OIIO::ImageSpec spec(image.width, image.height, nc, format);
  spec.channelnames.clear();
  for (const Channel& c : channels) spec.channelnames.push_back(c.name);
  if (options.layers) spec.channelformats.assign(static_cast<std::size_t>(nc), format);
  spec.attribute("oiio:ColorSpace", srgb || options.display_encoded ? "sRGB" : "linear");
  spec.attribute("Software", "phong");
  // Encoder settings chosen for speed (docs/benchmarks.md): at 1080p, float EXR took
  // 0.2–0.5 s with zip and 0.03–0.05 s uncompressed (24 MB); zlib level 1 is the fastest
  // PNG level. Both are lossless, so only the file size changes.
  if (exr) spec.attribute("compression", "none");
  if (ext == ".png") spec.attribute("png:compressionLevel", 1);

  // The colour layer is written straight from the render's buffer; a copy is made only to
  // interleave the layers or to sRGB-encode (in place, in the copy).
  const float* pixels_to_write = image.color.data();
  FloatBuffer staging;
  if (options.layers) {
    staging.resize(pixels * static_cast<std::size_t>(nc));
    for (int c = 0; c < nc; ++c) {
      const Channel& ch = channels[static_cast<std::size_t>(c)];
      for (std::size_t p = 0; p < pixels; ++p)
        staging[p * static_cast<std::size_t>(nc) + static_cast<std::size_t>(c)] =
            (*ch.buffer)[p * static_cast<std::size_t>(ch.stride) + static_cast<std::size_t>(ch.offset)];
    }
    pixels_to_write = staging.data();
  } else if (convert_to_srgb) {
    staging.assign(image.color.begin(), image.color.end());
    pixels_to_write = staging.data();
  }
  if (convert_to_srgb) {
    OIIO::ImageBuf buf(OIIO::ImageSpec(image.width, image.height, nc, OIIO::TypeDesc::FLOAT), staging.data());
    if (!OIIO::ImageBufAlgo::colorconvert(buf, buf, "linear", "sRGB"))
      return {{where, "sRGB conversion failed: " + buf.geterror()}};
  }

  return replace_file({path, [&](const fs::path& temporary) -> Diagnostics {
                         if (!out->open(temporary.string(), spec)) return {{where, "cannot write: " + out->geterror()}};
                         const bool written = out->write_image(OIIO::TypeDesc::FLOAT, pixels_to_write);
                         const std::string write_error = written ? std::string() : out->geterror();
                         if (!out->close() || !written)
                           return {{where, "cannot write: " + write_error + out->geterror()}};
                         return {};
                       }});
}

bool read_image(const fs::path& path, ImageData& out, Diagnostics& errors) {
  // Raw samples, converted to float by OIIO's integer scaling (x / 65535): no gamma handling.
  OIIO::ImageBuf buf(path.string());
  if (!buf.read(0, 0, true, OIIO::TypeDesc::FLOAT)) {
    errors.push_back({path.string(), "cannot read image: " + buf.geterror()});
    return false;
  }
  out = to_image_data(buf);
  out.file_format = std::string(buf.file_format_name());
  out.data_type = buf.nativespec().format.c_str();
  out.color_space = buf.spec().get_string_attribute("oiio:ColorSpace");
  return true;
}

}  // namespace phong
