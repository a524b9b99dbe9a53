// Wavefront OBJ → Mesh: polygons are triangulated, positions and normals are unified into one
// vertex list keyed by the (v, vn) pair, and normals are kept only when every face corner has
// one. A fast parser of our own reads well-formed files; tinyobjloader, behind our checks, reads
// the rest and reports their errors. Geometry only: materials, texture coordinates, lines and
// points are ignored. Like the scene loader it returns diagnostics and never prints; locations
// are "file" or "file:line".
#pragma once

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "scene/diagnostics.h"
#include "scene/scene.h"

namespace phong {

struct ObjLoadResult {
  // positions, normals (empty or one unit normal per position), indices and file.
  // Meaningful only when errors is empty.
  Mesh mesh;
  Diagnostics errors;
  bool ok() const { return errors.empty(); }
};

// At most this many errors are reported for one file, then one "too many errors; stopping"
// (the one cap of scene/diagnostics.h).
inline constexpr int max_obj_errors = static_cast<int>(kMaxReportedErrors);

// Reads and parses the file; Mesh::file is set to `path`. A file that cannot be read gives one
// error, cannot_read_file's.
ObjLoadResult load_obj_file(const std::filesystem::path& path);

// The same, with a file that cannot be read told apart: false, with read_text_file's reason,
// and `result` untouched. The fast parser (below) reads the file kObjPieceBytes at a time, so a
// big file's text is never in memory at once (mesh-1.3M: 105 MB); only where it gives up is
// the file read whole, for the general parser.
bool read_obj_file(const std::filesystem::path& path, ObjLoadResult& result, std::string& reason);
inline constexpr std::size_t kObjPieceBytes = std::size_t{1} << 22;

// Parses text as if it were the file `path` (which names it in messages and in Mesh::file).
//
// Triangulation: a polygon of n corners becomes n − 2 triangles with the polygon's winding, by
// ear clipping in the plane of its Newell normal; a convex polygon becomes the fan from its first
// corner. Ear clipping of polygons over 16 corners draws on a per-file work budget; past it they
// become fans, so no file can make the loader run for long. A zero-length "vn" is replaced, at
// each vertex that uses it, by the normalised
// area-weighted sum of the normals of the triangles around that vertex (real files, e.g. the
// assimp test models, contain "vn 0 0 0"). Coordinates are read correctly rounded (by
// std::from_chars, or by an exact shortcut for short plain decimals); a coordinate that is not
// a finite number is an error with its line.
ObjLoadResult load_obj_text(std::string_view text, const std::filesystem::path& path);

// The two parsers behind load_obj_text, exposed for the test that checks they agree.
// load_obj_text tries the fast one first. It reads, in one pass, the lines nearly every real
// file is made of ("v" and "vn" with plain numbers, "f" with plain indices, comments, "vt",
// groups, materials) and returns nothing at any other line or at anything that is an error;
// then the general one reads the file again (a scan of our own, then tinyobjloader) and reports
// every error. Both end in the same mesh construction, so where the fast one returns a result
// it is the general one's.
namespace obj_detail {
std::optional<ObjLoadResult> load_obj_text_fast(std::string_view text,
                                                const std::filesystem::path& path);
// The fast parser on an open file, read from its start `piece_bytes` at a time, each piece
// parsed up to its last line end (so every line is whole, and lines split as in the whole
// text); nothing where load_obj_text_fast on the file's text gives nothing, or where reading
// fails. size_hint: the file's size as far as known (only to reserve arrays).
std::optional<ObjLoadResult> load_obj_file_fast(std::FILE* file, std::uintmax_t size_hint,
                                                const std::filesystem::path& path, std::size_t piece_bytes);
ObjLoadResult load_obj_text_general(std::string_view text, const std::filesystem::path& path);
}  // namespace obj_detail

// The largest scene or mesh file read_text_file reads (1 GiB): a larger one is refused before
// any allocation.
inline constexpr std::uintmax_t max_text_file_bytes = std::uintmax_t{1} << 30;

// Reads a whole regular file as bytes (devices, FIFOs and sockets are refused). On failure
// returns false and sets `reason` to the system's text ("No such file or directory", "Is a
// directory", …). Shared with the scene loader.
bool read_text_file(const std::filesystem::path& path, std::string& text, std::string& reason);
// read_text_file's checks, then the file opened for reading ("rb"), with its size as far as
// known; or null, with the reason.
std::FILE* open_text_file(const std::filesystem::path& path, std::uintmax_t& size, std::string& reason);

// The error of a file that cannot be read, "PATH: cannot read file: <reason>": every mesh
// reader's (the scene loader finds it by kCannotReadFile and words it as its own).
inline constexpr std::string_view kCannotReadFile = "cannot read file: ";
inline Diagnostic cannot_read_file(const std::filesystem::path& path, const std::string& reason) {
  return {path.string(), std::string(kCannotReadFile) + reason};
}

// Reads `path` and returns parse(text, path); a file that cannot be read gives a Result whose
// one error is cannot_read_file's, after name(result) recorded the path.
template <class Result, class Parse, class Name>
Result load_text_file(const std::filesystem::path& path, Parse&& parse, Name&& name) {
  std::string text, reason;
  if (read_text_file(path, text, reason)) return parse(text, path);
  Result result;
  name(result);
  result.errors.push_back(cannot_read_file(path, reason));
  return result;
}

}  // namespace phong
