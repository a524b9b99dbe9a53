// The allocator behind the image layers and the BVH (renderer/large_buffer.h): an allocation of
// 2 MiB or more starts on a 2 MiB boundary (where the kernel can back it with transparent huge
// pages), a smaller one is aligned as its type requires, and contents behave as a std::vector's.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <new>
#include <numeric>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <unistd.h>

#include "renderer/bvh.h"
#include "renderer/large_buffer.h"

namespace phong {
namespace {

// The boundary large_buffer.h promises, written out here rather than taken from the header.
constexpr std::size_t kTwoMiB = std::size_t{2} << 20;

std::uintptr_t address_of(const void* p) { return reinterpret_cast<std::uintptr_t>(p); }

TEST(LargeBuffer, HugePageSizeIsTwoMebibytes) {
  EXPECT_EQ(LargeBufferAllocator<float>::kHugePage, kTwoMiB);
  EXPECT_EQ(kHugePageBytes, kTwoMiB);
}

// Element counts whose byte size is exactly 2 MiB, just above it, a few huge pages and an odd
// number of them, and a 1080p RGB float layer (24 MiB): all big, so all on a 2 MiB boundary.
template <class T>
std::vector<std::size_t> big_counts() {
  const std::size_t at_threshold = (kTwoMiB + sizeof(T) - 1) / sizeof(T);  // first count ≥ 2 MiB
  return {at_threshold, at_threshold + 1, 3 * kTwoMiB / sizeof(T) + 7, 1920u * 1080u * 3u * sizeof(float) / sizeof(T)};
}

template <class T>
void expect_big_allocations_on_huge_page_boundaries(const char* type) {
  LargeBufferAllocator<T> allocator;
  std::vector<std::pair<T*, std::size_t>> held;  // all alive at once, so none reuses another's block
  for (const std::size_t n : big_counts<T>()) {
    ASSERT_GE(n * sizeof(T), kTwoMiB);
    T* p = allocator.allocate(n);
    held.emplace_back(p, n);
    EXPECT_EQ(address_of(p) % kTwoMiB, 0u) << type << " × " << n << " (" << n * sizeof(T) << " bytes)";
    // The whole range is usable (the sanitizer build would catch an overrun).
    reinterpret_cast<unsigned char*>(p)[0] = 1;
    reinterpret_cast<unsigned char*>(p)[n * sizeof(T) - 1] = 1;
  }
  for (const auto& [p, n] : held) allocator.deallocate(p, n);
}

TEST(LargeBuffer, AllocationsOfTwoMebibytesOrMoreStartOnATwoMebibyteBoundary) {
  expect_big_allocations_on_huge_page_boundaries<float>("float");
  expect_big_allocations_on_huge_page_boundaries<std::uint8_t>("uint8_t");
  expect_big_allocations_on_huge_page_boundaries<std::int32_t>("int32_t");
  expect_big_allocations_on_huge_page_boundaries<BvhNode>("BvhNode");
}

// A type whose alignment exceeds what plain operator new gives (16 bytes on x86-64 glibc).
struct alignas(256) OverAligned {
  unsigned char bytes[256];
};

// A count whose bytes, rounded up to whole huge pages, would exceed the largest object
// (PTRDIFF_MAX bytes) or wrap around is refused, never rounded into a small allocation.
TEST(LargeBuffer, ImpossibleSizesAreRefused) {
  LargeBufferAllocator<float> allocator;
  const auto max_bytes = static_cast<std::size_t>(std::numeric_limits<std::ptrdiff_t>::max());
  for (const std::size_t n : {static_cast<std::size_t>(-1), static_cast<std::size_t>(-1) / sizeof(float),
                              max_bytes / sizeof(float), (max_bytes - kTwoMiB) / sizeof(float) + 1})
    EXPECT_THROW((void)allocator.allocate(n), std::bad_array_new_length) << n;
}

TEST(LargeBuffer, SmallAllocationsAreAlignedAsTheirTypeRequires) {
  // Below 2 MiB the allocator promises the type's own alignment (operator new with
  // align_val_t{alignof(T)}): for an over-aligned type that is more than malloc's 16 bytes, so
  // the check below fails for an allocator that forgets it (16 allocations alive at once:
  // malloc would have to land on 256-byte boundaries by chance every time).
  LargeBufferAllocator<OverAligned> allocator;
  std::vector<std::pair<OverAligned*, std::size_t>> held;
  for (const std::size_t n : {std::size_t{1}, std::size_t{3}, std::size_t{100}, kTwoMiB / sizeof(OverAligned) - 1}) {
    for (int copy = 0; copy < 4; ++copy) {
      ASSERT_LT(n * sizeof(OverAligned), kTwoMiB);
      OverAligned* p = allocator.allocate(n);
      held.emplace_back(p, n);
      EXPECT_EQ(address_of(p) % alignof(OverAligned), 0u) << n << " elements of 256 bytes";
    }
  }
  for (const auto& [p, n] : held) allocator.deallocate(p, n);
}

TEST(LargeBuffer, GrowingPastTwoMebibytesKeepsTheContentsAndMovesToABoundary) {
  FloatBuffer v;
  for (int i = 0; i < 1'000'000; ++i) v.push_back(static_cast<float>(i));  // crosses 2 MiB while growing
  ASSERT_EQ(v.size(), 1'000'000u);
  EXPECT_EQ(address_of(v.data()) % kTwoMiB, 0u);  // 4 MB of floats: big
  const double sum = std::accumulate(v.begin(), v.end(), 0.0);
  EXPECT_EQ(sum, 999'999.0 * 1'000'000.0 / 2);  // 0 + 1 + … + 999 999, exact in double
  FloatBuffer copy = v;  // copies allocate through the same allocator
  EXPECT_EQ(copy, v);
  EXPECT_EQ(address_of(copy.data()) % kTwoMiB, 0u);
}

TEST(LargeBuffer, AFilledLayerHoldsItsValueEverywhere) {
  const FloatBuffer layer(1920 * 1080 * 3, 0.5f);  // 24 MiB, the size of a 1080p RGB layer
  EXPECT_EQ(address_of(layer.data()) % kTwoMiB, 0u);
  EXPECT_EQ(std::count(layer.begin(), layer.end(), 0.5f), static_cast<std::ptrdiff_t>(layer.size()));
}

// The process's resident memory, from /proc/self/statm (its second field, in pages).
std::size_t resident_bytes() {
  std::ifstream statm("/proc/self/statm");
  std::size_t size = 0, resident = 0;
  statm >> size >> resident;
  return resident * static_cast<std::size_t>(::sysconf(_SC_PAGESIZE));
}

// A big buffer's memory leaves the process when it is freed, wherever it lies. glibc's malloc
// keeps a freed block resident below the top of its heap, and serves blocks up to 32 MiB from
// the heap once a block that size has been freed (its sliding mmap threshold): a render meets
// both (render_plan.cpp's leaf-order copy held 21 MB for the rest of a 1.3 M-triangle render).
// So this raises the threshold as a render does, then frees a layer-sized buffer; through
// operator new, nothing is returned.
TEST(LargeBuffer, AFreedBigBufferLeavesTheResidentSetAtOnce) {
  if (!LargeBufferAllocator<float>::kMapped) GTEST_SKIP() << "under AddressSanitizer big buffers come from operator new";
  void* volatile raise = std::malloc(std::size_t{30} << 20);
  std::free(raise);
  constexpr std::size_t kBytes = std::size_t{24} << 20;
  LargeBufferAllocator<unsigned char> allocator;
  unsigned char* const buffer = allocator.allocate(kBytes);
  const std::vector<int> after(300'000, 1);  // allocated after it, and kept
  std::fill(buffer, buffer + kBytes, static_cast<unsigned char>(1));
  const std::size_t filled = resident_bytes();
  allocator.deallocate(buffer, kBytes);
  const std::size_t freed = resident_bytes();
  ASSERT_GT(filled, freed);
  EXPECT_GE(filled - freed, kBytes / 10 * 9) << "resident " << filled << " bytes filled, " << freed << " freed";
  EXPECT_EQ(after.back(), 1);
}

// The anonymous huge pages of the mapping that holds p, from /proc/self/smaps (bytes).
std::size_t anon_huge_bytes_at(const void* p) {
  std::ifstream smaps("/proc/self/smaps");
  std::string line;
  bool inside = false;
  while (std::getline(smaps, line)) {
    std::uintptr_t begin = 0, end = 0;
    char dash = 0;
    std::istringstream head(line);
    if (head >> std::hex >> begin >> dash >> end && dash == '-') {
      inside = begin <= address_of(p) && address_of(p) < end;
    } else if (inside && line.rfind("AnonHugePages:", 0) == 0) {
      return std::stoul(line.substr(14)) << 10;
    }
  }
  return 0;
}

// A buffer reserved for more than it holds (as a BVH's nodes are) gives back the huge page its
// last element falls in, but for the 4 KiB pages that element's part of it needs: here 2 MiB +
// 40 KiB in use of 8 MiB reserved, so 2 MiB - 40 KiB leaves the resident set, where the huge
// page was granted, less the pages of the copy made aside (freed, but kept by malloc): at least
// 3/4 of 2 MiB here. The contents stay, and the buffer still grows as a vector does.
TEST(LargeBuffer, TheUnusedPartOfTheLastHugePageLeavesTheResidentSet) {
  using Words = std::vector<std::uint32_t, LargeBufferAllocator<std::uint32_t>>;
  constexpr std::size_t kUsed = (kTwoMiB + (40 << 10)) / sizeof(std::uint32_t);
  Words v;
  v.reserve(4 * kTwoMiB / sizeof(std::uint32_t));
  for (std::size_t i = 0; i < kUsed; ++i) v.push_back(static_cast<std::uint32_t>(i * 2654435761u));
  const void* const last = v.data() + kTwoMiB / sizeof(std::uint32_t);
  const bool huge = LargeBufferAllocator<std::uint32_t>::kMapped && anon_huge_bytes_at(last) >= 2 * kTwoMiB;
  const std::size_t before = resident_bytes();
  release_unused_tail(v);
  const std::size_t after = resident_bytes();
  ASSERT_EQ(v.size(), kUsed);
  for (std::size_t i = 0; i < kUsed; ++i) ASSERT_EQ(v[i], static_cast<std::uint32_t>(i * 2654435761u)) << i;
  v.push_back(7);
  EXPECT_EQ(v.back(), 7u);
  if (!huge) GTEST_SKIP() << "the kernel granted no huge pages here (contents checked)";
  ASSERT_GT(before, after);
  EXPECT_GE(before - after, kTwoMiB / 4 * 3) << "resident " << before << " bytes before, " << after << " after";
}

// Where the last huge page is half used or more, or the buffer ends on a huge page's end,
// nothing moves: handing back less than 1 MiB is not worth up to 256 page faults.
TEST(LargeBuffer, AHalfUsedLastHugePageStays) {
  using Words = std::vector<std::uint32_t, LargeBufferAllocator<std::uint32_t>>;
  for (const std::size_t used : {kTwoMiB + kTwoMiB / 2, 2 * kTwoMiB}) {
    Words v;
    v.reserve(4 * kTwoMiB / sizeof(std::uint32_t));
    v.resize(used / sizeof(std::uint32_t), 5u);
    const std::size_t before = resident_bytes();
    release_unused_tail(v);
    const std::size_t after = resident_bytes();
    EXPECT_EQ(std::count(v.begin(), v.end(), 5u), static_cast<std::ptrdiff_t>(v.size())) << used;
    EXPECT_LT(before - std::min(before, after), std::size_t{64} << 10) << used << " bytes used";
  }
}

}  // namespace
}  // namespace phong
