// phong import: options, messages and exit status (app/import.h).
#include "app/import.h"

#include <cstdio>
#include <string>

#include "scene/file_io.h"
#include "scene/gltf_import.h"

namespace phong {

struct ImportCommand {
  CLI::App* cmd = nullptr;
  std::string gltf, output;
  ImportOptions options;
};

std::shared_ptr<ImportCommand> add_import_command(CLI::App& app) {
  auto c = std::make_shared<ImportCommand>();
  c->cmd = app.add_subcommand("import", "convert a glTF 2.0 scene (.gltf, .glb) into a phong scene that refers to it");
  c->cmd->add_option("gltf", c->gltf, "the glTF file")->required();
  c->cmd->add_option("-o,--output", c->output, "the phong scene to write (JSON)")->required();
  c->cmd->add_option("--camera", c->options.camera,
                     "the camera to use, by its name or its node's, or by its number in the file's cameras (default: the first in node order)");
  return c;
}

bool parsed(const ImportCommand& command) { return command.cmd->parsed(); }

int run_import(const ImportCommand& c) {
  const ImportResult r = import_gltf(c.gltf, c.output, c.options);
  if (!r.ok()) {
    std::fputs(format(r.errors).c_str(), stderr);
    return 1;
  }
  std::fputs(format_notes(r).c_str(), stderr);
  const Diagnostics written = replace_file(text_file(c.output, r.text));
  if (!written.empty()) {
    std::fputs(format(written).c_str(), stderr);
    return 1;
  }
  std::fprintf(stderr, "phong import: %s: %zu objects, %zu lights, %zu materials; %zu notes\n", c.output.c_str(),
               r.scene.objects.size(), r.scene.lights.size(), r.scene.materials.size(), r.notes.size());
  return 0;
}

}  // namespace phong
