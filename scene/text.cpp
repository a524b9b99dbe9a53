#include "scene/text.h"

#include <charconv>

namespace phong {

std::string format_number(double x) {
  if (x == 0) x = 0;  // -0 and 0 read the same to a person; print both as "0"
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, x);  // shortest round trip
  return std::string(buffer, result.ptr);
}

std::string format_vec(const Vec3& v) {
  std::string out = "[";  // appended, not "[" + …: GCC 12 warns (-Wrestrict) on that falsely
  out += format_number(v.x);
  out += ", ";
  out += format_number(v.y);
  out += ", ";
  out += format_number(v.z);
  out += ']';
  return out;
}

}  // namespace phong
