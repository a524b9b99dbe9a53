#include "app/warnings.h"

#include <cstdio>

#include "lint/scene_warnings.h"
#include "scene/loader.h"

namespace phong {

void add_no_warnings_flag(CLI::App* cmd, bool& no_warnings) {
  cmd->add_flag("--no-warnings", no_warnings,
                "do not print warnings for likely mistakes in the scene (fov under 1°, a light or the camera inside "
                "an object, objects or lights that affect no pixel, meshes in other units)");
}

void WarningPrinter::print(const Scene& scene, const Output& output) {
  if (!enabled_) return;
  for (const SceneWarning& w : scene_warnings(scene, output)) {
    std::string line = w.format();
    if (printed_.insert(line).second) std::fprintf(stderr, "%s\n", line.c_str());
  }
}

void WarningPrinter::print_file(const std::filesystem::path& scene_file, const std::function<void(Scene&)>& adjust) {
  if (!enabled_) return;
  LoadResult loaded = load_scene_file(scene_file);
  if (!loaded.ok()) return;
  if (adjust) adjust(loaded.scene);
  print(loaded.scene, loaded.scene.output);
}

}  // namespace phong
