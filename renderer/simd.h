// What the CPU running the renderer has, for the code compiled beside the portable SSE2 path
// with `[[gnu::target("avx2")]]` (renderer/trace.cpp's packet walks, render.cpp's camera rays). AVX2 alone, never FMA:
// such code does the same IEEE operations, so it gives the same bits, only sooner.
#pragma once

namespace phong {

inline bool cpu_has_avx2() {
  static const bool has = __builtin_cpu_supports("avx2");
  return has;
}

}  // namespace phong
