// Fresh memory is mapped one 4 KiB page at a time on first touch, and on the VMs this project
// runs on such a fault costs ~10 µs: writing 100 MB of fresh memory took 250 ms, against 6–9 ms
// in 2 MiB transparent huge pages (docs/benchmarks.md). These helpers ask the kernel for huge
// pages (madvise(MADV_HUGEPAGE)) for big arrays before anything is written to them. Advice
// only: contents and behaviour are the same where the kernel ignores it. Used by the OBJ
// loader and the render plan; renderer/large_buffer.h is the allocator form of the same.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include <sys/mman.h>

namespace phong {

inline constexpr std::size_t kHugePageBytes = std::size_t{2} << 20;

// Advises the whole 4 KiB pages inside [data, data + bytes), if that is as big as a huge page
// (the pages belong to this buffer alone; the kernel uses huge pages for the 2 MiB-aligned
// blocks they cover).
inline void advise_huge_pages(const void* data, std::size_t bytes) {
  if (bytes < kHugePageBytes) return;
  constexpr std::uintptr_t page = 4096;
  const auto address = reinterpret_cast<std::uintptr_t>(data);
  const std::uintptr_t begin = (address + page - 1) & ~(page - 1);
  const std::uintptr_t end = (address + bytes) & ~(page - 1);
  if (end > begin) ::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
}

// Reserves room for n elements in an empty vector and advises it before it is written.
template <class T, class A>
void reserve_huge(std::vector<T, A>& v, std::size_t n) {
  v.reserve(n);
  advise_huge_pages(v.data(), v.capacity() * sizeof(T));
}

}  // namespace phong
