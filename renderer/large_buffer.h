// Storage for the big per-pixel buffers (a 1080p RGB float layer is 24 MiB) and the BVH's
// arrays. Fresh memory is mapped one page at a time on first touch, and on the VMs this project
// runs on a 4 KiB page fault costs ~10 µs: filling one 1080p layer cost ~65 ms in faults alone,
// more than tracing a simple scene (docs/benchmarks.md). Allocations of 2 MiB or more are
// therefore mapped from the kernel on their own, aligned to 2 MiB and advised as transparent
// huge pages (Linux madvise(MADV_HUGEPAGE); a no-op where the kernel has THP disabled), which
// turns ~6000 faults into ~12; and unmapped when freed, so that their memory leaves the
// process at once (glibc's malloc keeps a freed block resident while anything above it in its
// heap is in use). Small ones use operator new, as do all under AddressSanitizer, so that it
// still sees every access past a buffer's end.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <new>
#include <type_traits>
#include <vector>

#include <sys/mman.h>

#include "scene/huge_pages.h"

namespace phong {

template <class T>
struct LargeBufferAllocator {
  using value_type = T;
  static constexpr std::size_t kHugePage = kHugePageBytes;

  // Big blocks mapped from the kernel (else from operator new, under AddressSanitizer).
#if defined(__SANITIZE_ADDRESS__)
  static constexpr bool kMapped = false;
#else
  static constexpr bool kMapped = true;
#endif

  LargeBufferAllocator() = default;
  template <class U>
  LargeBufferAllocator(const LargeBufferAllocator<U>&) noexcept {}

  T* allocate(std::size_t n) {
    // No object is larger than PTRDIFF_MAX bytes, rounded up to whole huge pages included.
    constexpr auto kMaxBytes = static_cast<std::size_t>(std::numeric_limits<std::ptrdiff_t>::max()) - 2 * kHugePage;
    if (n > kMaxBytes / sizeof(T)) throw std::bad_array_new_length();
    const std::size_t bytes = n * sizeof(T);
    if (bytes < kHugePage) return static_cast<T*>(::operator new(bytes, std::align_val_t{alignof(T)}));
    const std::size_t rounded = whole_huge_pages(bytes);
    void* p = nullptr;
    if constexpr (kMapped) {
      // One huge page more than needed, then the ends beyond a 2 MiB-aligned range unmapped.
      void* const mapped = ::mmap(nullptr, rounded + kHugePage, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
      if (mapped == MAP_FAILED) throw std::bad_alloc();
      auto* const first = static_cast<unsigned char*>(mapped);
      const std::size_t head = (kHugePage - reinterpret_cast<std::uintptr_t>(first) % kHugePage) % kHugePage;
      if (head > 0) ::munmap(first, head);
      ::munmap(first + head + rounded, kHugePage - head);
      p = first + head;
    } else {
      p = ::operator new(rounded, std::align_val_t{kHugePage});
    }
    advise_huge_pages(p, rounded);  // advice only: failure leaves ordinary pages
    return static_cast<T*>(p);
  }

  void deallocate(T* p, std::size_t n) noexcept {
    const std::size_t bytes = n * sizeof(T);
    if (bytes < kHugePage) {
      ::operator delete(p, std::align_val_t{alignof(T)});
    } else if constexpr (kMapped) {
      ::munmap(p, whole_huge_pages(bytes));
    } else {
      ::operator delete(p, std::align_val_t{kHugePage});
    }
  }

  static constexpr std::size_t whole_huge_pages(std::size_t bytes) {
    return (bytes + kHugePage - 1) / kHugePage * kHugePage;
  }

  template <class U>
  bool operator==(const LargeBufferAllocator<U>&) const noexcept {
    return true;
  }
};

// Hands the whole 2 MiB pages inside v[first, first + count) back to the system while v stays
// allocated: what they held is gone (they read as zeros if touched again). For a big buffer
// whose contents are no longer needed but which cannot be freed yet. Huge pages whole, since
// handing back part of one makes the kernel split it first (measured: +8 % on a BVH build). A
// no-op for a buffer the allocator did not map (below 2 MiB, or under AddressSanitizer).
template <class T>
void release_pages(const std::vector<T, LargeBufferAllocator<T>>& v, std::size_t first, std::size_t count) {
  if (!LargeBufferAllocator<T>::kMapped || v.capacity() * sizeof(T) < kHugePageBytes) return;
  constexpr std::uintptr_t page = kHugePageBytes;
  const auto address = reinterpret_cast<std::uintptr_t>(v.data() + first);
  const std::uintptr_t begin = (address + page - 1) & ~(page - 1);
  const std::uintptr_t end = (address + count * sizeof(T)) & ~(page - 1);
  if (end > begin) ::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_DONTNEED);
}

// Hands back the unused part of the huge page v's last element falls in, where most of it is
// unused: a buffer reserved for more than it came to hold (a BVH's nodes, reserved for the most
// a tree can have, fill about 0.4 of it) had that whole 2 MiB page made resident by its first
// write there. The part in use is copied aside, the whole huge page dropped (dropping only the
// unused part would split it, and the kernel keeps a split page whole until memory runs short),
// the page kept to ordinary 4 KiB pages and the copy written back. Contents are unchanged; a
// no-op for a buffer the allocator did not map, or whose last huge page is half full or more.
template <class T>
void release_unused_tail(std::vector<T, LargeBufferAllocator<T>>& v) {
  static_assert(std::is_trivially_copyable_v<T>, "the part in use is copied as bytes");
  constexpr std::size_t kHuge = kHugePageBytes;
  if (!LargeBufferAllocator<T>::kMapped || v.capacity() * sizeof(T) < kHuge) return;
  auto* const data = reinterpret_cast<unsigned char*>(v.data());  // on a huge page boundary
  const std::size_t used = v.size() * sizeof(T);
  unsigned char* const last = data + used / kHuge * kHuge;
  const std::size_t kept = used % kHuge;
  if (kept == 0 || kept >= kHuge / 2) return;
  const std::vector<unsigned char> copy(last, last + kept);
  if (::madvise(last, kHuge, MADV_NOHUGEPAGE) != 0) return;  // advice only: nothing changed
  ::madvise(last, kHuge, MADV_DONTNEED);
  std::memcpy(last, copy.data(), kept);
}

// A float image layer (or any big float array).
using FloatBuffer = std::vector<float, LargeBufferAllocator<float>>;

}  // namespace phong
