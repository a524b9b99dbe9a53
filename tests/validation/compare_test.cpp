// The comparison primitives the harness relies on: error statistics in LSB, masks, threshold
// counts, and the box filter of the sample grid.
#include <gtest/gtest.h>

#include "image/compare.h"

namespace phong {
namespace {

constexpr double kLsb = 1.0 / 65535.0;

ImageData grey(int w, int h, float v) {
  ImageData d;
  d.width = w;
  d.height = h;
  d.channels = 3;
  d.pixels.assign(static_cast<std::size_t>(w * h * 3), v);
  return d;
}

TEST(Compare, ReportsMaxErrorItsPixelAndThresholdCounts) {
  ImageData a = grey(4, 3, 0.5f), b = a;
  b.pixels[(2 * 4 + 1) * 3 + 2] += static_cast<float>(3 * kLsb);  // pixel (1, 2), blue: +3 LSB
  b.pixels[0] += static_cast<float>(0.75 * kLsb);                  // pixel (0, 0), red: +0.75 LSB
  const double thresholds[] = {0.5, 1, 2, 4};
  const ErrorStats s = compare_images(a, b, {}, kLsb, thresholds);
  EXPECT_NEAR(s.max, 3.0, 1e-3);
  EXPECT_EQ(s.max_x, 1);
  EXPECT_EQ(s.max_y, 2);
  EXPECT_EQ(s.max_channel, 2);
  ASSERT_EQ(s.over.size(), 4u);
  EXPECT_EQ(s.over[0].pixels, 2);  // > 0.5 LSB: both
  EXPECT_EQ(s.over[1].pixels, 1);  // > 1: the 3-LSB pixel
  EXPECT_EQ(s.over[3].pixels, 0);  // > 4: none
  // Mean over 12 pixels × 3 channels: (3 + 0.75)/36 LSB.
  EXPECT_NEAR(s.mean, 3.75 / 36, 1e-3);
}

TEST(Compare, MaskedPixelsAreLeftOutAndStatisticsCoverTheRest) {
  ImageData a = grey(2, 1, 0.5f), b = a;
  b.pixels[0] = 1.0f;  // pixel 0 differs hugely
  b.pixels[3] += static_cast<float>(kLsb);  // pixel 1: 1 LSB in red
  const std::vector<std::uint8_t> mask = {0, 1};
  const ErrorStats s = compare_images(a, b, mask, kLsb, {});
  EXPECT_EQ(s.pixels, 1);
  EXPECT_NEAR(s.max, 1.0, 1e-3);
  EXPECT_EQ(s.max_x, 1);
  EXPECT_NEAR(s.mean, 1.0 / 3, 1e-3);  // one kept pixel, 3 channels, one of them 1 LSB off
}

TEST(Compare, BoxDownsampleAveragesEachBlockEqually) {
  ImageData fine = grey(4, 2, 0.0f);
  // Block (0,0) of a 2× downsample holds fine pixels (0,0), (1,0), (0,1), (1,1).
  const float v[] = {0.1f, 0.2f, 0.3f, 0.6f};
  const int px[][2] = {{0, 0}, {1, 0}, {0, 1}, {1, 1}};
  for (int k = 0; k < 4; ++k)
    for (int c = 0; c < 3; ++c) fine.pixels[static_cast<std::size_t>((px[k][1] * 4 + px[k][0]) * 3 + c)] = v[k];
  const ImageData coarse = box_downsample(fine, 2);
  ASSERT_EQ(coarse.width, 2);
  ASSERT_EQ(coarse.height, 1);
  EXPECT_NEAR(coarse.pixels[0], 0.3, 1e-7);  // (0.1 + 0.2 + 0.3 + 0.6)/4
  EXPECT_EQ(coarse.pixels[3], 0.0f);
}

}  // namespace
}  // namespace phong
