// What an interrupted `phong` leaves: SIGINT (Ctrl-C), SIGTERM (a scheduler's cancel, `kill`)
// and SIGHUP end the process as they would anyway, with their usual exit status, but first
// end every POV-Ray process `phong validate` has running (validation/povray_runner.h,
// end_povray_runs: killed and waited for, where they ran on after phong had ended) and undo
// every file replacement under way (scene/file_io.h, undo_unfinished_replacements), so that an
// image or export written when the signal came leaves no hidden temporary behind and the file
// it was replacing stays as it was.
#pragma once

namespace phong {

// Installs the handlers, for each of those signals whose handling is still the default (one
// ignored by the caller, under nohup say, stays ignored). Called once, from main().
void undo_writes_on_interrupt();

}  // namespace phong
