// Four doubles in one register and their lane masks (GCC/Clang vector extensions), for code
// compiled for AVX2 (renderer/simd.h; in SSE2 code they would be two halves). Each lane's
// operation is the IEEE one of a lone double (this project never compiles with FMA
// contraction), so code written once for `double` and for Lanes4 gives each lane the bits the
// double gives.
#pragma once

namespace phong {

using Lanes4 = double __attribute__((vector_size(32)));
using LaneMask4 = decltype(Lanes4{} < Lanes4{});  // all ones where true
inline constexpr int kLanes4 = 4;

// The mask a comparison of T gives: bool for a double.
template <class T>
using MaskOf = decltype(T{} < T{});

// A mask's operations, for code written once for a double and for lanes. Always inline, as all
// code on lanes is: no call passes lanes, so SSE2 code's calling convention for 32-byte vectors
// (GCC's -Wpsabi note, turned off in CMakeLists.txt) never applies.
[[gnu::always_inline]] inline bool none_of(bool m) { return !m; }
[[gnu::always_inline]] inline bool none_of(LaneMask4 m) { return (m[0] | m[1] | m[2] | m[3]) == 0; }
[[gnu::always_inline]] inline bool lanes_not(bool m) { return !m; }
[[gnu::always_inline]] inline LaneMask4 lanes_not(LaneMask4 m) { return ~m; }

}  // namespace phong
