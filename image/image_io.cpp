// OpenImageIO stays behind this file: nothing else in phong includes its headers.
#include "image/image_io.h"
#include "image/oiio_image_data.h"

#include <stdlib.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <memory>
#include "scene/file_io.h"
#include "scene/text.h"
#include <system_error>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/filesystem.h>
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

// True if none of the first n floats is an infinity or a NaN (all exponent bits set): one pass
// of integer operations without a branch, which the compiler vectorises.
bool all_finite_floats(const FloatBuffer& buffer, std::size_t n) {
  std::uint32_t bad = 0;
  const float* v = buffer.data();
  for (std::size_t i = 0; i < n; ++i) {
    std::uint32_t bits;
    std::memcpy(&bits, v + i, sizeof bits);
    bad |= static_cast<std::uint32_t>((bits & 0x7f800000u) == 0x7f800000u);
  }
  return bad == 0;
}

std::vector<Channel> channels_of(const ImageLayers& image, bool layers) {
  std::vector<Channel> c;
  for (const ImageChannel& ch : image_channels(layers)) c.push_back({ch.name, &(image.*ch.buffer), ch.stride, ch.offset});
  return c;
}

// Everything a write needs, checked, before any file is touched: the writer for the format,
// the spec (channels, sample type, metadata) and the pixels to hand it.
struct Prepared {
  std::unique_ptr<OIIO::ImageOutput> out;
  OIIO::ImageSpec spec;
  FloatBuffer staging;
  const float* pixels = nullptr;
};

// The file format's writer and sample type for `name`, whose extension `ext` (lower case, with
// the dot) picks the format, once the options are known to suit that format: everything a
// write can refuse before it looks at a pixel (check_image_output, prepare).
struct Writer {
  std::unique_ptr<OIIO::ImageOutput> out;
  OIIO::TypeDesc format;
  bool exr = false;
  std::string compression;
};

Diagnostics open_writer(const std::string& name, const std::string& ext, const WriteOptions& options,
                        const std::string& where, Writer& w) {
  w.exr = ext == ".exr";
  if (options.layers && !w.exr) return {{where, "--layers needs an OpenEXR output (.exr), got \"" + ext + "\""}};
  if (!options.compression.empty() && !w.exr)
    return {{where, "--compression applies to OpenEXR output (.exr) only, got \"" + ext + "\""}};
  w.compression = options.compression.empty() ? std::string(kDefaultExrCompression) : options.compression;
  if (std::find(kExrCompressions.begin(), kExrCompressions.end(), w.compression) == kExrCompressions.end())
    return {{where, "unknown EXR compression \"" + w.compression + "\""}};

  if (ext.empty() || ext == ".")
    return {{where, "has no extension to take the image format from: name it .png, .exr, .tif or another format's"}};
  w.out = OIIO::ImageOutput::create(name);
  if (!w.out) return {{where, "no image format for extension \"" + ext + "\": " + OIIO::geterror()}};
  const bool float_format = w.exr || ext == ".hdr" || ext == ".pfm";
  int bits = options.bits;
  if (bits == 0) bits = float_format ? 32 : 8;
  if (bits != 8 && bits != 16 && bits != 32) return {{where, "--bits must be 8, 16 or 32, got " + std::to_string(bits)}};
  w.format = bits == 8 ? OIIO::TypeDesc::UINT8 : bits == 16 ? OIIO::TypeDesc::UINT16 : OIIO::TypeDesc::FLOAT;
  if (w.exr && bits == 16) w.format = OIIO::TypeDesc::HALF;
  if (float_format && bits == 8) return {{where, ext + " stores floating point: use --bits 16 (half, EXR only) or 32"}};
  return {};
}

// Whether `out` writes through an I/O proxy reliably: OIIO 2.4's TIFF writer takes one but
// loses the image's directory in it (the result does not read back), and some writers (SGI,
// FITS, ICO, RLA, HEIF) take none. Those write a file of their own.
bool writes_through_proxy(const OIIO::ImageOutput& out) {
  return out.supports("ioproxy") && std::string_view(out.format_name()) != "tiff";
}

