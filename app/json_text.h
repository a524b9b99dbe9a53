// A small JSON tree and its writer, for the command line's --json outputs (explain, render
// --stats --json). Numbers are written as the shortest text that reads back as the same double
// (std::to_chars), non-finite numbers as null. (The libraries' own JSON, the loader's and the
// reports', goes through nlohmann-json, which the executable does not link.)
#pragma once

#include <cstddef>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace phong::json_text {

struct Json {
  using Array = std::vector<Json>;
  using Object = std::vector<std::pair<std::string, Json>>;
  std::variant<std::nullptr_t, bool, long long, double, std::string, Array, Object> v;

  Json() : v(nullptr) {}
  Json(std::nullptr_t) : v(nullptr) {}
  Json(bool b) : v(b) {}
  Json(int i) : v(static_cast<long long>(i)) {}
  Json(long long i) : v(i) {}
  Json(std::size_t i) : v(static_cast<long long>(i)) {}
  Json(double d) : v(d) {}
  Json(float f) : v(static_cast<double>(f)) {}
  Json(const char* s) : v(std::string(s)) {}
  Json(std::string s) : v(std::move(s)) {}
  Json(Array a) : v(std::move(a)) {}
  Json(Object o) : v(std::move(o)) {}
};

// Indented, one member per line (arrays of scalars on one line); or, `compact`, all on one line.
std::string to_text(const Json& j, bool compact = false);

}  // namespace phong::json_text
