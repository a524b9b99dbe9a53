// Mesh files by extension: Wavefront OBJ through phong's own parser (obj_loader.h); PLY, STL
// and OFF through assimp (assimp_loader.cpp), with no assimp post-processing at all: polygons
// are triangulated by the OBJ loader's own triangulation, so a mesh has the same triangles
// whichever format carried it; glTF 2.0 (.gltf, .glb) through tinygltf (gltf_loader.cpp, which
// says why not assimp). Like the OBJ loader it returns
// diagnostics and never prints; locations are "file", "file:line" (OBJ) or
// "file#/json/pointer" (glTF).
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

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

// The two readers behind load_mesh_file. The assimp one (PLY, STL, OFF) is exposed for the test
// that compares it with the OBJ parser: `format` may also be obj, which reads an OBJ file
// through assimp's OBJ reader. mesh_name is ignored there.
namespace mesh_detail {
MeshLoadResult load_with_assimp(const std::filesystem::path& path, MeshFormat format,
                                const std::string& mesh_name);
MeshLoadResult load_gltf(const std::filesystem::path& path, MeshFormat format, const std::string& mesh_name);
}  // namespace mesh_detail

}  // namespace phong