// encode_image's format as an extension: "png" or ".png" → ".png".
std::string encoding_extension(const std::string& format) {
  return lower_extension("stdout." + (format.starts_with(".") ? format.substr(1) : format));
}

// `name` picks the format by its extension `ext` (lower case, with the dot); `proxy`, if
// given, receives the bytes instead of a file.
Diagnostics prepare(const ImageLayers& image, const std::string& name, const std::string& ext,
                    const WriteOptions& options, const std::string& where, OIIO::Filesystem::IOProxy* proxy,
                    Prepared& p) {
  Writer w;
  if (Diagnostics e = open_writer(name, ext, options, where, w); !e.empty()) return e;
  if (options.layers && !image.has_layers()) return {{where, "the render holds no layers"}};
  p.out = std::move(w.out);
  if (proxy != nullptr && !p.out->set_ioproxy(proxy))
    return {{where, std::string("OpenImageIO's ") + p.out->format_name() + " writer cannot write to memory"}};
  const bool exr = w.exr;
  const OIIO::TypeDesc format = w.format;
  const std::string& compression = w.compression;
  const bool srgb = format == OIIO::TypeDesc::UINT8;  // 8-bit files are display-encoded
  const bool convert_to_srgb = srgb && !options.display_encoded;

  const std::vector<Channel> channels = channels_of(image, options.layers);
  const int nc = static_cast<int>(channels.size());
  const auto pixels = static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height);
  // Which non-finite value comes first is looked for only where some buffer holds one. An
  // integer format stores a +inf as its largest value, as it does every value above 1 (a light
  // of intensity 1e308 is finite in double, +inf once stored as float): written, with one
  // warning. NaN and -inf have no such value, and a float format would store any of them as
  // it is: refused.
  const bool integer_format = format == OIIO::TypeDesc::UINT8 || format == OIIO::TypeDesc::UINT16;
  const bool all_finite = std::all_of(channels.begin(), channels.end(), [&](const Channel& ch) {
    return all_finite_floats(*ch.buffer, pixels * static_cast<std::size_t>(ch.stride));
  });
  const auto pixel_name = [&](std::size_t px) {
    return "pixel (" + std::to_string(image.x + static_cast<int>(px % static_cast<std::size_t>(image.width))) + ", " +
           std::to_string(image.y + static_cast<int>(px / static_cast<std::size_t>(image.width))) + ")";
  };
  std::size_t clipped = 0;
  std::string first_clipped;
  for (std::size_t px = 0; px < pixels && !all_finite; ++px) {
    for (const Channel& ch : channels) {
      const float v = (*ch.buffer)[px * static_cast<std::size_t>(ch.stride) + static_cast<std::size_t>(ch.offset)];
      if (std::isfinite(v)) continue;
      if (integer_format && v > 0) {
        if (clipped++ == 0) first_clipped = "channel " + ch.name + " of " + pixel_name(px);
        continue;
      }
      return {{where, "refusing to write a non-finite value (" + std::to_string(v) + ") in channel " + ch.name +
                          " at " + pixel_name(px)}};
    }
  }
  if (clipped > 0 && options.warnings != nullptr)
    options.warnings->push_back(
        {where, std::to_string(clipped) + (clipped == 1 ? " colour value is" : " colour values are") +
                    " +inf (the first: " + first_clipped + "), written as " +
                    (format == OIIO::TypeDesc::UINT8 ? "255" : "65535") +
                    ", the largest sample, as every value above 1 is; a float output (.exr) refuses them"});

  OIIO::ImageSpec& spec = p.spec;
  spec = OIIO::ImageSpec(image.width, image.height, nc, format);
  // A --crop keeps its place: the pixels are the data window of the whole image, the display
  // window (OpenEXR stores both; phong merge reads them back).
  spec.x = image.x;
  spec.y = image.y;
  spec.full_width = image.display_width();
  spec.full_height = image.display_height();
  spec.channelnames.clear();
  for (const Channel& c : channels) spec.channelnames.push_back(c.name);
  if (options.layers) {
    // Per channel; in a half EXR (--bits 16) depth and id stay float: half holds integers
    // exactly only up to 2048 (object 2049 read back as 2048) and overflows past 65504 (a far
    // depth became inf), where float holds every index up to 2^24 and every depth.
    spec.channelformats.assign(static_cast<std::size_t>(nc), format);
    for (int c = 0; c < nc; ++c) {
      const std::string& channel = channels[static_cast<std::size_t>(c)].name;
      if (channel == "depth.Z" || channel == "id") spec.channelformats[static_cast<std::size_t>(c)] = OIIO::TypeDesc::FLOAT;
    }
  }
  spec.attribute("oiio:ColorSpace", srgb || options.display_encoded ? "sRGB" : "linear");
  spec.attribute("Software", "phong");
  if (!options.identity.empty()) spec.attribute("phong:image", options.identity);
  // No time stamp: OpenImageIO's EXR and TIFF writers add the current time as "DateTime"
  // unless the spec holds that attribute; as an integer it is there but neither writes it (the
  // EXR writer drops a DateTime that is not a string, the TIFF writer writes only a string).
  // The EXR writer notes the drop as a debug message, which Debian's OpenImageIO (built
  // without NDEBUG) prints to stderr unless told not to: told so here, unless the user asked
  // for OpenImageIO's debug output (OPENIMAGEIO_DEBUG).
  spec.attribute("DateTime", 0);
  if (std::getenv("OPENIMAGEIO_DEBUG") == nullptr) OIIO::attribute("debug", 0);
  // Encoder settings: EXR as --compression asks (default and costs: docs/benchmarks.md);
  // zlib level 1 is the fastest PNG level. Both lossless unless a lossy EXR one is asked for.
  if (exr) spec.attribute("compression", compression);
  // OpenImageIO 2.4's SGI writer leaves the header's 80-byte image name uninitialised (so two
  // writes of one image differ) unless the spec has a description, which it copies, zero-padded.
  if (std::string_view(p.out->format_name()) == "sgi") spec.attribute("ImageDescription", "phong");
  if (ext == ".png") spec.attribute("png:compressionLevel", 1);

  // The colour layer is written straight from the render's buffer; a copy is made only to
  // interleave the layers or to sRGB-encode (in place, in the copy).
  p.pixels = image.color.data();
  if (options.layers) {
    p.staging.resize(pixels * static_cast<std::size_t>(nc));
    for (int c = 0; c < nc; ++c) {
      const Channel& ch = channels[static_cast<std::size_t>(c)];
      for (std::size_t px = 0; px < pixels; ++px)
        p.staging[px * static_cast<std::size_t>(nc) + static_cast<std::size_t>(c)] =
            (*ch.buffer)[px * static_cast<std::size_t>(ch.stride) + static_cast<std::size_t>(ch.offset)];
    }
    p.pixels = p.staging.data();
  } else if (convert_to_srgb) {
    p.staging.assign(image.color.begin(), image.color.end());
    p.pixels = p.staging.data();
  }
  if (convert_to_srgb) {
    OIIO::ImageBuf buf(OIIO::ImageSpec(image.width, image.height, nc, OIIO::TypeDesc::FLOAT), p.staging.data());
    if (!OIIO::ImageBufAlgo::colorconvert(buf, buf, "linear", "sRGB"))
      return {{where, "sRGB conversion failed: " + buf.geterror()}};
  }
  return {};
}

