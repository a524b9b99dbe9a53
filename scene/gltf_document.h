// A glTF 2.0 file as tinygltf reads it, and its node hierarchy: what the mesh reader
// (gltf_loader.cpp) and the importer (gltf_import.cpp) share, so that both read a file, place a
// node and walk a scene the same way. Internal to phong_scene (tinygltf stays private to it);
// mesh_file.h is the public face.
#pragma once

#include <filesystem>
#include <functional>
#include <string>

#include <tiny_gltf.h>

#include "scene/diagnostics.h"
#include "scene/mesh_file.h"
#include "scene/scene.h"

namespace phong {

// The parsed file (mesh_file.h declares it opaque). `file` names it in messages.
struct GltfFile {
  tinygltf::Model model;
  std::string file;
};

namespace gltf {

// The node's local transform: its "matrix" (column-major, as glTF stores it), else
// translation · rotation · scale.
Mat4 local_transform(const tinygltf::Node& node);

// The scene a viewer shows: "scene", else scene 0 (the specification leaves it open); -1 when
// the file has no scene.
int default_scene(const tinygltf::Model& model);

// Walks scene `scene` (a valid index) depth first in document order, roots and children in the
// order listed: visit(node, world transform, "/nodes/N") for each node, parents before their
// children. A node that does not exist, a node reached twice (a cycle, or two parents) and GPU
// instancing go to error(pointer, message), which returns false to stop the walk.
void walk_scene(const tinygltf::Model& model, int scene,
                const std::function<void(int node, const Mat4& world, const std::string& pointer)>& visit,
                const std::function<bool(const std::string& pointer, const std::string& message)>& error);

}  // namespace gltf
}  // namespace phong
