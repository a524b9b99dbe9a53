// `phong import`: a glTF 2.0 scene as a phong scene that refers to the glTF file for its meshes
// (nothing inlined): each mesh node of the default scene becomes mesh objects placed by the
// node's world matrix, the first camera (or a named one) the camera, KHR_lights_punctual lights
// point and directional lights, metallic-roughness materials Phong materials. Every
// approximation is a note at the glTF element it concerns. The rules and their derivations are
// in scenes/README.md ("Importing glTF"). Returns the text; writing it is the caller's.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "scene/diagnostics.h"
#include "scene/scene.h"

namespace phong {

struct ImportOptions {
  std::string camera;  // the name of a camera or of its node; empty: the first camera in node order
};

// One approximation or choice the import made, at a JSON pointer of the glTF file ("" for the
// file as a whole).
struct ImportNote {
  std::string pointer;
  std::string message;
};

struct ImportResult {
  std::string gltf;                // the glTF file as given, for messages
  std::string text;                // the phong scene (JSON), when errors is empty
  std::vector<ImportNote> notes;   // in the order they were made; also in the scene's "description"
  Diagnostics errors;              // at the glTF file or its elements
  Scene scene;                     // `text` as the loader reads it, meshes included
  bool ok() const { return errors.empty(); }
};

// Converts `gltf` (.gltf or .glb) into a scene to be written at `output`: the glTF file's path
// in it is relative to output's folder. The text is loaded back (as `output`) before it is
// returned, so a result without errors is a scene that loads.
ImportResult import_gltf(const std::filesystem::path& gltf, const std::filesystem::path& output,
                         const ImportOptions& options = {});

// "FILE#POINTER: note: MESSAGE", one line per note, for the command line.
std::string format_notes(const ImportResult& result);

}  // namespace phong