// A file for OpenImageIO's writers that keeps the first failed write's reason (errno) for the
// caller, where some writers drop it: PNG's ignores a short write (a full disk left a
// truncated file and success), and libjpeg's exits the process on one. So every write reports
// success to the writer, which finishes, and the file's own failure is looked at after close.
class CheckedFile : public OIIO::Filesystem::IOFile {
 public:
  explicit CheckedFile(const std::string& path) : IOFile(path, Write) {
    if (m_file == nullptr) failed(errno);
  }
  // Not "file": the JPEG writer hands a "file" proxy's FILE* to libjpeg's own stdio output,
  // which would bypass write() below.
  const char* proxytype() const override { return "checked file"; }
  size_t write(const void* buf, size_t size) override { return checked(IOFile::write(buf, size), size); }
  size_t pwrite(const void* buf, size_t size, int64_t offset) override {
    return checked(IOFile::pwrite(buf, size, offset), size);
  }
  void close() override {
    if (m_file != nullptr && (std::fflush(m_file) != 0 || std::ferror(m_file) != 0)) failed(errno);
    IOFile::close();
  }
  // The first failure's reason, or "" if every write and the flush succeeded.
  const std::string& failure() const { return failure_; }

 private:
  size_t checked(size_t written, size_t size) {
    if (written != size) failed(errno);
    return size;
  }
  void failed(int error) {
    if (failure_.empty()) failure_ = error != 0 ? std::strerror(error) : "a short write";
  }
  std::string failure_;
};

