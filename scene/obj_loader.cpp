// OBJ → Mesh, by two parsers that end in the same mesh construction (see obj_loader.h).
//
// The fast parser reads, in one pass, the lines nearly every file is made of: "v"/"vn" with
// plain numbers, "f" with plain indices, and lines that carry nothing for a mesh (comments,
// "vt", groups, materials). It gives up at anything else and at anything that would be an
// error, and the general parser reads the file again: a first pass of our own reads the "v"
// and "vn" numbers exactly (tinyobjloader's number parser is not correctly rounded and silently
// turns "nan" or "1.0abc" into 0), checks every face has at least 3 corners (tinyobjloader drops
// smaller faces with a warning), and counts each face's corners (tinyobjloader keeps the count
// in a byte, so a face of more than 255 corners would be garbled); then tinyobjloader reads the
// faces. So every message comes from the general parser, and the fast one only has to read
// well-formed files exactly as it does.
//
// Large arrays are offered to the kernel as huge pages before they are first written: on the
// VMs this runs on, a 4 KiB page fault costs about 10 µs, which made faulting the file's text
// and the arrays cost more than parsing them.
#include "scene/obj_loader.h"
#include "scene/huge_pages.h"
#include "scene/vector_math.h"

#include <tiny_obj_loader.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <glm/geometric.hpp>
#include <istream>
#include <optional>
#include <streambuf>
#include <string>
#include <system_error>
#include <unordered_map>
#include <vector>


