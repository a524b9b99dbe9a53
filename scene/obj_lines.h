// The line-level reading both OBJ parsers share (internal to phong_scene): lines split as
// tinyobjloader splits them, so that line numbers agree with its messages; tokens split at
// blanks; coordinates read correctly rounded.
#pragma once

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

namespace phong::obj_detail {

constexpr bool is_blank(char c) {
  return c == ' ' || c == '\t';
}

// Splits at " \t" like tinyobjloader's tokeniser.
inline std::vector<std::string_view> split_blanks(std::string_view s) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && is_blank(s[i])) ++i;
    const std::size_t start = i;
    while (i < s.size() && !is_blank(s[i])) ++i;
    if (i > start) out.push_back(s.substr(start, i - start));
  }
  return out;
}

// The index of the first `c` at or after `from`, or text.size().
inline std::size_t find_char(std::string_view text, char c, std::size_t from) {
  if (from >= text.size()) return text.size();  // (an empty view's data() may be null)
  const void* found = std::memchr(text.data() + from, c, text.size() - from);
  return found ? static_cast<std::size_t>(static_cast<const char*>(found) - text.data())
               : text.size();
}

// Calls f(line_number, line) for each line, ending lines at "\n", "\r\n" or "\r" exactly as
// tinyobjloader's safeGetline does, so that line numbers agree with its messages. The next
// '\n' and the next '\r' are found by memchr (many times faster than a loop over the
// characters) and each is searched for again only once passed, so the text is scanned once
// for each even where one of them never occurs.
template <class F>
inline void for_each_line(std::string_view text, F&& f) {
  std::size_t line_number = 0;
  std::size_t i = 0;
  std::size_t next_newline = find_char(text, '\n', 0);
  std::size_t next_return = find_char(text, '\r', 0);
  while (i < text.size()) {
    if (next_newline < i) next_newline = find_char(text, '\n', i);
    if (next_return < i) next_return = find_char(text, '\r', i);
    const std::size_t start = i;
    i = std::min(next_newline, next_return);
    const std::string_view line = text.substr(start, i - start);
    if (i < text.size()) {
      if (text[i] == '\r' && i + 1 < text.size() && text[i + 1] == '\n') ++i;
      ++i;
    }
    ++line_number;
    if (!f(line_number, line)) return;
  }
}

inline std::string_view find_line(std::string_view text, std::size_t wanted) {
  std::string_view found;
  for_each_line(text, [&](std::size_t number, std::string_view line) {
    if (number != wanted) return true;
    found = line;
    return false;
  });
  return found;
}

inline std::string quoted(std::string_view token) {
  std::string out;
  out.reserve(token.size() + 2);
  out += '"';
  out += token;
  out += '"';
  return out;
}

// Parses one coordinate; on failure returns the reason.
inline std::optional<std::string> parse_coordinate(std::string_view token, double& out) {
  std::string_view digits = token;
  if (digits.size() > 1 && digits[0] == '+') digits.remove_prefix(1);  // from_chars rejects '+'
  const char* end = digits.data() + digits.size();
  const auto [stop, ec] = std::from_chars(digits.data(), end, out);
  if (ec == std::errc::result_out_of_range) {
    // from_chars leaves `out` alone here; strtod tells overflow (±HUGE_VAL) from underflow.
    const std::string copy(digits);
    out = std::strtod(copy.c_str(), nullptr);
  } else if (ec != std::errc() || stop != end) {
    return quoted(token) + " is not a number";
  }
  if (!std::isfinite(out)) return quoted(token) + " is not a finite number";
  return std::nullopt;
}

}  // namespace phong::obj_detail
