// The sRGB transfer curve (IEC 61966-2-1), as compare and the diagnosis read and write 8-bit
// sRGB values (internal to phong_validation).
#pragma once

#include <algorithm>
#include <cmath>

namespace phong {

// Linear → encoded; negative values as 0, values above 1 on the curve's continuation.
inline double srgb_encode(double v) {
  v = std::max(v, 0.0);
  return v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1.0 / 2.4) - 0.055;
}

// Encoded → linear.
inline double srgb_decode(double v) { return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4); }

}  // namespace phong