// A writer opened with `asked` that stores another sample type (PNG's stores 32-bit floats as
// uint8, JPEG's 16-bit as uint8, without a word): refused, naming both.
Diagnostics stored_type_problem(const OIIO::ImageOutput& out, OIIO::TypeDesc asked, const std::string& ext,
                                const std::string& where) {
  const OIIO::TypeDesc stored = out.spec().format;
  if (stored == asked) return {};
  return {{where, ext + " cannot hold the " + std::to_string(asked.size() * 8) +
                      "-bit samples --bits asks for (OpenImageIO's " + out.format_name() + " writer would store " +
                      stored.c_str() + "): choose another --bits"}};
}

// Writes the prepared image to `target` (a file, or the proxy prepare() set).
Diagnostics write_prepared(Prepared& p, const std::string& target, const std::string& where) {
  if (!p.out->open(target, p.spec)) return {{where, "cannot write: " + p.out->geterror()}};
  // Refused after the write (closing PNG's writer on no pixels makes libpng complain on
  // stderr); replace_files then removes the file.
  Diagnostics stored = stored_type_problem(*p.out, p.spec.format, lower_extension(target), where);
  const bool written = p.out->write_image(OIIO::TypeDesc::FLOAT, p.pixels);
  const std::string write_error = written ? std::string() : p.out->geterror();
  if (!p.out->close() || !written) return {{where, "cannot write: " + write_error + p.out->geterror()}};
  return stored;
}

// write_prepared into the file `target`, through CheckedFile where the writer takes a proxy
// (TIFF's writes its own file, and reports its write failures).
Diagnostics write_prepared_file(Prepared& p, const std::string& target, const std::string& where) {
  if (!writes_through_proxy(*p.out)) return write_prepared(p, target, where);
  CheckedFile file(target);
  if (!file.failure().empty()) return {{where, "cannot write: " + file.failure()}};
  if (!p.out->set_ioproxy(&file)) return {{where, "cannot write: " + p.out->geterror()}};
  Diagnostics errors = write_prepared(p, target, where);
  file.close();
  if (errors.empty() && !file.failure().empty()) errors = {{where, "cannot write: " + file.failure()}};
  return errors;
}

// The sample type `w`'s writer stores for the one asked, found by opening it on a 1×1 image in
// memory where it takes a proxy (TIFF's writer takes what it is given).
// Not for EXR, which stores both half and float (open_writer refuses its --bits 8): opening
// OpenEXR's writer starts its thread pool, which held 1.2 MB more through mesh-1.3M's render.
Diagnostics trial_open_problem(Writer& w, const std::string& ext, const std::string& where) {
  if (w.exr || !writes_through_proxy(*w.out)) return {};
  std::vector<unsigned char> bytes;
  OIIO::Filesystem::IOVecOutput memory(bytes);
  if (!w.out->set_ioproxy(&memory)) return {};
  const OIIO::ImageSpec spec(1, 1, 3, w.format);
  if (!w.out->open("trial" + ext, spec)) return {};  // the write itself will say why
  Diagnostics e = stored_type_problem(*w.out, w.format, ext, where);
  const float pixel[3] = {0, 0, 0};  // written, since PNG's writer complains when closed on none
  w.out->write_image(OIIO::TypeDesc::FLOAT, pixel);
  w.out->close();
  return e;
}

}  // namespace

