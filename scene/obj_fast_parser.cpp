// The fast OBJ parser (obj_loader.h, obj_detail::load_obj_text_fast): one pass over the lines
// nearly every file is made of, giving up at anything else.
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <optional>
#include <string_view>
#include <vector>

#include "scene/huge_pages.h"
#include "scene/obj_lines.h"
#include "scene/obj_loader.h"
#include "scene/obj_mesh_builder.h"

namespace phong::obj_detail {
namespace {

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

// The fast parser: builds `mesh` from the file of `size` bytes whose lines for_each(f) passes
// to f (as for_each_line does, until f returns false), keeping normals if `normals_allowed`
// and the first corner has one.
template <class ForEachLine>
FastParse parse_simple_obj(std::uintmax_t size, ForEachLine&& for_each, bool normals_allowed, Mesh& mesh) {
  // Room for what a file of typical lines (about 32 bytes per "v", "vn" or triangle) could
  // hold, so that large files rarely grow an array; room never written costs address space
  // only.
  const auto typical_lines = static_cast<std::size_t>(size / 32);
  std::vector<Vec3> positions;
  std::vector<Vec3> normals;
  reserve_huge(positions, typical_lines);
  reserve_huge(normals, typical_lines);
  std::optional<MeshBuilder> builder;  // made at the first face
  std::vector<ObjCorner> corners;      // of the face being read
  int largest_normal = -1;             // any normal index must exist, used or not
  FastParse outcome = FastParse::mesh;
  for_each([&](std::size_t, std::string_view line) {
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


// The lines of an open file read a piece at a time (load_obj_file_fast); `failed` if reading
// did. Line numbers restart with each piece (the fast parser reads none).
struct PieceLines {
  std::FILE* file;
  std::size_t piece_bytes;
  bool failed = false;

  template <class F>
  void operator()(F&& f) {
    failed = std::fseek(file, 0, SEEK_SET) != 0;
    bool more = !failed;
    const auto line = [&](std::size_t number, std::string_view text) { return more = f(number, text); };
    // buffer[0, used): the unparsed tail of the last piece, then the next piece after it. Its
    // size only grows (to a piece and the longest tail), so it is zeroed once; in huge pages,
    // as a fresh 4 KiB page costs ~10 µs to fault in here (a 4 MiB piece: ~10 ms).
    std::vector<char> buffer;
    reserve_huge(buffer, 2 * piece_bytes);
    std::size_t used = 0;
    while (more) {
      if (buffer.size() < used + piece_bytes) buffer.resize(used + piece_bytes);
      const std::size_t got = std::fread(buffer.data() + used, 1, piece_bytes, file);
      if (got == 0) break;
      const std::size_t last = std::string_view(buffer.data() + used, got).rfind('\n');
      used += got;
      if (last == std::string_view::npos) continue;  // no line ends in this piece
      // Up to a '\n' every line is whole: it neither splits a "\r\n" nor ends a line early.
      const std::size_t end = used - got + last + 1;
      for_each_line(std::string_view(buffer.data(), end), line);
      std::memmove(buffer.data(), buffer.data() + end, used - end);
      used -= end;
    }
    if (std::ferror(file)) failed = true;
    if (more && !failed && used > 0) for_each_line(std::string_view(buffer.data(), used), line);
  }
};

// Fast parse of the lines for_each passes, with normals and then, if a corner lacks one,
// without.
template <class ForEachLine>
std::optional<ObjLoadResult> load_fast(std::uintmax_t size, ForEachLine&& for_each, const std::filesystem::path& path) {
  for (const bool normals_allowed : {true, false}) {
    ObjLoadResult result;
    result.mesh.file = path;
    switch (parse_simple_obj(size, for_each, normals_allowed, result.mesh)) {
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

}  // namespace

std::optional<ObjLoadResult> load_obj_text_fast(std::string_view text, const std::filesystem::path& path) {
  return load_fast(text.size(), [text](auto&& f) { for_each_line(text, f); }, path);
}

std::optional<ObjLoadResult> load_obj_file_fast(std::FILE* file, std::uintmax_t size_hint,
                                                const std::filesystem::path& path, std::size_t piece_bytes) {
  PieceLines lines{file, std::max<std::size_t>(piece_bytes, 1)};
  std::optional<ObjLoadResult> result = load_fast(size_hint, lines, path);
  if (lines.failed) return std::nullopt;
  return result;
}

}  // namespace phong::obj_detail
