// Images for standard output (image_io.h's encode_image) are the very bytes write_image puts
// in a file: in memory where OpenImageIO's writer takes an ioproxy, else through a temporary
// file; a format OpenImageIO cannot write is refused. The EXR compression is the one asked for, and
// --compression is refused for other formats.
#include <stdlib.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "image/image_io.h"

namespace phong {
namespace {

namespace fs = std::filesystem;

class ImageStream : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("phong_image_stream_test_" +
                                        std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // A 7×5 image with every layer, each pixel and channel a different value.
  static ImageLayers image() {
    ImageLayers im;
    im.width = 7;
    im.height = 5;
    const std::size_t n = 7 * 5;
    for (FloatBuffer* b : {&im.color, &im.ambient, &im.diffuse, &im.specular, &im.normal}) {
      for (std::size_t k = 0; k < 3 * n; ++k) b->push_back(static_cast<float>(k % 17) / 16.0f + 0.01f * static_cast<float>(b - &im.color));
    }
    for (std::size_t k = 0; k < n; ++k) {
      im.depth.push_back(1.0f + static_cast<float>(k));
      im.id.push_back(static_cast<float>(k % 3) - 1.0f);
    }
    return im;
  }

  static std::vector<unsigned char> bytes_of(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
  }

  fs::path dir_;
};

TEST_F(ImageStream, MemoryBytesEqualTheFileForPngExrAndTiff) {
  struct Case {
    std::string format;
    WriteOptions options;
  };
  for (const Case& c : std::vector<Case>{{"png", {}},
                                         {"png", {.bits = 16}},
                                         {"exr", {}},
                                         {"exr", {.bits = 16, .layers = true, .compression = "zip"}},
                                         {"exr", {.layers = true, .compression = "piz"}},
                                         {"tif", {}},
                                         {"tif", {.bits = 32}}}) {
    const fs::path file = dir_ / ("a." + c.format);
    ASSERT_TRUE(write_image(image(), file, c.options).empty()) << c.format;
    std::vector<unsigned char> memory;
    const Diagnostics e = encode_image(image(), c.format, c.options, memory, "standard output");
    ASSERT_TRUE(e.empty()) << c.format << ": " << format(e);
    EXPECT_GT(memory.size(), 0u) << c.format;
    EXPECT_TRUE(memory == bytes_of(file)) << c.format << " bits " << c.options.bits << ": " << memory.size()
                                          << " bytes in memory, " << fs::file_size(file) << " in the file";
  }
}

TEST_F(ImageStream, WritersWithoutWorkingMemoryOutputGoThroughATemporaryFolder) {
  // OpenImageIO 2.4's SGI writer takes no ioproxy, its TIFF writer one whose bytes do not
  // read back: both are written in a private folder under TMPDIR, read back and removed.
  const fs::path tmp = dir_ / "tmp";
  fs::create_directories(tmp);
  const char* old = std::getenv("TMPDIR");
  const std::string saved = old ? old : "";
  setenv("TMPDIR", tmp.c_str(), 1);
  for (const std::string f : {"sgi", "tif", "tiff"}) {
    ASSERT_TRUE(write_image(image(), dir_ / ("a." + f), {}).empty()) << f;
    std::vector<unsigned char> memory;
    const Diagnostics e = encode_image(image(), f, {}, memory, "standard output");
    ASSERT_TRUE(e.empty()) << f << ": " << format(e);
    EXPECT_TRUE(memory == bytes_of(dir_ / ("a." + f))) << f;
    EXPECT_TRUE(fs::is_empty(tmp)) << f << ": the temporary folder was left";
    ImageData back;
    Diagnostics errors;
    EXPECT_TRUE(read_image(dir_ / ("a." + f), back, errors)) << format(errors);
  }
  if (old) setenv("TMPDIR", saved.c_str(), 1);
  else unsetenv("TMPDIR");
}

TEST_F(ImageStream, AFormatOpenImageIOCannotWriteIsRefused) {
  std::vector<unsigned char> memory;
  const Diagnostics e = encode_image(image(), "nosuchformat", {}, memory, "standard output");
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0].location, "standard output");
  EXPECT_EQ(e[0].message.rfind("no image format for extension \".nosuchformat\"", 0), 0u) << e[0].message;
  EXPECT_TRUE(memory.empty());
}

