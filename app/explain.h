// `phong explain SCENE.json X Y [--sample K] [--json] [--width W] [--height H] [--samples N]`:
// everything the renderer decided for one pixel (renderer/explain.h), as aligned text or JSON.
#pragma once

#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "app/cli.h"

namespace phong {

class ExplainCommand {
 public:
  // Registers the subcommand on `app`.
  explicit ExplainCommand(CLI::App& app);

  bool parsed() const { return cmd_->parsed(); }

  // Prints the explanation on stdout; diagnostics on stderr. Exit status 0, or 1 for a scene
  // that does not load or compile, a pixel outside the image or a sample outside the pixel.
  int run() const;

 private:
  CLI::App* cmd_ = nullptr;
  std::string scene_;
  int x_ = 0, y_ = 0;
  std::optional<int> sample_;
  OutputOverrides overrides_;
  bool json_ = false;
};

}  // namespace phong
