// The one way this project replaces files: each is written under a temporary name beside its
// target (so the rename stays on one file system), then all are renamed into place. A reader
// sees every file either as it was or complete; on any failure no file is new, none is changed
// and no temporary is left. Used by the image writer, the exporter and the validation report.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "scene/diagnostics.h"

namespace phong {

struct FileWrite {
  std::filesystem::path path;
  // Writes the whole content to `temporary` (a fresh name beside `path` with the same
  // extension, which some image plugins check); returns what went wrong, if anything.
  std::function<Diagnostics(const std::filesystem::path& temporary)> write;
  bool executable = false;
};

// All or nothing: the files are renamed into place only once every one is written. A target
// that existed is first kept under a backup name, so that a failed rename can put every file
// back. Before any is written, each target is held to folder_problem. A target that is a
// symbolic link is written through, as writing to it would: the file at the end of its links
// is the one replaced, in its own folder, and the links stay (a rename over the link made it
// a file of its own). A replaced file's permission bits (rwx for owner, group and others) carry
// over to the new one, `executable` adding the exec bits; a new file has the default mode
// (0666 less the umask); either is owned as any file this process makes, not by the replaced
// file's owner. A target with other hard links is replaced under the name written only: that
// name gets a new file, its other names keep the old content. The rename is what makes the
// replacement atomic (a reader sees the old file or the new, never a half-written one);
// writing into the shared file in place would reach every name but lose that.
Diagnostics replace_files(const std::vector<FileWrite>& files);

// One file whose content is `text`, which must outlive the replace_files call.
FileWrite text_file(std::filesystem::path path, const std::string& text, bool executable = false);

inline Diagnostics replace_file(FileWrite file) { return replace_files({std::move(file)}); }

// Undoes every replace_files under way in this copy of the code (the executable's, or the
// image module's: image_library.h), as its own failure would: temporaries removed, replaced
// files put back from their backups, new ones removed. Async-signal-safe (unlink and rename
// alone), for a handler of SIGINT or SIGTERM that then lets the signal end the process
// (app/interrupts.h). A set of more than kUndoableFiles files at once, across calls, is
// written without this cover for the files past that number.
void undo_unfinished_replacements();
inline constexpr int kUndoableFiles = 64;

// Why a file could not be written at `path` before anything is written, or nothing: its folder
// (".": the current one) does not exist, is not a folder, or this process may not make files
// in it (a read-only file system included); `path` is a folder itself (the rename into place
// would fail); or it is an existing file that is read-only (its mode lets no one write it, or
// this process may not: replacing it would drop what its owner protected; "remove it or make
// it writable"). Of a symbolic link, its target's (replace_files writes through links); a loop
// of links is refused. Checked by replace_files' users before long work whose result would
// otherwise be lost at the end (`phong render` before a render), and by replace_files itself.
Diagnostics folder_problem(const std::filesystem::path& path);

// Whether writing `output` would replace the file `input`: the same name once made absolute
// and normal, or the same file reached by another (a link, a second name). For commands that
// refuse to write over their own inputs (render, export-pov, merge, import).
bool same_file(const std::filesystem::path& output, const std::filesystem::path& input);

}  // namespace phong
