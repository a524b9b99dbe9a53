// The allocator behind the image layers: big buffers on 2 MiB boundaries (where the kernel can
// back them with transparent huge pages), small ones as usual, contents as a std::vector's.
#include <cstdint>
#include <numeric>

#include <gtest/gtest.h>

#include "renderer/large_buffer.h"

namespace phong {
namespace {

constexpr std::uintptr_t kHugePage = std::uintptr_t{2} << 20;

TEST(LargeBuffer, BigBuffersStartOnAHugePageBoundary) {
  FloatBuffer layer(1920 * 1080 * 3, 0.5f);  // 24 MiB, the size of a 1080p RGB layer
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(layer.data()) % kHugePage, 0u);
  EXPECT_EQ(layer.front(), 0.5f);
  EXPECT_EQ(layer.back(), 0.5f);
}

TEST(LargeBuffer, SmallBuffersAndGrowthKeepTheirContents) {
  FloatBuffer v;
  for (int i = 0; i < 1'000'000; ++i) v.push_back(static_cast<float>(i));  // crosses 2 MiB while growing
  ASSERT_EQ(v.size(), 1'000'000u);
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(v.data()) % kHugePage, 0u);  // 4 MB: big
  double sum = std::accumulate(v.begin(), v.end(), 0.0);
  EXPECT_EQ(sum, 999'999.0 * 1'000'000.0 / 2);  // 0 + 1 + … + 999 999, exact in double
  FloatBuffer small(10, 1.0f);
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(small.data()) % alignof(float), 0u);
  FloatBuffer copy = v;  // copies allocate through the same allocator
  EXPECT_EQ(copy, v);
}

}  // namespace
}  // namespace phong
