// Storage for the big per-pixel buffers (a 1080p RGB float layer is 24 MiB). Fresh memory is
// mapped one page at a time on first touch, and on the VMs this project runs on a 4 KiB page
// fault costs ~10 µs: filling one 1080p layer cost ~65 ms in faults alone, more than tracing
// a simple scene (docs/benchmarks.md). Allocations of 2 MiB or more are therefore aligned to
// 2 MiB and advised as transparent huge pages (Linux madvise(MADV_HUGEPAGE); a no-op where the
// kernel has THP disabled), which turns ~6000 faults into ~12. Small ones use operator new.
#pragma once

#include <cstddef>
#include <limits>
#include <new>
#include <vector>

#include "scene/huge_pages.h"

namespace phong {

template <class T>
struct LargeBufferAllocator {
  using value_type = T;
  static constexpr std::size_t kHugePage = kHugePageBytes;

  LargeBufferAllocator() = default;
  template <class U>
  LargeBufferAllocator(const LargeBufferAllocator<U>&) noexcept {}

  T* allocate(std::size_t n) {
    // No object is larger than PTRDIFF_MAX bytes, rounded up to whole huge pages included.
    constexpr auto kMaxBytes = static_cast<std::size_t>(std::numeric_limits<std::ptrdiff_t>::max()) - kHugePage;
    if (n > kMaxBytes / sizeof(T)) throw std::bad_array_new_length();
    const std::size_t bytes = n * sizeof(T);
    if (bytes < kHugePage) return static_cast<T*>(::operator new(bytes, std::align_val_t{alignof(T)}));
    const std::size_t rounded = (bytes + kHugePage - 1) / kHugePage * kHugePage;
    void* p = ::operator new(rounded, std::align_val_t{kHugePage});
    advise_huge_pages(p, rounded);  // advice only: failure leaves ordinary pages
    return static_cast<T*>(p);
  }

  void deallocate(T* p, std::size_t n) noexcept {
    const std::size_t bytes = n * sizeof(T);
    if (bytes < kHugePage) {
      ::operator delete(p, std::align_val_t{alignof(T)});
    } else {
      ::operator delete(p, std::align_val_t{kHugePage});
    }
  }

  template <class U>
  bool operator==(const LargeBufferAllocator<U>&) const noexcept {
    return true;
  }
};

// A float image layer (or any big float array).
using FloatBuffer = std::vector<float, LargeBufferAllocator<float>>;

}  // namespace phong