namespace phong {
namespace {

constexpr bool is_blank(char c) {
  return c == ' ' || c == '\t';
}

// Splits at " \t" like tinyobjloader's tokeniser.
std::vector<std::string_view> split_blanks(std::string_view s) {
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
std::size_t find_char(std::string_view text, char c, std::size_t from) {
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
void for_each_line(std::string_view text, F&& f) {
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

std::string_view find_line(std::string_view text, std::size_t wanted) {
  std::string_view found;
  for_each_line(text, [&](std::size_t number, std::string_view line) {
    if (number != wanted) return true;
    found = line;
    return false;
  });
  return found;
}

std::string quoted(std::string_view token) {
  std::string out;
  out.reserve(token.size() + 2);
  out += '"';
  out += token;
  out += '"';
  return out;
}

// Parses one coordinate; on failure returns the reason.
std::optional<std::string> parse_coordinate(std::string_view token, double& out) {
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

// Ear clipping of one polygon (corners are indices into positions) in the plane of its Newell
// normal. Always emits exactly n − 2 triangles; where no ear exists (a self-intersecting or
// degenerate polygon) it clips the next corner anyway. A convex polygon becomes the fan from
// corner 0, because the search for an ear starts at corner 1.
//
// Ear clipping costs O(n²) per clip where no ear exists, O(n³) in all: one degenerate face of
// 10^4 corners ("f 1 2 3 1 2 3 …", a hand-made fuzz input) took hours. So polygons of more
// than kSmallPolygon corners draw their work from `budget`, shared by the whole file and far
// beyond what real files need; once it is spent, such polygons become the fan from their
// first remaining corner. Smaller polygons cost at most kSmallPolygon³ steps each and are
// always ear-clipped, so real meshes triangulate the same however large they are.
constexpr std::size_t kSmallPolygon = 16;
constexpr std::size_t kTriangulationBudget = std::size_t{1} << 25;

void triangulate(const std::vector<int>& corners, const std::vector<Vec3>& positions,
                 std::vector<glm::ivec3>& out, std::size_t& budget) {
  const std::size_t n = corners.size();
  if (n == 3) {
    out.emplace_back(corners[0], corners[1], corners[2]);
    return;
  }
  const auto p = [&](std::size_t k) { return positions[static_cast<std::size_t>(corners[k])]; };
  Vec3 normal{0, 0, 0};
  for (std::size_t k = 0; k < n; ++k) normal += glm::cross(p(k) - p(0), p((k + 1) % n) - p(0));
  // Project by dropping the dominant axis; `sign` makes counter-clockwise (about the normal)
  // positive in the projected plane.
  int drop = 2;
  if (std::abs(normal.x) >= std::abs(normal.y) && std::abs(normal.x) >= std::abs(normal.z))
    drop = 0;
  else if (std::abs(normal.y) >= std::abs(normal.z))
    drop = 1;
  const double sign = normal[drop] >= 0 ? 1.0 : -1.0;
  const int u_axis = (drop + 1) % 3;
  const int v_axis = (drop + 2) % 3;
  const auto cross2 = [&](const Vec3& a, const Vec3& b, const Vec3& c) {
    return sign * ((b[u_axis] - a[u_axis]) * (c[v_axis] - a[v_axis]) -
                   (b[v_axis] - a[v_axis]) * (c[u_axis] - a[u_axis]));
  };

  std::vector<std::size_t> rest(n);
  for (std::size_t k = 0; k < n; ++k) rest[k] = k;
  const bool metered = n > kSmallPolygon;
  std::size_t unmetered = 0;
  std::size_t& work_left = metered ? budget : unmetered;
  std::size_t work = 0;  // spent on this polygon
  const auto spent = [&] { return metered && work > work_left; };
  while (rest.size() > 3) {
    const std::size_t m = rest.size();
    if (spent()) {
      for (std::size_t k = 1; k + 1 < m; ++k)
        out.emplace_back(corners[rest[0]], corners[rest[k]], corners[rest[k + 1]]);
      work_left = 0;
      return;
    }
    work += m;  // the erase below
    std::size_t clip = 1;
    for (std::size_t t = 0; t < m && !spent(); ++t) {
      const std::size_t i = (1 + t) % m;
      const Vec3 a = p(rest[(i + m - 1) % m]);
      const Vec3 b = p(rest[i]);
      const Vec3 c = p(rest[(i + 1) % m]);
      if (!(cross2(a, b, c) > 0)) continue;
      bool blocked = false;
      work += m;
      for (std::size_t k = 0; k < m && !blocked; ++k) {
        const Vec3 q = p(rest[k]);
        if (q == a || q == b || q == c) continue;
        blocked = cross2(a, b, q) >= 0 && cross2(b, c, q) >= 0 && cross2(c, a, q) >= 0;
      }
      if (!blocked) {
        clip = i;
        break;
      }
    }
    out.emplace_back(corners[rest[(clip + m - 1) % m]], corners[rest[clip]],
                     corners[rest[(clip + 1) % m]]);
    rest.erase(rest.begin() + static_cast<std::ptrdiff_t>(clip));
  }
  out.emplace_back(corners[rest[0]], corners[rest[1]], corners[rest[2]]);
  work_left -= std::min(work, work_left);
}

// An istream over a string_view, without copying the text.
struct ViewBuffer : std::streambuf {
  explicit ViewBuffer(std::string_view text) {
    char* begin = const_cast<char*>(text.data());
    setg(begin, begin, begin + text.size());
  }
};

class ErrorList {
 public:
  explicit ErrorList(std::string file) : file_(std::move(file)) {}

  // Adds an error at "file:line" (or "file" for line 0); false once the list is full.
  bool add(std::size_t line, std::string message) {
    if (errors_.size() > static_cast<std::size_t>(max_obj_errors)) return false;
    errors_.push_back({line ? file_ + ":" + std::to_string(line) : file_, std::move(message)});
    return errors_.size() <= static_cast<std::size_t>(max_obj_errors);
  }
  bool full() const { return errors_.size() > static_cast<std::size_t>(max_obj_errors); }
  bool empty() const { return errors_.empty(); }

  Diagnostics take() {
    if (full()) {
      errors_.resize(static_cast<std::size_t>(max_obj_errors));
      errors_.push_back({file_, "too many errors; stopping"});
    }
    return std::move(errors_);
  }

 private:
  std::string file_;
  Diagnostics errors_;
};

// What the first pass learns: exact coordinates and the line of each face, in file order.
struct Scan {
  std::vector<Vec3> positions;
  std::vector<Vec3> normals;
  std::vector<std::uint32_t> face_lines;
  std::vector<std::uint32_t> face_corners;
};

void scan(std::string_view text, Scan& out, ErrorList& errors) {
  for_each_line(text, [&](std::size_t line_number, std::string_view line) {
    std::size_t i = 0;
    while (i < line.size() && is_blank(line[i])) ++i;
    line.remove_prefix(i);
    const bool vertex = line.size() > 1 && line[0] == 'v' && is_blank(line[1]);
    const bool normal = line.size() > 2 && line[0] == 'v' && line[1] == 'n' && is_blank(line[2]);
    const bool face = line.size() > 1 && line[0] == 'f' && is_blank(line[1]);
    if (vertex || normal) {
      const auto tokens = split_blanks(line.substr(vertex ? 1 : 2));
      const char* what = vertex ? "a vertex (\"v\")" : "a normal (\"vn\")";
      Vec3 value{0, 0, 0};
      if (tokens.size() < 3) {
        return errors.add(line_number, std::string(what) + " needs 3 coordinates, got " +
                                           std::to_string(tokens.size()));
      }
      for (int k = 0; k < 3; ++k) {
        if (auto why = parse_coordinate(tokens[static_cast<std::size_t>(k)], value[k])) {
          if (!errors.add(line_number, *why)) return false;
        }
      }
      (vertex ? out.positions : out.normals).push_back(value);
    } else if (face) {
      const std::size_t count = split_blanks(line.substr(1)).size();
      if (count < 3) {
        return errors.add(line_number,
                          "a face needs at least 3 corners, got " + std::to_string(count));
      }
      out.face_lines.push_back(static_cast<std::uint32_t>(line_number));
      out.face_corners.push_back(static_cast<std::uint32_t>(count));
    }
    return true;
  });
}

// tinyobjloader's warnings that do not mean lost geometry: materials (ignored here), empty
// group names, and its index range checks (done here, with lines).
bool is_harmless_warning(std::string_view warning) {
  for (std::string_view harmless :
       {"material", "Material", "mtllib", "Empty group name", "indices out of bounds"}) {
    if (warning.find(harmless) != std::string_view::npos) return true;
  }
  return false;
}

// "… line 17.)" in a tinyobjloader message → 17, else 0.
std::size_t line_in_message(std::string_view message) {
  const std::size_t at = message.rfind("line ");
  if (at == std::string_view::npos) return 0;
  std::size_t number = 0;
  const char* begin = message.data() + at + 5;
  const auto [stop, ec] = std::from_chars(begin, message.data() + message.size(), number);
  return ec == std::errc() && stop != begin ? number : 0;
}

void add_tinyobj_messages(std::string_view text, ErrorList& errors) {
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    std::string_view message = text.substr(start, end - start);
    while (!message.empty() && (message.back() == ' ' || message.back() == '\r'))
      message.remove_suffix(1);
    if (!message.empty() && message != "." && !is_harmless_warning(message)) {
      if (!errors.add(line_in_message(message), "tinyobjloader: " + std::string(message))) return;
    }
    start = end + 1;
  }
}

// The index of corner `corner` as written on its face line: "12" of "12/3/4" (part 0) or "4"
// (part 2).
std::string written_index(std::string_view text, std::size_t line, std::size_t corner, int part) {
  const std::string_view face_line = find_line(text, line);
  std::size_t i = 0;
  while (i < face_line.size() && is_blank(face_line[i])) ++i;
  const auto tokens = split_blanks(face_line.substr(std::min(i + 1, face_line.size())));
  if (corner >= tokens.size()) return "?";
  std::string_view token = tokens[corner];
  for (int k = 0; k < part; ++k) {
    const std::size_t slash = token.find('/');
    if (slash == std::string_view::npos) return "?";
    token.remove_prefix(slash + 1);
  }
  return std::string(token.substr(0, token.find('/')));
}

// ----- memory -----

// push_back for arrays that may grow to tens of megabytes: when full, the elements move to a
// block of twice the size that was advised before the move wrote to it (vector's own growth
// would write first).
template <class T>
void push_back_fresh(std::vector<T>& v, const T& value) {
  if (v.size() == v.capacity()) {
    std::vector<T> bigger;
    reserve_huge(bigger, std::max<std::size_t>(1024, 2 * v.size()));
    bigger.insert(bigger.end(), v.begin(), v.end());
    v.swap(bigger);
  }
  v.push_back(value);
}

// ----- the mesh construction both parsers end in -----

struct ObjCorner {
  int position = 0;  // 0-based index of a "v" in file order, relative indices resolved
  int normal = -1;   // 0-based index of a "vn"; < 0: this corner has none
};

// Builds the mesh face by face: a vertex per distinct (v, vn) pair, or per v alone when not
// every corner of the file has a normal, numbered in order of first use; each face triangulated
// as it comes (see triangulate); at the end the normals normalised, zero ones repaired.
class MeshBuilder {
 public:
  // `positions` and `normals` are the file's "v" and "vn" in file order; they may grow between
  // faces (the fast parser adds lines as it reads them). The counts only size the arrays.
  MeshBuilder(const std::vector<Vec3>& positions, const std::vector<Vec3>& normals,
              bool with_normals, Mesh& mesh, std::size_t expected_vertices,
              std::size_t expected_triangles)
      : positions_(positions), normals_(normals), with_normals_(with_normals), mesh_(mesh) {
    reserve_huge(first_use_, expected_vertices);
    reserve_huge(mesh_.positions, expected_vertices);
    if (with_normals_) reserve_huge(mesh_.normals, expected_vertices);
    reserve_huge(mesh_.indices, expected_triangles);
  }

  bool with_normals() const { return with_normals_; }

  // Every corner's position (and normal, with normals) must index the arrays as they are now.
  void add_face(const ObjCorner* corners, std::size_t count) {
    face_vertices_.clear();
    for (std::size_t k = 0; k < count; ++k) face_vertices_.push_back(vertex_of(corners[k]));
    triangulate(face_vertices_, mesh_.positions, mesh_.indices, triangulation_budget_);
  }

  // Normalises; a zero "vn" becomes the area-weighted normal of the triangles around the vertex
  // (the cross products of their edges are twice their areas times their unit normals), or
  // +z if those are all degenerate, where no ray can hit them and the value is never used.
  void finish() {
    Mesh& mesh = mesh_;
    if (mesh.normals.empty()) return;
    std::vector<bool> replace(mesh.normals.size(), false);
    bool any = false;
    for (std::size_t k = 0; k < mesh.normals.size(); ++k) {
      if (auto u = unit(mesh.normals[k])) {
        mesh.normals[k] = *u;
      } else {
        replace[k] = any = true;
        mesh.normals[k] = Vec3{0, 0, 0};
      }
    }
    if (!any) return;
    for (const glm::ivec3& t : mesh.indices) {
      const Vec3& a = mesh.positions[static_cast<std::size_t>(t.x)];
      const Vec3 area_normal = glm::cross(mesh.positions[static_cast<std::size_t>(t.y)] - a,
                                          mesh.positions[static_cast<std::size_t>(t.z)] - a);
      for (int c = 0; c < 3; ++c) {
        const auto v = static_cast<std::size_t>(t[c]);
        if (replace[v]) mesh.normals[v] += area_normal;
      }
    }
    for (std::size_t k = 0; k < mesh.normals.size(); ++k) {
      if (replace[k]) mesh.normals[k] = unit(mesh.normals[k]).value_or(Vec3{0, 0, 1});
    }
  }

 private:
  // Nearly every position is used with one normal only, so the first pair of each position is
  // kept in a flat table; only a second normal at the same position needs the hash map.
  struct FirstUse {
    int vertex = -1;  // the vertex of the first pair with this position, or -1
    int normal = -1;  // that pair's normal
  };

  int vertex_of(const ObjCorner& corner) {
    const int n = with_normals_ ? corner.normal : -1;
    const auto position = static_cast<std::size_t>(corner.position);
    if (position >= first_use_.size()) first_use_.resize(positions_.size());
    FirstUse& first = first_use_[position];
    if (first.vertex >= 0 && first.normal == n) return first.vertex;
    const int next = static_cast<int>(mesh_.positions.size());
    if (first.vertex < 0) {
      first = {next, n};
    } else {
      const std::uint64_t key = (std::uint64_t{static_cast<std::uint32_t>(corner.position)} << 32) |
                                static_cast<std::uint32_t>(n);
      const auto [it, inserted] = other_pairs_.try_emplace(key, next);
      if (!inserted) return it->second;
    }
    push_back_fresh(mesh_.positions, positions_[position]);
    if (n >= 0) push_back_fresh(mesh_.normals, normals_[static_cast<std::size_t>(n)]);
    return next;
  }

  const std::vector<Vec3>& positions_;
  const std::vector<Vec3>& normals_;
  const bool with_normals_;
  Mesh& mesh_;
  std::vector<FirstUse> first_use_;  // per position
  std::unordered_map<std::uint64_t, int> other_pairs_;
  std::vector<int> face_vertices_;
  std::size_t triangulation_budget_ = kTriangulationBudget;
};

// ----- the fast parser -----
//
// It must accept a file only if the general parser loads it without any message, and then
// build the same mesh. That holds because it reads a strict subset, line by line as
// for_each_line splits them (as tinyobjloader does):
// * "v"/"vn": the first three blank-separated tokens, each as parse_coordinate (the scan's)
//   reads it (further tokens, w or colours, are ignored by both); any failure gives up.
// * "f": each corner "i", "i/j", "i//k" or "i/j/k" with every index an optional '-' and 1 to 9
//   digits (so atoi, which tinyobjloader uses, reads exactly this number), not 0, corners
//   separated by blanks; at least 3 corners. Anything else in the line, a '+', a NUL byte (which
//   ends tinyobjloader's C string but not our scan's line) or a dangling '/', gives up.
//   Indices resolve as tinyobjloader's fixIndex does: i > 0 is i − 1, i < 0 is count so far + i.
//   Faces go to the MeshBuilder as they are read, so a face naming a "v" (or, with normals, a
//   "vn") that comes later in the file gives up too: valid, but rare.
// * "l", "p", "t" and "vw": tinyobjloader parses indices or numbers there and can fail: give up.
// * everything else (comments, "vt", "g", "o", "s", "usemtl", "mtllib", unknown commands):
//   neither the scan nor tinyobjloader takes geometry from it or reports anything but the
//   warnings load_obj_text ignores.
// The mesh keeps normals only if every corner has one; the parser assumes so when the first
// corner has one and reads the file again without normals when a later corner has none.

constexpr bool is_digit(char c) {
  return c >= '0' && c <= '9';
}

// Reads a face index at p: an optional '-' and 1–9 digits, not zero; p moves past it.
bool read_face_index(const char*& p, const char* end, int& value) {
  const bool negative = p != end && *p == '-';
  if (negative) ++p;
  const char* const digits = p;
  std::uint64_t number = 0;  // wraps past 19 digits, which are refused below anyway
  for (; p != end && is_digit(*p); ++p) number = number * 10 + static_cast<unsigned>(*p - '0');
  if (p == digits || p - digits > 9 || number == 0) return false;
  value = negative ? -static_cast<int>(number) : static_cast<int>(number);
  return true;
}

// fixIndex of tinyobjloader: 1-based, or relative to the `count` elements read so far.
int resolve_index(int written, std::size_t count) {
  return written > 0 ? written - 1 : static_cast<int>(count) + written;
}

// Clinger's fast path, for the usual coordinate: a token "[-]digits[.digits]" of at most 15
// digits. The digits as an integer m < 10^15 and 10^f (f fraction digits) are both exact
// doubles, so m / 10^f is one correctly rounded operation: the double from_chars (correctly
// rounded) returns; the sign is applied after, so "-0" is -0.0 as there. On success p moves
// past the token; anything else (exponents, '+', more digits, "5." or ".5") returns false for
// parse_coordinate to read.
bool read_plain_decimal(const char*& p, const char* end, double& out) {
  static constexpr double powers_of_ten[] = {1e0, 1e1, 1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                             1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15};
  const char* q = p;
  const bool negative = q != end && *q == '-';
  if (negative) ++q;
  std::uint64_t mantissa = 0;  // wraps past 19 digits, which are refused below anyway
  const char* const integer = q;
  for (; q != end && is_digit(*q); ++q)
    mantissa = mantissa * 10 + static_cast<unsigned>(*q - '0');
  std::ptrdiff_t digits = q - integer;
  std::ptrdiff_t fraction_digits = 0;
  if (digits == 0) return false;
  if (q != end && *q == '.') {
    const char* const fraction = ++q;
    for (; q != end && is_digit(*q); ++q)
      mantissa = mantissa * 10 + static_cast<unsigned>(*q - '0');
    fraction_digits = q - fraction;
    if (fraction_digits == 0) return false;
    digits += fraction_digits;
  }
  if (digits > 15 || (q != end && !is_blank(*q))) return false;
  const double magnitude =
      static_cast<double>(mantissa) / powers_of_ten[static_cast<std::size_t>(fraction_digits)];
  out = negative ? -magnitude : magnitude;
  p = q;
  return true;
}

// Reads the three coordinates of a "v" or "vn" line after its keyword; false on any problem.
bool read_coordinates(const char* p, const char* end, Vec3& out) {
  for (int k = 0; k < 3; ++k) {
    while (p != end && is_blank(*p)) ++p;
    if (read_plain_decimal(p, end, out[k])) continue;
    const char* const token = p;
    while (p != end && !is_blank(*p)) ++p;
    if (p == token) return false;
    if (parse_coordinate(std::string_view(token, static_cast<std::size_t>(p - token)), out[k]))
      return false;
  }
  return true;
}

// Reads the corners of an "f" line after its keyword, resolved against the counts of "v" and
// "vn" read so far; false on any problem but a corner naming a later "v" or "vn".
bool read_face(const char* p, const char* end, std::size_t position_count,
               std::size_t normal_count, std::vector<ObjCorner>& corners) {
  corners.clear();
  while (true) {
    while (p != end && is_blank(*p)) ++p;
    if (p == end) break;
    int v = 0;
    int vt = 0;
    int vn = 0;
    bool has_normal = false;
    if (!read_face_index(p, end, v)) return false;
    if (p != end && *p == '/') {
      ++p;
      if (p != end && *p == '/') {
        ++p;
        if (!read_face_index(p, end, vn)) return false;
        has_normal = true;
      } else {
        if (!read_face_index(p, end, vt)) return false;  // value unused, but 0 would be an error
        if (p != end && *p == '/') {
          ++p;
          if (!read_face_index(p, end, vn)) return false;
          has_normal = true;
        }
      }
    }
    if (p != end && !is_blank(*p)) return false;
    ObjCorner corner;
    corner.position = resolve_index(v, position_count);
    if (corner.position < 0) return false;  // out of range
    // A relative normal index reaching before the first "vn" resolves below 0, which the
    // general parser (and tinyobjloader) also takes as "no normal".
    if (has_normal) corner.normal = resolve_index(vn, normal_count);
    corners.push_back(corner);
  }
  return corners.size() >= 3;
}

enum class FastParse {
  mesh,             // read: the mesh is built
  gave_up,          // the general parser must read the file
  without_normals,  // a corner without a normal came after corners with: read again without
};

// The fast parser: builds `mesh` from the file, keeping normals if `normals_allowed` and the
// first corner has one.
FastParse parse_simple_obj(std::string_view text, bool normals_allowed, Mesh& mesh) {
  // Room for what a file of typical lines (about 32 bytes per "v", "vn" or triangle) could
  // hold, so that large files rarely grow an array; room never written costs address space
  // only.
  const std::size_t typical_lines = text.size() / 32;
  std::vector<Vec3> positions;
  std::vector<Vec3> normals;
  reserve_huge(positions, typical_lines);
  reserve_huge(normals, typical_lines);
  std::optional<MeshBuilder> builder;  // made at the first face
  std::vector<ObjCorner> corners;      // of the face being read
  int largest_normal = -1;             // any normal index must exist, used or not
  FastParse outcome = FastParse::mesh;
  for_each_line(text, [&](std::size_t, std::string_view line) {
    const char* p = line.data();
    const char* const end = p + line.size();
    while (p != end && is_blank(*p)) ++p;
    const auto at = [&](std::size_t k) {
      return k < static_cast<std::size_t>(end - p) ? p[k] : '\0';
    };
    const auto blank_at = [&](std::size_t k) { return is_blank(at(k)); };
    if (at(0) == 'v' && blank_at(1)) {
      Vec3 position;
      if (read_coordinates(p + 1, end, position))
        push_back_fresh(positions, position);
      else
        outcome = FastParse::gave_up;
    } else if (at(0) == 'v' && at(1) == 'n' && blank_at(2)) {
      Vec3 normal;
      if (read_coordinates(p + 2, end, normal))
        push_back_fresh(normals, normal);
      else
        outcome = FastParse::gave_up;
    } else if (at(0) == 'f' && blank_at(1)) {
      if (!read_face(p + 1, end, positions.size(), normals.size(), corners)) {
        outcome = FastParse::gave_up;
        return false;
      }
      if (!builder) {
        builder.emplace(positions, normals, normals_allowed && corners[0].normal >= 0, mesh,
                        typical_lines, typical_lines);
      }
      // Stops at the first problem: a read without normals checks all corners again.
      for (std::size_t k = 0; k < corners.size() && outcome == FastParse::mesh; ++k) {
        const ObjCorner& corner = corners[k];
        if (static_cast<std::size_t>(corner.position) >= positions.size()) {
          outcome = FastParse::gave_up;
        } else if (corner.normal < 0) {
          if (builder->with_normals()) outcome = FastParse::without_normals;
        } else {
          largest_normal = std::max(largest_normal, corner.normal);
          if (builder->with_normals() && largest_normal >= static_cast<int>(normals.size()))
            outcome = FastParse::gave_up;
        }
      }
      if (outcome == FastParse::mesh) builder->add_face(corners.data(), corners.size());
    } else if ((at(0) == 'l' || at(0) == 'p' || at(0) == 't') && blank_at(1)) {
      outcome = FastParse::gave_up;
    } else if (at(0) == 'v' && at(1) == 'w' && blank_at(2)) {
      outcome = FastParse::gave_up;
    }
    return outcome == FastParse::mesh;
  });
  if (outcome != FastParse::mesh) return outcome;
  if (!builder || largest_normal >= static_cast<int>(normals.size())) return FastParse::gave_up;
  builder->finish();
  return FastParse::mesh;
}

}  // namespace

// ----- the two parsers behind load_obj_text -----

namespace obj_detail {

std::optional<ObjLoadResult> load_obj_text_fast(std::string_view text,
                                                const std::filesystem::path& path) {
  for (const bool normals_allowed : {true, false}) {
    ObjLoadResult result;
    result.mesh.file = path;
    switch (parse_simple_obj(text, normals_allowed, result.mesh)) {
      case FastParse::mesh:
        return result;
      case FastParse::gave_up:
        return std::nullopt;
      case FastParse::without_normals:
        break;  // (never twice: without normals allowed, no corner lacks one)
    }
  }
  return std::nullopt;
}

// Everything up to the mesh construction is the loader as it was before the fast parser: it
// reports every error the file has.
ObjLoadResult load_obj_text_general(std::string_view text, const std::filesystem::path& path) {
  ObjLoadResult result;
  result.mesh.file = path;
  ErrorList errors(path.string());

  Scan scanned;
  scan(text, scanned, errors);
  if (!errors.empty()) {
    result.errors = errors.take();
    return result;
  }

  tinyobj::attrib_t attrib;
  std::vector<tinyobj::shape_t> shapes;
  std::vector<tinyobj::material_t> materials;
  std::string warning;
  std::string error;
  ViewBuffer buffer(text);
  std::istream stream(&buffer);
  const bool parsed = tinyobj::LoadObj(&attrib, &shapes, &materials, &warning, &error, &stream,
                                       /*readMatFn=*/nullptr, /*triangulate=*/false,
                                       /*default_vcols_fallback=*/false);
  add_tinyobj_messages(error, errors);
  if (!parsed && errors.empty()) errors.add(0, "tinyobjloader could not parse the file");
  add_tinyobj_messages(warning, errors);
  if (!errors.empty()) {
    result.errors = errors.take();
    return result;
  }

  // Both passes recognise "v"/"vn" lines by the same rule, so the counts agree; if they ever
  // did not, tinyobjloader's values are used (and checked to be finite).
  std::vector<Vec3> positions = std::move(scanned.positions);
  std::vector<Vec3> normals = std::move(scanned.normals);
  if (positions.size() * 3 != attrib.vertices.size()) {
    positions.clear();
    for (std::size_t k = 0; k + 2 < attrib.vertices.size(); k += 3)
      positions.emplace_back(attrib.vertices[k], attrib.vertices[k + 1], attrib.vertices[k + 2]);
  }
  if (normals.size() * 3 != attrib.normals.size()) {
    normals.clear();
    for (std::size_t k = 0; k + 2 < attrib.normals.size(); k += 3)
      normals.emplace_back(attrib.normals[k], attrib.normals[k + 1], attrib.normals[k + 2]);
  }
  for (std::size_t k = 0; k < positions.size(); ++k) {
    const Vec3& q = positions[k];
    if (!(std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z)) &&
        !errors.add(0, "vertex " + std::to_string(k + 1) + " is not finite"))
      break;
  }

  // Faces in file order. The first pass's corner counts are exact, and give each face its line;
  // they are used when both passes agree on every shape's faces (they always should).
  struct Face {
    const tinyobj::index_t* corners;
    std::size_t count;
    std::size_t line;  // 0 if unknown
  };
  std::vector<Face> faces;
  bool agree = true;
  {
    std::size_t next = 0;
    for (const tinyobj::shape_t& shape : shapes) {
      std::size_t sum = 0;
      for (std::size_t f = 0; f < shape.mesh.num_face_vertices.size(); ++f, ++next)
        sum += next < scanned.face_corners.size() ? scanned.face_corners[next] : 0;
      agree &= sum == shape.mesh.indices.size();
    }
    agree &= next == scanned.face_corners.size();
  }
  for (const tinyobj::shape_t& shape : shapes) {
    std::size_t offset = 0;
    for (const unsigned char byte_count : shape.mesh.num_face_vertices) {
      const std::size_t f = faces.size();
      const std::size_t count = agree ? scanned.face_corners[f] : byte_count;
      faces.push_back(
          {shape.mesh.indices.data() + offset, count, agree ? scanned.face_lines[f] : 0});
      offset += count;
    }
  }
  if (!agree) {
    for (std::size_t f = 0; f < scanned.face_corners.size(); ++f) {
      if (scanned.face_corners[f] > 255 &&
          !errors.add(scanned.face_lines[f], "a face has " +
                                                 std::to_string(scanned.face_corners[f]) +
                                                 " corners; at most 255 are supported here"))
        break;
    }
  }

  const long long position_count = static_cast<long long>(positions.size());
  const long long normal_count = static_cast<long long>(normals.size());
  bool all_corners_have_normals = true;
  for (std::size_t f = 0; f < faces.size() && !errors.full(); ++f) {
    const Face& face = faces[f];
    const std::string where = face.line ? "" : "face " + std::to_string(f + 1) + ": ";
    for (std::size_t k = 0; k < face.count; ++k) {
      const tinyobj::index_t& index = face.corners[k];
      const auto range_error = [&](int part, long long resolved, long long count,
                                   const char* plural) {
        // tinyobjloader resolves a relative (negative) index i to count_so_far + i.
        const std::string written =
            face.line ? written_index(text, face.line, k, part) : std::to_string(resolved + 1);
        long long value = 0;
        const auto read = std::from_chars(written.data(), written.data() + written.size(), value);
        const bool relative = read.ec == std::errc() && value < 0;
        const std::string context =
            relative
                ? "only " + std::to_string(resolved - value) + " " + plural + " precede this line"
                : "the file has " + std::to_string(count) + " " + plural;
        return errors.add(face.line, where + (part ? "normal" : "vertex") + " index " + written +
                                         " is out of range (" + context + ")");
      };
      if (index.vertex_index < 0 || index.vertex_index >= position_count) {
        if (!range_error(0, index.vertex_index, position_count, "vertices")) break;
      }
      if (index.normal_index < 0) {
        all_corners_have_normals = false;
      } else if (index.normal_index >= normal_count) {
        if (!range_error(2, index.normal_index, normal_count, "normals")) break;
      }
    }
  }
  if (errors.empty() && faces.empty())
    errors.add(0, "the file has no faces (a mesh needs at least one triangle)");
  if (!errors.empty()) {
    result.errors = errors.take();
    return result;
  }

  std::size_t triangle_count = 0;
  for (const Face& face : faces) triangle_count += std::max<std::size_t>(face.count, 2) - 2;
  MeshBuilder builder(positions, normals, all_corners_have_normals, result.mesh,
                      positions.size(), triangle_count);
  std::vector<ObjCorner> corners;
  for (const Face& face : faces) {
    corners.clear();
    for (std::size_t k = 0; k < face.count; ++k)
      corners.push_back({face.corners[k].vertex_index, face.corners[k].normal_index});
    builder.add_face(corners.data(), corners.size());
  }
  builder.finish();
  return result;
}

}  // namespace obj_detail

ObjLoadResult load_obj_text(std::string_view text, const std::filesystem::path& path) {
  if (std::optional<ObjLoadResult> fast = obj_detail::load_obj_text_fast(text, path))
    return std::move(*fast);
  return obj_detail::load_obj_text_general(text, path);
}

bool read_text_file(const std::filesystem::path& path, std::string& text, std::string& reason) {
  std::error_code status;
  const std::filesystem::file_status st = std::filesystem::status(path, status);
  if (std::filesystem::is_directory(st)) {
    reason = std::generic_category().message(EISDIR);
    return false;
  }
  // A device, FIFO or socket ("/dev/zero", a named pipe) could block or never end: only
  // regular files are read, and only up to max_text_file_bytes, checked before reading.
  if (std::filesystem::exists(st) && !std::filesystem::is_regular_file(st)) {
    reason = "not a regular file";
    return false;
  }
  std::uintmax_t size = 0;  // as far as known before reading
  if (std::filesystem::exists(st)) {
    size = std::filesystem::file_size(path, status);
    if (status) size = 0;
    if (size > max_text_file_bytes) {
      reason = "file of " + std::to_string(size) + " bytes is too large (limit " +
               std::to_string(max_text_file_bytes) + " bytes)";
      return false;
    }
  }
  std::FILE* file = std::fopen(path.c_str(), "rb");
  if (!file) {
    reason = std::generic_category().message(errno);
    return false;
  }
  // Read at once into a buffer of the file's size (advised as huge pages before it is
  // written), then in chunks whatever a file that grew since, or of unknown size, still has.
  text.clear();
  text.shrink_to_fit();
  text.reserve(static_cast<std::size_t>(size));
  advise_huge_pages(text.data(), text.capacity());
  text.resize(static_cast<std::size_t>(size));
  text.resize(std::fread(text.data(), 1, text.size(), file));
  char chunk[1 << 16];
  std::size_t got = 0;
  while ((got = std::fread(chunk, 1, sizeof chunk, file)) > 0) text.append(chunk, got);
  const bool failed = std::ferror(file) != 0;
  const int code = errno;
  std::fclose(file);
  if (failed) {
    reason = std::generic_category().message(code);
    return false;
  }
  return true;
}

ObjLoadResult load_obj_file(const std::filesystem::path& path) {
  return load_text_file<ObjLoadResult>(path, load_obj_text, [&](ObjLoadResult& r) { r.mesh.file = path; });
}

}  // namespace phong
