// Four doubles in one register and their lane masks (GCC/Clang vector extensions), for code
// compiled for AVX2 (renderer/simd.h; in SSE2 code they would be two halves). Each lane's
// operation is the IEEE one of a lone double (this project never compiles with FMA
// contraction), so code written once for `double` and for Lanes4 gives each lane the bits the
// double gives.
#pragma once

#include <cmath>

namespace phong {

// Two doubles (SSE2, every x86-64) and four.
using Lanes2 = double __attribute__((vector_size(16)));
using Lanes4 = double __attribute__((vector_size(32)));
using LaneMask4 = decltype(Lanes4{} < Lanes4{});  // all ones where true
inline constexpr int kLanes4 = 4;

// The mask a comparison of T gives: bool for a double.
template <class T>
using MaskOf = decltype(T{} < T{});

// A mask's operations, for code written once for a double and for lanes. Always inline, as all
// code on lanes is: no call passes lanes, so SSE2 code's calling convention for 32-byte vectors
// (GCC's -Wpsabi note, turned off in CMakeLists.txt) never applies. The two tests of lanes are
// the exception: they are AVX2 code (one instruction each, vptest and vmovmskpd, where GCC
// made lane-by-lane extracts of portable code), for the AVX2 code that alone uses Lanes4, and
// not always_inline, since GCC refuses to inline AVX2 code into a template (compiled for no
// target of its own) before the template is inlined into its AVX2 caller. It inlines them
// there, so no call passes lanes either (no walk or shading calls them: checked with objdump).
[[gnu::always_inline]] inline bool none_of(bool m) { return !m; }
[[gnu::target("avx2")]] inline bool none_of(LaneMask4 m) {
  using Bits = long long __attribute__((vector_size(32)));
  return __builtin_ia32_ptestz256(Bits(m), Bits(m));
}
// Bit l set where lane l of the mask is.
[[gnu::target("avx2")]] inline unsigned lane_bits(LaneMask4 m) {
  return static_cast<unsigned>(__builtin_ia32_movmskpd256(Lanes4(m)));
}
[[gnu::always_inline]] inline bool lanes_not(bool m) { return !m; }
[[gnu::always_inline]] inline LaneMask4 lanes_not(LaneMask4 m) { return ~m; }

// Lanes from v[0 … width−1], made in registers (from memory, a vector read back from the
// narrow stores that wrote it stalls the load).
template <class L>
[[gnu::always_inline]] inline L lanes_of(const double* v) {
  if constexpr (sizeof(L) == sizeof(Lanes2)) return L{v[0], v[1]};
  else return L{v[0], v[1], v[2], v[3]};
}
// Lane i of a value of lanes, or the double itself; and the correctly rounded square root of
// each lane (the instruction std::sqrt compiles to, a lane at a time).
[[gnu::always_inline]] inline double lane(double v, int) { return v; }
[[gnu::always_inline]] inline double lane(Lanes2 v, int i) { return v[i]; }
[[gnu::always_inline]] inline double lane(Lanes4 v, int i) { return v[i]; }
[[gnu::always_inline]] inline double lanes_sqrt(double v) { return std::sqrt(v); }
// Written a lane at a time (a target's builtin would not inline into the templates that call
// it): with -fno-math-errno (renderer/CMakeLists.txt, for render.cpp) GCC makes them one
// instruction.
[[gnu::always_inline]] inline Lanes2 lanes_sqrt(Lanes2 v) { return Lanes2{std::sqrt(v[0]), std::sqrt(v[1])}; }
[[gnu::always_inline]] inline Lanes4 lanes_sqrt(Lanes4 v) {
  return Lanes4{std::sqrt(v[0]), std::sqrt(v[1]), std::sqrt(v[2]), std::sqrt(v[3])};
}

}  // namespace phong
