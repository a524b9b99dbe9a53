// The general OBJ parser (obj_loader.h, obj_detail::load_obj_text_general): a first pass of
// our own reads the "v" and "vn" numbers exactly (tinyobjloader's number parser is not
// correctly rounded and silently turns "nan" or "1.0abc" into 0), checks every face has at
// least 3 corners (tinyobjloader drops smaller faces with a warning), and counts each face's
// corners (tinyobjloader keeps the count in a byte, so a face of more than 255 corners would be
// garbled); then tinyobjloader reads the faces. Everything up to the mesh construction is the
// loader as it was before the fast parser: it reports every error the file has.
#include <tiny_obj_loader.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <istream>
#include <streambuf>
#include <string>
#include <system_error>
#include <vector>

#include "scene/obj_lines.h"
#include "scene/obj_loader.h"
#include "scene/obj_mesh_builder.h"

namespace phong::obj_detail {
namespace {

// An istream over a string_view, without copying the text.
struct ViewBuffer : std::streambuf {
  explicit ViewBuffer(std::string_view text) {
    char* begin = const_cast<char*>(text.data());
    setg(begin, begin, begin + text.size());
  }
};

// The file's errors, at "file:line" (or "file" for line 0), in the one capped list.
class LineErrors {
 public:
  explicit LineErrors(std::string file)
      : list_(std::move(file), static_cast<std::size_t>(max_obj_errors)) {}

  // false once the list is full.
  bool add(std::size_t line, std::string message) {
    return list_.add({line ? list_.file() + ":" + std::to_string(line) : list_.file(), std::move(message)});
  }
  bool full() const { return list_.full(); }
  bool empty() const { return list_.empty(); }
  Diagnostics take() { return list_.finish(); }

 private:
  CappedDiagnostics list_;
};

// What the first pass learns: exact coordinates and the line of each face, in file order.
struct Scan {
  std::vector<Vec3> positions;
  std::vector<Vec3> normals;
  std::vector<std::uint32_t> face_lines;
  std::vector<std::uint32_t> face_corners;
};

void scan(std::string_view text, Scan& out, LineErrors& errors) {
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

void add_tinyobj_messages(std::string_view text, LineErrors& errors) {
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

}  // namespace

ObjLoadResult load_obj_text_general(std::string_view text, const std::filesystem::path& path) {
  ObjLoadResult result;
  result.mesh.file = path;
  LineErrors errors(path.string());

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
    errors.add(0, "the OBJ file has no triangles: it has no faces (\"f\" lines), and phong renders faces only (its points \"p\" and lines \"l\" are ignored)");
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


}  // namespace phong::obj_detail
