// The command line's own errors, as the README's exit-status table promises: any misuse (an
// unknown command, option or extra argument, a missing argument or option, a bad value) prints
// what is wrong and the command's usage line to stderr and exits 1; --help and --version print
// to stdout and exit 0. An unknown command is met with the nearest one (scene/text.h's
// "did you mean" rule, the loader's):  phong: error: unknown command "rendr"; did you mean "render"?
#pragma once

#include <functional>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "scene/scene.h"

namespace phong {

// The command-line overrides of the scene's "output": --width, --height, --samples.
struct OutputOverrides {
  std::optional<int> width, height, samples;

  void add_to(CLI::App* cmd);
  void apply(Scene& scene) const;
  // The options given that set the image's size, as typed ("--width 640 --height 480"), or "":
  // for image_size_problem (scene/loader.h).
  std::string size_options() const;
};

// CLI::Range(min, max) for a count (--samples, --width, --threads, …), which first says so where
// the value is not a whole number: "--samples: must be a whole number, got 2.5", where Range
// said "Value 2.5 not in range 1 to 64". Its help is Range's ("INT in [1 - 64]").
CLI::Validator whole_number_in(int min, int max);

// A whole number in decimal, as written (no leading 0, which CLI11 would read as octal, no 0x):
// for an int argument whose range is checked later with a message of its own (explain's X, Y).
// whole_number_in checks the same first.
CLI::Validator whole_number();

// The check of an option whose value has a form of its own ("--crop X0,Y0,X1,Y1"): a value
// `parses` refuses is command-line misuse, "--crop: 1,2,3 is not X0,Y0,X1,Y1: …" with the
// usage line, refused before any work. `form` says what is expected, with an example.
CLI::Validator value_of_form(std::function<bool(const std::string&)> parses, const std::string& form);

// Parses argv into `app` (whose subcommands are registered). An exit status when the process
// should end now (0 after --help/--version, 1 after misuse); nothing when a command is to run.
std::optional<int> parse_command_line(CLI::App& app, int argc, const char* const* argv);

// "Usage: phong render SCENES... -o OUTPUT [--width WIDTH] …", made from the options CLI11
// knows (so it cannot drift from them), wrapped at 100 columns. --help shows it too.
std::string usage_line(const CLI::App& command);

}  // namespace phong
