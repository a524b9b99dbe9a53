// Image files: quantisation and encoding match POV-Ray's (docs/model.md, "Header and output"), layers
// land in EXR channels, and a failed write leaves nothing behind and harms no existing file.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <tuple>

#include <gtest/gtest.h>

#include "image/image_io.h"

namespace phong {
namespace {

namespace fs = std::filesystem;

class ImageIo : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("phong_image_test_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
                                        "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // One row of grey pixels with the given values.
  static ImageLayers row(const std::vector<float>& values) {
    ImageLayers im;
    im.width = static_cast<int>(values.size());
    im.height = 1;
    for (float v : values) im.color.insert(im.color.end(), {v, v, v});
    return im;
  }

  std::vector<int> read_ints(const fs::path& p, int levels) {
    ImageData data;
    Diagnostics errors;
    EXPECT_TRUE(read_image(p, data, errors)) << format(errors);
    std::vector<int> out;
    for (int i = 0; i < data.width; ++i)
      out.push_back(static_cast<int>(std::lround(data.pixels[static_cast<std::size_t>(i * data.channels)] * static_cast<float>(levels))));
    return out;
  }

  std::size_t files_in_dir() const {
    return static_cast<std::size_t>(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()));
  }

  fs::path dir_;
};

TEST_F(ImageIo, Png16IsLinearRoundedToNearestAndClipped) {
  // E4: floor(clip(x,0,1)·65535 + 0.5): 16384.49 → 16384, 16384.51 → 16385, 1/3 → 21845,
  // 0.5 → 32768, 0.001 → 66, 1.5 → 65535, −0.2 → 0.
  const fs::path p = dir_ / "q.png";
  ASSERT_TRUE(write_image(row({16384.49f / 65535, 16384.51f / 65535, 1.0f / 3, 0.5f, 0.001f, 1.5f, -0.2f}), p,
                          {.bits = 16}).empty());
  EXPECT_EQ(read_ints(p, 65535), (std::vector<int>{16384, 16385, 21845, 32768, 66, 65535, 0}));
}

TEST_F(ImageIo, Png8IsSrgbEncoded) {
  // E4, 8-bit sRGB column: 1/3 → 156, 0.5 → 188, 0.001 → 3 (sRGB: 12.92·0.001·255 = 3.29).
  const fs::path p = dir_ / "s.png";
  ASSERT_TRUE(write_image(row({1.0f / 3, 0.5f, 0.001f, 0.0f, 1.0f}), p, {}).empty());
  EXPECT_EQ(read_ints(p, 255), (std::vector<int>{156, 188, 3, 0, 255}));
}

TEST_F(ImageIo, ExrKeepsFloatValuesUnclipped) {
  const fs::path p = dir_ / "f.exr";
  const std::vector<float> values = {0.1f, 3.75f, -0.2f, 1e-7f};
  ASSERT_TRUE(write_image(row(values), p, {}).empty());
  ImageData data;
  Diagnostics errors;
  ASSERT_TRUE(read_image(p, data, errors));
  for (std::size_t i = 0; i < values.size(); ++i) EXPECT_EQ(data.pixels[i * 3], values[i]);
}

TEST_F(ImageIo, ExrLayersAreNamedChannels) {
  ImageLayers im = row({0.5f});
  im.ambient = {0.1f, 0.1f, 0.1f};
  im.diffuse = {0.3f, 0.3f, 0.3f};
  im.specular = {0.1f, 0.1f, 0.1f};
  im.normal = {0, 0, 1};
  im.depth = {4};
  im.id = {7};
  const fs::path p = dir_ / "l.exr";
  ASSERT_TRUE(write_image(im, p, {.layers = true}).empty());
  ImageData data;
  Diagnostics errors;
  ASSERT_TRUE(read_image(p, data, errors));
  ASSERT_EQ(data.channels, 17);
  auto value = [&](const std::string& name) {
    for (int c = 0; c < data.channels; ++c)
      if (data.channel_names[static_cast<std::size_t>(c)] == name) return data.pixels[static_cast<std::size_t>(c)];
    ADD_FAILURE() << "no channel " << name;
    return 0.0f;
  };
  EXPECT_EQ(value("diffuse.G"), 0.3f);
  EXPECT_EQ(value("normal.Z"), 1.0f);
  EXPECT_EQ(value("depth.Z"), 4.0f);
  EXPECT_EQ(value("id"), 7.0f);
}

TEST_F(ImageIo, LayersNeedExr) {
  ImageLayers im = row({0.5f});
  const Diagnostics errors = write_image(im, dir_ / "l.png", {.layers = true});
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(errors[0].message.find("needs an OpenEXR output"), std::string::npos);
}

// Every buffer written is checked, and the first non-finite value named (the check runs over
// whole buffers first): an infinity in the depth layer of a layered EXR, the last of 2000
// pixels, with colour and every other layer finite.
TEST_F(ImageIo, NonFiniteValueInALayerIsRefused) {
  std::vector<float> values(2000, 0.25f);
  ImageLayers im = row(values);
  const std::size_t n = values.size();
  im.ambient = im.diffuse = im.specular = im.normal = im.color;
  im.depth.assign(n, 1.0f);
  im.id.assign(n, 0.0f);
  const Diagnostics fine = write_image(im, dir_ / "fine.exr", {.layers = true});
  EXPECT_TRUE(fine.empty()) << format(fine);
  im.depth[n - 1] = -std::numeric_limits<float>::infinity();
  const Diagnostics errors = write_image(im, dir_ / "bad.exr", {.layers = true});
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].message, "refusing to write a non-finite value (-inf) in channel depth.Z at pixel (1999, 0)");
  EXPECT_FALSE(fs::exists(dir_ / "bad.exr"));
}