TEST_F(ImageStream, CompressionIsWrittenAndLosslessOnesKeepEveryValue) {
  // The header names the compression (OpenEXR's "compression" attribute, byte 0 none, 3 zip,
  // 4 piz: OpenEXR's Compression enum), and a lossless one reads back to the same floats.
  ImageData none;
  Diagnostics errors;
  ASSERT_TRUE(write_image(image(), dir_ / "none.exr", {.layers = true, .compression = "none"}).empty());
  ASSERT_TRUE(read_image(dir_ / "none.exr", none, errors)) << format(errors);
  for (const std::string c : {"rle", "zips", "zip", "piz"}) {
    const fs::path p = dir_ / (c + ".exr");
    ASSERT_TRUE(write_image(image(), p, {.layers = true, .compression = c}).empty()) << c;
    ImageData back;
    ASSERT_TRUE(read_image(p, back, errors)) << format(errors);
    EXPECT_EQ(back.pixels, none.pixels) << c;
    EXPECT_EQ(back.channel_names, none.channel_names) << c;
  }
  // The header attribute: "compression", type "compression", 1 byte; its value is the enum.
  const auto header_value = [&](const fs::path& p) {
    const std::vector<unsigned char> b = bytes_of(p);
    const std::string key = std::string("compression") + '\0' + "compression" + '\0';
    const auto at = std::search(b.begin(), b.end(), key.begin(), key.end());
    EXPECT_NE(at, b.end()) << p;
    return at == b.end() ? -1 : static_cast<int>(*(at + static_cast<std::ptrdiff_t>(key.size()) + 4));
  };
  EXPECT_EQ(header_value(dir_ / "none.exr"), 0);
  EXPECT_EQ(header_value(dir_ / "rle.exr"), 1);
  EXPECT_EQ(header_value(dir_ / "zips.exr"), 2);
  EXPECT_EQ(header_value(dir_ / "zip.exr"), 3);
  EXPECT_EQ(header_value(dir_ / "piz.exr"), 4);
  ASSERT_TRUE(write_image(image(), dir_ / "default.exr", {}).empty());
  EXPECT_EQ(header_value(dir_ / "default.exr"), header_value(dir_ / (std::string(kDefaultExrCompression) + ".exr")));
}

TEST_F(ImageStream, CompressionIsForExrOnly) {
  const Diagnostics e = write_image(image(), dir_ / "a.png", {.compression = "zip"});
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0].message, "--compression applies to OpenEXR output (.exr) only, got \".png\"");
  EXPECT_FALSE(fs::exists(dir_ / "a.png"));
}

TEST_F(ImageStream, NoTimeStampInExrOrTiff) {
  // OpenImageIO writes the time into EXR (attribute "capDate") and TIFF (tag 306, DateTime)
  // unless told otherwise; phong's files hold neither (image_io.h).
  ASSERT_TRUE(write_image(image(), dir_ / "a.exr", {.layers = true}).empty());
  const std::vector<unsigned char> exr = bytes_of(dir_ / "a.exr");
  const std::string cap = "capDate";
  EXPECT_EQ(std::search(exr.begin(), exr.end(), cap.begin(), cap.end()), exr.end()) << "EXR has a capDate";
  ASSERT_TRUE(write_image(image(), dir_ / "a.tif", {}).empty());
  const std::vector<unsigned char> tif = bytes_of(dir_ / "a.tif");
  ASSERT_GE(tif.size(), 8u);
  ASSERT_EQ(tif[0], 'I');  // little-endian, as OIIO writes on x86
  const auto u16 = [&](std::size_t at) { return static_cast<unsigned>(tif[at] | tif[at + 1] << 8); };
  const std::size_t ifd = tif[4] | tif[5] << 8 | tif[6] << 16 | static_cast<std::size_t>(tif[7]) << 24;
  const unsigned entries = u16(ifd);
  std::vector<unsigned> tags;
  for (unsigned k = 0; k < entries; ++k) tags.push_back(u16(ifd + 2 + 12 * k));
  EXPECT_NE(std::find(tags.begin(), tags.end(), 256u), tags.end()) << "not an IFD: no ImageWidth tag";
  EXPECT_NE(std::find(tags.begin(), tags.end(), 305u), tags.end()) << "no Software tag";  // phong's own
  EXPECT_EQ(std::find(tags.begin(), tags.end(), 306u), tags.end()) << "TIFF has a DateTime tag";
}

}  // namespace
}  // namespace phong
