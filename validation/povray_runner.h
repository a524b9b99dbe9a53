// Runs the real POV-Ray on one exported pass: no shell (arguments go straight to execvp, so
// no path or scene text is ever interpreted), output and log captured to files.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "scene/diagnostics.h"

namespace phong {

// The povray executable found on PATH (or $PHONG_POVRAY), or an empty path.
std::filesystem::path find_povray();

// Runs `povray args...` (which read `input` and write `output`), logging to `log`. Returns the
// diagnostics of a failure, with the tail of POV-Ray's log.
Diagnostics run_povray(const std::filesystem::path& povray, std::vector<std::string> args,
                       const std::filesystem::path& input, const std::filesystem::path& output,
                       const std::filesystem::path& log);

}  // namespace phong
