// `phong compare SCENE.json IMAGE`: another renderer's image against phong's reference
// (validation/compare_image.h), with idiff's exit status: 0 pass, 1 warning, 2 failure,
// 3 the image's size does not fit the scene, 4 a file cannot be read or the report cannot be
// written (its folder and inputs checked before the comparison: compare_report_problem).
#pragma once

#include <memory>

#include <CLI/CLI.hpp>

namespace phong {

struct CompareCommand;

// Adds the subcommand to `app`; the returned handle lives as long as the program.
std::shared_ptr<CompareCommand> add_compare_command(CLI::App& app);
bool parsed(const CompareCommand& command);
int run_compare(const CompareCommand& command);

}  // namespace phong