Diagnostics check_image_output(const fs::path& path, const WriteOptions& options) {
  const std::string where = path.string();
  const std::string ext = lower_extension(path);
  Writer w;
  if (Diagnostics e = open_writer(where, ext, options, where, w); !e.empty()) return e;
  if (Diagnostics e = trial_open_problem(w, ext, where); !e.empty()) return e;
  return folder_problem(path);
}

Diagnostics check_image_encoding(const std::string& format, const WriteOptions& options, const std::string& where) {
  const std::string ext = encoding_extension(format);
  Writer w;
  if (Diagnostics e = open_writer("stdout" + ext, ext, options, where, w); !e.empty()) return e;
  return trial_open_problem(w, ext, where);
}

Diagnostics write_image(const ImageLayers& image, const fs::path& path, const WriteOptions& options) {
  const std::string where = path.string();
  Prepared p;
  if (Diagnostics e = prepare(image, where, lower_extension(path), options, where, nullptr, p); !e.empty()) return e;
  return replace_file(
      {path, [&](const fs::path& temporary) { return write_prepared_file(p, temporary.string(), where); }});
}

Diagnostics encode_image(const ImageLayers& image, const std::string& format, const WriteOptions& options,
                         std::vector<unsigned char>& bytes, const std::string& where) {
  const std::string ext = encoding_extension(format);
  const std::string name = "stdout" + ext;
  bytes.clear();
  const auto probe = OIIO::ImageOutput::create(name);
  if (!probe) return {{where, "no image format for extension \"" + ext + "\": " + OIIO::geterror()}};
  // In memory where the writer takes an ioproxy and its bytes there are the file's; the others
  // (writes_through_proxy) write a file in a private temporary folder, which is read back and
  // removed.
  if (writes_through_proxy(*probe)) {
    OIIO::Filesystem::IOVecOutput proxy(bytes);
    Prepared p;
    if (Diagnostics e = prepare(image, name, ext, options, where, &proxy, p); !e.empty()) return e;
    return write_prepared(p, name, where);
  }
  std::string folder_template = (fs::temp_directory_path() / "phong-stdout-XXXXXX").string();
  if (mkdtemp(folder_template.data()) == nullptr)
    return {{where, "cannot make a temporary folder in " + fs::temp_directory_path().string() + ": " +
                        std::strerror(errno)}};
  const fs::path folder = folder_template, file = folder / name;
  Prepared p;
  Diagnostics e = prepare(image, file.string(), ext, options, where, nullptr, p);
  if (e.empty()) e = write_prepared(p, file.string(), where);
  if (e.empty()) {
    std::ifstream in(file, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
    if (!in.good() && !in.eof()) e = {{where, "cannot read back " + file.string()}};
  }
  std::error_code ec;
  fs::remove_all(folder, ec);
  return e;
}

ImageLibraryVersion image_library_version() {
  const int v = OIIO::openimageio_version();  // 10000 major + 100 minor + patch
  return {std::to_string(v / 10000) + "." + std::to_string(v / 100 % 100) + "." + std::to_string(v % 100),
          OIIO_VERSION_STRING};
}

bool read_image(const fs::path& path, ImageData& out, Diagnostics& errors) {
  // Raw samples, converted to float by OIIO's integer scaling (x / 65535): no gamma handling,
  // and colour as stored beside an alpha channel: OIIO would multiply a PNG's or TIFF's
  // unassociated colour by its alpha (a renderer's transparent background then read as black).
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);
  OIIO::ImageBuf buf(path.string(), 0, 0, nullptr, &config);
  if (!buf.read(0, 0, true, OIIO::TypeDesc::FLOAT)) {
    errors.push_back({path.string(), "cannot read image: " + buf.geterror()});
    return false;
  }
  out = to_image_data(buf);
  out.file_format = std::string(buf.file_format_name());
  out.data_type = buf.nativespec().channelformat(0).c_str();  // the colour's (depth and id may be float)
  out.color_space = buf.spec().get_string_attribute("oiio:ColorSpace");
  out.compression = buf.spec().get_string_attribute("compression");
  out.identity = buf.spec().get_string_attribute("phong:image");
  return true;
}

}  // namespace phong
