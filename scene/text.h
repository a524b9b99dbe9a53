// The one human-readable number formatter: what messages, reports and the loader print for a
// double. (The POV-Ray exporter's SDL numbers are a different thing, with their own function.)
#pragma once

#include <string>

#include "scene/scene.h"

namespace phong {

// The shortest text that reads back as the same double (std::to_chars), with "-0" printed as
// "0": 0.1 → "0.1", 1e300 → "1e+300", 2 → "2".
std::string format_number(double x);

// "[x, y, z]", each by format_number.
std::string format_vec(const Vec3& v);

}  // namespace phong
