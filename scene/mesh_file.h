// Mesh files by extension: Wavefront OBJ through phong's own parser (obj_loader.h); PLY, STL
// and OFF through assimp (assimp_loader.cpp), with no assimp post-processing at all: polygons
// are triangulated by the OBJ loader's own triangulation, so a mesh has the same triangles
// whichever format carried it; glTF 2.0 (.gltf, .glb) through tinygltf (gltf_loader.cpp, which
// says why not assimp). Like the OBJ loader it returns
// diagnostics and never prints; locations are "file", "file:line" (OBJ) or
// "file#/json/pointer" (glTF).
#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "scene/diagnostics.h"
#include "scene/obj_loader.h"
#include "scene/scene.h"

namespace phong {

// What a mesh file gives: the mesh (positions, normals: empty or one unit normal per
// position, indices, file) when errors is empty.
using MeshLoadResult = ObjLoadResult;

enum class MeshFormat { obj, ply, stl, off, gltf, glb };

// The format of a file by its extension, case-insensitively; nothing for any other extension.
std::optional<MeshFormat> mesh_format_of(const std::filesystem::path& path);

// "OBJ", "PLY", "STL", "OFF", "glTF", "glTF binary (.glb)".
std::string_view mesh_format_name(MeshFormat format);

// The extensions mesh_format_of knows, for messages: ".obj, .ply, .stl, .off, .gltf, .glb".
std::string_view mesh_file_extensions();

// The error of a mesh file of 0 bytes, said by phong before a reader sees it: assimp's said
// "Invalid parameters passed to ReadFileFromMemory()" (STL, OFF), tinygltf's "JSON string too
// short". (An empty OBJ is one without faces, which obj_loader.h says.)
inline Diagnostic empty_mesh_file(const std::filesystem::path& path, MeshFormat format) {
  return {path.string(), "is empty (0 bytes), so it holds no " + std::string(mesh_format_name(format)) + " mesh"};
}

// Reads the file in its format. mesh_name (glTF only, else it must be empty) picks one mesh of
// the file by its "name", in the mesh's own coordinates; without it the mesh is every triangle
// of the file's default scene, each node's mesh moved by the node's world transform (normals
// by its inverse transpose). Mesh::file is set to `path`.
//
// The file's normals are kept where every vertex of the result has one (OBJ "vn", PLY
// nx/ny/nz, glTF NORMAL); STL's facet normals are dropped (the triangle's own normal is the
// same, and real files often hold zeros). Zero normals are repaired as the OBJ loader does.
MeshLoadResult load_mesh_file(const std::filesystem::path& path, MeshFormat format,
                              const std::string& mesh_name = {});

// glTF files, read once and picked from many times: a scene may take several meshes of one
// file (`phong import` writes one object per mesh node), and parsing the file (its JSON and
// buffers) is most of the cost.
struct GltfFile;  // the parsed file (gltf_document.h)

struct GltfFileResult {
  std::shared_ptr<const GltfFile> file;  // null when errors is not empty
  Diagnostics errors;
};

// Reads and parses a .gltf or .glb file (`format` gltf or glb), its buffers too (external or
// embedded); images are never read. Errors at the file or at a JSON pointer in it.
GltfFileResult read_gltf_file(const std::filesystem::path& path, MeshFormat format);

// What of a glTF file a mesh takes: with neither `name` nor `index`, every triangle of the
// default scene (each mesh moved by its node's world transform); else the one mesh of that
// "name", or at that index in "meshes", in its own coordinates: all its primitives, or with
// `primitive` only that one.
struct GltfPick {
  std::string name;    // a mesh's "name" (must name exactly one), or
  int index = -1;      // its index in "meshes"
  int primitive = -1;  // with name or index: this primitive of the mesh only
  bool whole_scene() const { return name.empty() && index < 0; }
};

// The mesh `pick` takes from the file (Mesh::file is `path`), as load_mesh_file reads it.
MeshLoadResult load_gltf_mesh(const GltfFile& file, const std::filesystem::path& path, MeshFormat format,
                              const GltfPick& pick);

// The two readers behind load_mesh_file. The assimp one (PLY, STL, OFF) is exposed for the test
// that compares it with the OBJ parser: `format` may also be obj, which reads an OBJ file
// through assimp's OBJ reader. mesh_name is ignored there.
namespace mesh_detail {
MeshLoadResult load_with_assimp(const std::filesystem::path& path, MeshFormat format,
                                const std::string& mesh_name);
MeshLoadResult load_gltf(const std::filesystem::path& path, MeshFormat format, const std::string& mesh_name);
}  // namespace mesh_detail

}  // namespace phong
