#include "scene/file_io.h"

#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <random>

namespace fs = std::filesystem;

namespace phong {

namespace {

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

}  // namespace

FileWrite text_file(fs::path path, const std::string& text, bool executable) {
  FileWrite f;
  f.executable = executable;
  f.write = [&text, where = path.string()](const fs::path& temporary) -> Diagnostics {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    out.close();
    if (!out) return {{where, "cannot write file"}};
    return {};
  };
  f.path = std::move(path);
  return f;
}

Diagnostics folder_problem(const fs::path& path) {
  const fs::path folder = path.parent_path().empty() ? fs::path(".") : path.parent_path();
  std::error_code ec;
  const fs::file_status status = fs::status(folder, ec);
  const std::string where = path.string();
  if (!fs::exists(status)) return {{where, "cannot write: no folder " + folder.string()}};
  if (!fs::is_directory(status)) return {{where, "cannot write: " + folder.string() + " is not a folder"}};
  if (::access(folder.c_str(), W_OK | X_OK) != 0)
    return {{where, "cannot write: no new file can be made in " + folder.string() + " (" + std::strerror(errno) + ")"}};
  if (fs::is_directory(path, ec)) return {{where, "cannot write: " + where + " is a folder"}};
  return {};
}

Diagnostics replace_files(const std::vector<FileWrite>& files) {
  // Unique per process (pid), per call (counter) and per copy of this code: the OIIO module
  // carries its own copy, with its own counter, hence the random part.
  static std::atomic<unsigned> counter{0};
  static const unsigned copy = std::random_device{}();
  const std::string tag = std::to_string(static_cast<long>(::getpid())) + "-" + std::to_string(copy % 1000000u) + "-" +
                          std::to_string(counter++);
  struct Slot {
    fs::path tmp, backup;
    bool written = false, backed_up = false, renamed = false;
  };
  std::vector<Slot> slots(files.size());
  const auto undo = [&] {
    std::error_code ec;
    for (std::size_t i = files.size(); i-- > 0;) {
      Slot& s = slots[i];
      if (s.renamed) {
        if (s.backed_up) fs::rename(s.backup, files[i].path, ec);
        else fs::remove(files[i].path, ec);
      }
      if (s.written && !s.renamed) fs::remove(s.tmp, ec);
      if (s.backed_up && !s.renamed) fs::remove(s.backup, ec);
    }
  };
  for (std::size_t i = 0; i < files.size(); ++i) {
    Slot& s = slots[i];
    s.tmp = temporary_for(files[i].path, tag + "-" + std::to_string(i));
    s.written = true;  // whatever write() left is removed on failure
    Diagnostics errors = files[i].write(s.tmp);
    if (!errors.empty()) {
      undo();
      return errors;
    }
    if (files[i].executable) {
      std::error_code ec;
      fs::permissions(s.tmp, fs::perms::owner_exec | fs::perms::group_exec | fs::perms::others_exec,
                      fs::perm_options::add, ec);
    }
  }
  for (std::size_t i = 0; i < files.size(); ++i) {
    Slot& s = slots[i];
    std::error_code ec;
    const fs::file_status st = fs::symlink_status(files[i].path, ec);
    if (fs::is_directory(st)) {
      undo();
      return {{files[i].path.string(), "cannot write file: it is a directory"}};
    }
    if (!fs::exists(st)) continue;
    s.backup = temporary_for(files[i].path, tag + "-" + std::to_string(i) + ".old");
    fs::create_hard_link(files[i].path, s.backup, ec);
    if (ec) {
      ec.clear();
      fs::copy_file(files[i].path, s.backup, ec);
    }
    if (ec) {
      undo();
      return {{files[i].path.string(), "cannot keep the existing file while replacing it: " + ec.message()}};
    }
    s.backed_up = true;
  }
  for (std::size_t i = 0; i < files.size(); ++i) {
    std::error_code ec;
    fs::rename(slots[i].tmp, files[i].path, ec);
    if (ec) {
      undo();
      return {{files[i].path.string(), "cannot replace the file: " + ec.message()}};
    }
    slots[i].renamed = true;
  }
  std::error_code ec;
  for (const Slot& s : slots)
    if (s.backed_up) fs::remove(s.backup, ec);
  return {};
}

}  // namespace phong
