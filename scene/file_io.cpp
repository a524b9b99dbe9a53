#include "scene/file_io.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstring>
#include <random>

namespace fs = std::filesystem;

namespace phong {

namespace {

// What undo_unfinished_replacements must undo for one file of a replace_files under way: its
// paths as C strings (a signal handler may not allocate), and how far it has come. A slot is
// taken by a compare-and-swap of `state` from kFree to kFilling, and published (kActive) once
// its paths are set; the writer then moves `stage` on, and frees the slot when done.
struct UndoSlot {
  static constexpr int kFree = 0, kFilling = 1, kActive = 2;
  std::atomic<int> state{kFree};
  // 0: the temporary may exist; 1: a backup of the target may exist too; 2: the temporary may
  // have been renamed over the target (kept as the backup if `had_target`). Each is set just
  // before its step, so a signal between the two finds the files at most one step behind,
  // which the undo's unlinks and rename allow for (a missing file is no harm).
  std::atomic<int> stage{0};
  bool had_target = false;
  char tmp[PATH_MAX]{}, backup[PATH_MAX]{}, target[PATH_MAX]{};
};
// Constant-initialised (zeros, in .bss): its 786 KB are never written, so never resident,
// but for the slots taken (in the executable and again in the image module).
constinit UndoSlot undo_slots[kUndoableFiles];

bool copy_path(char (&to)[PATH_MAX], const fs::path& from) {
  const std::string& s = from.native();
  if (s.size() >= PATH_MAX) return false;
  std::memcpy(to, s.c_str(), s.size() + 1);
  return true;
}

// A slot for one file (tmp, backup and target as replace_files names them), or null where
// every slot is taken or a path is too long.
UndoSlot* take_undo_slot(const fs::path& tmp, const fs::path& backup, const fs::path& target) {
  for (UndoSlot& slot : undo_slots) {
    int expected = UndoSlot::kFree;
    if (!slot.state.compare_exchange_strong(expected, UndoSlot::kFilling)) continue;
    slot.stage.store(0);
    slot.had_target = false;
    if (!copy_path(slot.tmp, tmp) || !copy_path(slot.backup, backup) || !copy_path(slot.target, target)) {
      slot.state.store(UndoSlot::kFree);
      return nullptr;
    }
    slot.state.store(UndoSlot::kActive);
    return &slot;
  }
  return nullptr;
}

void free_undo_slot(UndoSlot* slot) {
  if (slot != nullptr) slot->state.store(UndoSlot::kFree);
}

// ".<stem>.tmp<pid>-<n><extension>" beside the target: hidden, unique within and across
// processes, and with the target's extension last.
fs::path temporary_for(const fs::path& target, const std::string& tag) {
  std::string name = ".";
  name += target.filename().stem().string();
  name += ".tmp";
  name += tag;
  name += target.extension().string();
  return target.parent_path() / name;
}

// The file writing `path` replaces: the end of its chain of symbolic links (a relative one read
// from its link's folder, a dangling one's target all the same), or `path` itself; empty for a
// chain of more than 40 links (Linux's own limit: a loop).
fs::path link_target(const fs::path& path) {
  fs::path p = path;
  for (int links = 0; links <= 40; ++links) {
    std::error_code ec;
    if (!fs::is_symlink(fs::symlink_status(p, ec))) return p;
    const fs::path to = fs::read_symlink(p, ec);
    if (ec) return p;  // gone since: the write sees what is there then
    p = to.is_absolute() ? to : p.parent_path() / to;
  }
  return {};
}

// An existing file that may not be written: this process may not (access), or, as root may
// write anything, its mode lets no one.
bool read_only(const fs::path& file, const fs::file_status& status) {
  constexpr fs::perms writable = fs::perms::owner_write | fs::perms::group_write | fs::perms::others_write;
  return (status.permissions() & writable) == fs::perms::none || ::access(file.c_str(), W_OK) != 0;
}

}  // namespace

FileWrite text_file(fs::path path, const std::string& text, bool executable) {
  FileWrite f;
  f.executable = executable;
  // Through the system calls, not a stream, whose failure keeps no reason (a full disk, a file
  // over the size limit): the reason is said as an image write's is.
  f.write = [&text, where = path.string()](const fs::path& temporary) -> Diagnostics {
    const auto failed = [&where](int error) -> Diagnostics {
      return {{where, std::string("cannot write: ") + std::strerror(error)}};
    };
    const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
    if (fd < 0) return failed(errno);
    for (std::size_t done = 0; done < text.size();) {
      const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {
        const int error = n < 0 ? errno : ENOSPC;
        ::close(fd);
        return failed(error);
      }
      done += static_cast<std::size_t>(n);
    }
    if (::close(fd) != 0) return failed(errno);
    return {};
  };
  f.path = std::move(path);
  return f;
}

Diagnostics folder_problem(const fs::path& path) {
  const std::string where = path.string();
  const fs::path target = link_target(path);
  if (target.empty()) return {{where, "cannot write: it is a symbolic link in a loop (more than 40 links)"}};
  // A link is written through: what counts is its target's folder and its target.
  const std::string link = target == path ? "" : " (" + where + " is a symbolic link to " + target.string() + ")";
  const fs::path folder = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  std::error_code ec;
  const fs::file_status status = fs::status(folder, ec);
  if (!fs::exists(status)) return {{where, "cannot write: no folder " + folder.string() + link}};
  if (!fs::is_directory(status)) return {{where, "cannot write: " + folder.string() + " is not a folder" + link}};
  if (::access(folder.c_str(), W_OK | X_OK) != 0)
    return {{where, "cannot write: no new file can be made in " + folder.string() + " (" + std::strerror(errno) + ")" +
                        link}};
  const fs::file_status file = fs::status(target, ec);
  if (fs::is_directory(file)) return {{where, "cannot write: " + target.string() + " is a folder" + link}};
  if (fs::exists(file) && read_only(target, file))
    return {{where, "is read-only; remove it or make it writable" + link}};
  return {};
}

bool same_file(const fs::path& output, const fs::path& input) {
  std::error_code ec;
  if (fs::absolute(output, ec).lexically_normal() == fs::absolute(input, ec).lexically_normal()) return true;
  return fs::equivalent(output, input, ec);  // false (an error) where either does not exist
}

Diagnostics replace_files(const std::vector<FileWrite>& files) {
  // Unique per process (pid), per call (counter) and per copy of this code: the OIIO module
  // carries its own copy, with its own counter, hence the random part.
  static std::atomic<unsigned> counter{0};
  static const unsigned copy = std::random_device{}();
  const std::string tag = std::to_string(static_cast<long>(::getpid())) + "-" + std::to_string(copy % 1000000u) + "-" +
                          std::to_string(counter++);
  struct Slot {
    fs::path target;  // the file replaced: files[i].path, or where its links lead (link_target)
    fs::path tmp, backup;
    bool written = false, backed_up = false, renamed = false;
    UndoSlot* undo = nullptr;  // for a signal's undo_unfinished_replacements, if a slot was free
  };
  // What the folders alone refuse (folder_problem), for every file before any is written: a
  // later file's missing folder is then said before the earlier files' writes, not after them.
  for (const FileWrite& f : files)
    if (Diagnostics e = folder_problem(f.path); !e.empty()) return e;
  std::vector<Slot> slots(files.size());
  // Every return frees the signal handler's slots (after undo(), which has done their work).
  struct FreeUndoSlots {
    std::vector<Slot>& slots;
    ~FreeUndoSlots() {
      for (Slot& s : slots) free_undo_slot(s.undo);
    }
  } free_undo_slots{slots};
  const auto undo = [&] {
    std::error_code ec;
    for (std::size_t i = files.size(); i-- > 0;) {
      Slot& s = slots[i];
      if (s.renamed) {
        if (s.backed_up) fs::rename(s.backup, s.target, ec);
        else fs::remove(s.target, ec);
      }
      if (s.written && !s.renamed) fs::remove(s.tmp, ec);
      if (s.backed_up && !s.renamed) fs::remove(s.backup, ec);
    }
  };
  for (std::size_t i = 0; i < files.size(); ++i) {
    Slot& s = slots[i];
    s.target = link_target(files[i].path);  // not empty: folder_problem refused a loop
    s.tmp = temporary_for(s.target, tag + "-" + std::to_string(i));
    s.backup = temporary_for(s.target, tag + "-" + std::to_string(i) + ".old");
    s.undo = take_undo_slot(s.tmp, s.backup, s.target);
    s.written = true;  // whatever write() left is removed on failure
    Diagnostics errors = files[i].write(s.tmp);
    if (!errors.empty()) {
      undo();
      return errors;
    }
    // The new file gets the replaced file's permission bits (one made 0640 or 0755 stays so),
    // set on the temporary so that it never appears under the target's name with others; a new
    // target keeps the default, 0666 less the umask. Not the set-user-ID, set-group-ID or sticky
    // bits: a file rewritten by another program should not keep privileges granted to its old
    // content, as cp does not. A file system that refuses modes (FAT) leaves the default, as
    // before: the content matters more than its mode.
    std::error_code ec;
    if (const fs::file_status old = fs::status(s.target, ec); fs::exists(old))
      fs::permissions(s.tmp, old.permissions() & fs::perms::all, fs::perm_options::replace, ec);
    if (files[i].executable)
      fs::permissions(s.tmp, fs::perms::owner_exec | fs::perms::group_exec | fs::perms::others_exec,
                      fs::perm_options::add, ec);
  }
  for (std::size_t i = 0; i < files.size(); ++i) {
    Slot& s = slots[i];
    std::error_code ec;
    if (!fs::exists(fs::symlink_status(s.target, ec))) continue;
    if (s.undo != nullptr) {
      s.undo->had_target = true;
      s.undo->stage.store(1);
    }
    fs::create_hard_link(s.target, s.backup, ec);
    if (ec) {
      ec.clear();
      fs::copy_file(s.target, s.backup, ec);
    }
    if (ec) {
      undo();
      return {{files[i].path.string(), "cannot keep the existing file while replacing it: " + ec.message()}};
    }
    s.backed_up = true;
  }
  for (std::size_t i = 0; i < files.size(); ++i) {
    std::error_code ec;
    if (slots[i].undo != nullptr) slots[i].undo->stage.store(2);
    fs::rename(slots[i].tmp, slots[i].target, ec);
    if (ec) {
      undo();
      return {{files[i].path.string(), "cannot replace the file: " + ec.message()}};
    }
    slots[i].renamed = true;
  }
  // Done: from here on a signal leaves the new files (the slots are freed first).
  for (Slot& s : slots) {
    free_undo_slot(s.undo);
    s.undo = nullptr;
  }
  std::error_code ec;
  for (const Slot& s : slots)
    if (s.backed_up) fs::remove(s.backup, ec);
  return {};
}

void undo_unfinished_replacements() {
  for (UndoSlot& slot : undo_slots) {
    if (slot.state.load() != UndoSlot::kActive) continue;
    switch (slot.stage.load()) {
      case 2:  // renamed, or about to be: the old file back, or the new one gone
        if (slot.had_target) ::rename(slot.backup, slot.target);
        else ::unlink(slot.target);
        ::unlink(slot.tmp);
        break;
      case 1:
        ::unlink(slot.backup);
        ::unlink(slot.tmp);
        break;
      default:
        ::unlink(slot.tmp);
    }
  }
}

}  // namespace phong
