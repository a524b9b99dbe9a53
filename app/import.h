// `phong import SCENE.gltf|glb -o SCENE.json [--camera NAME]`: a glTF 2.0 scene as a phong
// scene that refers to the glTF file for its meshes (scene/gltf_import.h). Every approximation
// is printed on stderr, one line each, and kept in the scene's "description".
#pragma once

#include <memory>

#include <CLI/CLI.hpp>

namespace phong {

struct ImportCommand;

// Adds the subcommand to `app`; the returned handle lives as long as the program.
std::shared_ptr<ImportCommand> add_import_command(CLI::App& app);
bool parsed(const ImportCommand& command);
// Exit status 0 when the scene is written, 1 when the glTF file cannot be imported or the
// scene cannot be written (nothing is written then).
int run_import(const ImportCommand& command);

}  // namespace phong
