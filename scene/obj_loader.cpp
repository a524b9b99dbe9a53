// OBJ → Mesh (obj_loader.h): the fast parser where it reads the file, else the general one.
// The parts, each in its own file: obj_lines.h (lines, tokens, coordinates), obj_triangulate
// (polygons to triangles), obj_mesh_builder (the mesh construction both parsers end in),
// obj_fast_parser.cpp and obj_general_parser.cpp (the two parsers), read_file.cpp (reading).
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

#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <utility>

namespace phong {

ObjLoadResult load_obj_text(std::string_view text, const std::filesystem::path& path) {
  if (std::optional<ObjLoadResult> fast = obj_detail::load_obj_text_fast(text, path))
    return std::move(*fast);
  return obj_detail::load_obj_text_general(text, path);
}

bool read_obj_file(const std::filesystem::path& path, ObjLoadResult& result, std::string& reason) {
  std::uintmax_t size = 0;
  const std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(open_text_file(path, size, reason), &std::fclose);
  if (!file) return false;
  std::optional<ObjLoadResult> fast = obj_detail::load_obj_file_fast(file.get(), size, path, kObjPieceBytes);
  if (fast) {
    result = std::move(*fast);
    return true;
  }
  // The fast parser gave up (or reading failed): the general one reads the whole text, as
  // load_obj_text would after the fast one on it gave up too.
  std::string text;
  if (!read_text_file(path, text, reason)) return false;
  result = obj_detail::load_obj_text_general(text, path);
  return true;
}

ObjLoadResult load_obj_file(const std::filesystem::path& path) {
  ObjLoadResult result;
  std::string reason;
  if (read_obj_file(path, result, reason)) return result;
  result.mesh.file = path;
  result.errors.push_back(cannot_read_file(path, reason));
  return result;
}

}  // namespace phong