TEST_F(ImageIo, NonFiniteValueIsRefusedAndExistingFileIsUntouched) {
  const fs::path p = dir_ / "keep.png";
  { std::ofstream(p) << "precious"; }
  const Diagnostics errors = write_image(row({0.5f, std::numeric_limits<float>::quiet_NaN()}), p, {});
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].message, "refusing to write a non-finite value (nan) in channel R at pixel (1, 0)");
  std::ifstream in(p);
  std::string content;
  in >> content;
  EXPECT_EQ(content, "precious");
  EXPECT_EQ(files_in_dir(), 1u);
}

// An integer format stores +inf as its largest sample, as it does every value above 1: written,
// with one warning counting them and naming the first. NaN and -inf there, and +inf in a float
// format (which would store it), are refused as before, and a refusal leaves no file.
TEST_F(ImageIo, PlusInfinityClipsInIntegerFormatsWithOneWarning) {
  const float inf = std::numeric_limits<float>::infinity();
  const ImageLayers im = row({0.5f, inf, 2.0f, inf});
  for (const auto& [name, bits, levels] : {std::tuple{"a.png", 8, 255}, {"b.png", 16, 65535}, {"c.tif", 16, 65535}}) {
    Diagnostics warnings;
    const Diagnostics errors = write_image(im, dir_ / name, {.bits = bits, .warnings = &warnings});
    ASSERT_TRUE(errors.empty()) << name << ": " << format(errors);
    ASSERT_EQ(warnings.size(), 1u) << name;
    EXPECT_EQ(warnings[0].location, (dir_ / name).string());
    EXPECT_EQ(warnings[0].message, "6 colour values are +inf (the first: channel R of pixel (1, 0)), written as " +
                                       std::to_string(levels) +
                                       ", the largest sample, as every value above 1 is; a float output (.exr) "
                                       "refuses them")
        << name;
    const std::vector<int> values = read_ints(dir_ / name, levels);
    EXPECT_EQ(values[1], levels) << name;
    EXPECT_EQ(values[1], values[2]) << name << ": +inf is stored as 2 is";
    EXPECT_EQ(values[3], levels) << name;
  }
  EXPECT_TRUE(write_image(im, dir_ / "quiet.png", {}).empty()) << "no warnings asked for: still written";
  for (const auto& [name, bits, value, message] :
       {std::tuple{"nan.png", 8, std::numeric_limits<float>::quiet_NaN(), "(nan) in channel R at pixel (1, 0)"},
        {"minus.png", 16, -inf, "(-inf) in channel R at pixel (1, 0)"},
        {"float.exr", 0, inf, "(inf) in channel R at pixel (1, 0)"},
        {"half.exr", 16, inf, "(inf) in channel R at pixel (1, 0)"}}) {
    Diagnostics warnings;
    const Diagnostics errors = write_image(row({0.5f, value, inf}), dir_ / name, {.bits = bits, .warnings = &warnings});
    ASSERT_EQ(errors.size(), 1u) << name;
    EXPECT_EQ(errors[0].message, std::string("refusing to write a non-finite value ") + message) << name;
    EXPECT_TRUE(warnings.empty()) << name;
    EXPECT_FALSE(fs::exists(dir_ / name)) << name;
  }
}

TEST_F(ImageIo, UnwritableDirectoryGivesAnErrorAndNoFile) {
  const fs::path p = dir_ / "no" / "such" / "dir" / "x.png";
  const Diagnostics errors = write_image(row({0.5f}), p, {});
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].location, p.string());
  EXPECT_EQ(files_in_dir(), 0u);
}

