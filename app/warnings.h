// The scene warnings of lint/scene_warnings.h on the command line: one line each on stderr,
// "FILE#/POINTER: warning: …", never changing the exit status; --no-warnings silences them.
#pragma once

#include <filesystem>
#include <functional>
#include <set>
#include <string>

#include <CLI/CLI.hpp>

#include "scene/scene.h"

namespace phong {

// Adds --no-warnings to a subcommand.
void add_no_warnings_flag(CLI::App* cmd, bool& no_warnings);

// Prints each warning line once per run (a scene rendered at several sizes warns once).
class WarningPrinter {
 public:
  explicit WarningPrinter(bool enabled) : enabled_(enabled) {}

  // The warnings of a loaded scene rendered at `output`.
  void print(const Scene& scene, const Output& output);
  // Loads the file (adjusted as the command adjusts it) and prints its warnings; a file that
  // does not load prints nothing here (the command reports its errors itself).
  void print_file(const std::filesystem::path& scene_file, const std::function<void(Scene&)>& adjust = {});

 private:
  bool enabled_;
  std::set<std::string> printed_;
};

}  // namespace phong
