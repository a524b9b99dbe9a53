// Runs the real POV-Ray on one exported pass: no shell (arguments go straight to execvp, so
// no path or scene text is ever interpreted), output and log captured to files.
#pragma once

#include <filesystem>
#include <functional>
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

// One POV-Ray run of a batch: its arguments, files, and the diagnostics of its failure.
struct PovrayJob {
  std::vector<std::string> args;
  std::filesystem::path input, output, log;
  Diagnostics errors;
};

// Ends every POV-Ray process run_povray has running, and stops it from starting more: each is
// the leader of a process group of its own (a wrapper script's children with it), killed
// (SIGKILL) as a group and waited for. For app/interrupts.h's handler of SIGINT, SIGTERM and
// SIGHUP, so that an interrupted `phong validate` leaves no POV-Ray running: async-signal-safe
// (atomics, kill, waitpid). More than kRecordedPovrayRuns at once run without this cover for
// those past that number.
void end_povray_runs();
inline constexpr int kRecordedPovrayRuns = 4096;

// Runs every job, `concurrency` POV-Ray processes at a time (at least 1), calling `done` (from
// the runner's threads, one call at a time) after each. POV-Ray's wall time is mostly idle
// (a 160×120 render: 0.85 s wall for 0.04 s of CPU), so runs overlap almost perfectly.
void run_povray_jobs(const std::filesystem::path& povray, std::vector<PovrayJob>& jobs, int concurrency,
                     const std::function<void()>& done = {});

}  // namespace phong