TEST_F(ImageIo, SuccessfulWriteReplacesTheOldFileAndLeavesNoTemporary) {
  const fs::path p = dir_ / "r.png";
  { std::ofstream(p) << "old"; }
  ASSERT_TRUE(write_image(row({0.5f}), p, {.bits = 16}).empty());
  EXPECT_EQ(read_ints(p, 65535), (std::vector<int>{32768}));
  EXPECT_EQ(files_in_dir(), 1u);
}

TEST_F(ImageIo, UnknownExtensionIsAnError) {
  const Diagnostics errors = write_image(row({0.5f}), dir_ / "x.nosuchformat", {});
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(files_in_dir(), 0u);
}

// check_image_output refuses, before any pixel, what write_image would, with write_image's
// message; and accepts what it writes. check_image_encoding likewise for encode_image.
TEST_F(ImageIo, TheChecksBeforeARenderRefuseWhatTheWriteWould) {
  ImageLayers im = row({0.5f});
  im.ambient = im.diffuse = im.specular = im.normal = im.color;
  im.depth = im.id = {1.0f};
  const std::vector<std::pair<fs::path, WriteOptions>> refused = {
      {dir_ / "x.nosuchformat", {}},
      {dir_ / "noextension", {}},
      {dir_ / "l.png", {.layers = true}},
      {dir_ / "c.png", {.compression = "zip"}},
      {dir_ / "u.exr", {.compression = "nosuch"}},
      {dir_ / "b.png", {.bits = 12}},
      {dir_ / "f.exr", {.bits = 8}},
      {dir_ / "p.png", {.bits = 32}},  // PNG's writer would store uint8 (and JPEG's below)
      {dir_ / "j.jpg", {.bits = 16}},
      {dir_ / "no" / "x.png", {}},
  };
  for (const auto& [path, options] : refused) {
    const Diagnostics checked = check_image_output(path, options);
    const Diagnostics written = write_image(im, path, options);
    ASSERT_EQ(checked.size(), 1u) << path;
    ASSERT_EQ(written.size(), 1u) << path;
    EXPECT_EQ(checked[0].location, written[0].location);
    EXPECT_EQ(checked[0].message, written[0].message);
  }
  EXPECT_EQ(files_in_dir(), 0u);
  for (const auto& [path, options] : std::vector<std::pair<fs::path, WriteOptions>>{
           {dir_ / "a.png", {}}, {dir_ / "a.exr", {.layers = true}}, {dir_ / "h.exr", {.bits = 16, .compression = "zip"}}}) {
    EXPECT_TRUE(check_image_output(path, options).empty()) << path;
    EXPECT_TRUE(write_image(im, path, options).empty()) << path;
  }
  std::vector<unsigned char> bytes;
  for (const auto& [format, options] : std::vector<std::pair<std::string, WriteOptions>>{
           {"nosuchformat", {}}, {"png", {.layers = true}}, {".tif", {.compression = "zip"}}, {"png", {.bits = 32}}}) {
    const Diagnostics checked = check_image_encoding(format, options, "standard output");
    const Diagnostics encoded = encode_image(im, format, options, bytes, "standard output");
    ASSERT_EQ(checked.size(), 1u) << format;
    ASSERT_EQ(encoded.size(), 1u) << format;
    EXPECT_EQ(checked[0].message, encoded[0].message);
  }
  EXPECT_TRUE(check_image_encoding("png", {}, "standard output").empty());
}

// --layers with --bits 16: every channel half but depth and id, which stay float: object 2049
// and a depth of 1e6 read back exactly (in half they would be 2048 and inf).
TEST_F(ImageIo, HalfLayersKeepDepthAndIdInFloat) {
  ImageLayers im = row({0.1f});
  im.ambient = im.diffuse = im.specular = im.normal = im.color;
  im.depth = {1e6f};
  im.id = {2049.0f};
  const fs::path p = dir_ / "half.exr";
  ASSERT_TRUE(write_image(im, p, {.bits = 16, .layers = true}).empty());
  ImageData data;
  Diagnostics errors;
  ASSERT_TRUE(read_image(p, data, errors)) << format(errors);
  const auto value = [&](const std::string& name) {
    const auto it = std::find(data.channel_names.begin(), data.channel_names.end(), name);
    EXPECT_NE(it, data.channel_names.end()) << name;
    return data.pixels[static_cast<std::size_t>(it - data.channel_names.begin())];
  };
  EXPECT_EQ(value("id"), 2049.0f);
  EXPECT_EQ(value("depth.Z"), 1e6f);
  EXPECT_EQ(value("R"), 0.0999755859375f) << "the colour channels must still be half (0.1 rounded to 11 bits)";
}

}  // namespace
}  // namespace phong
