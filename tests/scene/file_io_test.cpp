// replace_files: all or nothing. Each test writes into a fresh folder and then lists it, so a
// leftover temporary or backup (hidden names beside the targets) is seen.
#include "scene/file_io.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>

#include <gtest/gtest.h>

namespace phong {
namespace {

namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("phong-file-io-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::set<std::string> listing(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.insert(e.path().filename().string());
  return names;
}

TEST(ReplaceFiles, WritesEveryFileAndLeavesNothingElse) {
  const fs::path dir = fresh_dir("ok");
  std::ofstream(dir / "a.txt") << "old a";
  const std::string a = "new a", b = "new b";
  EXPECT_TRUE(replace_files({text_file(dir / "a.txt", a), text_file(dir / "b.sh", b, true)}).empty());
  EXPECT_EQ(read(dir / "a.txt"), "new a");
  EXPECT_EQ(read(dir / "b.sh"), "new b");
  EXPECT_NE(fs::status(dir / "b.sh").permissions() & fs::perms::owner_exec, fs::perms::none);
  EXPECT_EQ(listing(dir), (std::set<std::string>{"a.txt", "b.sh"}));
  fs::remove_all(dir);
}

TEST(ReplaceFiles, AFailedWriteChangesNoFileAndLeavesNoTemporary) {
  const fs::path dir = fresh_dir("write-fails");
  std::ofstream(dir / "a.txt") << "old a";
  const std::string a = "new a";
  FileWrite failing{dir / "b.txt", [&](const fs::path& temporary) -> Diagnostics {
                      std::ofstream(temporary) << "half of b";  // a partial file, then the error
                      return {{"b.txt", "disk full"}};
                    }};
  const Diagnostics errors = replace_files({text_file(dir / "a.txt", a), failing});
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].message, "disk full");
  EXPECT_EQ(read(dir / "a.txt"), "old a");
  EXPECT_EQ(listing(dir), (std::set<std::string>{"a.txt"}));
  fs::remove_all(dir);
}

TEST(ReplaceFiles, AFailedRenameChangesNoFile) {
  // The second file's temporary is gone by the time it is renamed (its writer claims a write
  // it did not make), so its rename fails: the first file, already renamed into place, must get
  // its old content back.
  const fs::path dir = fresh_dir("rename-fails");
  std::ofstream(dir / "a.txt") << "old a";
  const std::string a = "new a";
  FileWrite b{dir / "b.txt", [](const fs::path&) -> Diagnostics { return {}; }};
  const Diagnostics errors = replace_files({text_file(dir / "a.txt", a), b});
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(errors[0].message.find("cannot replace the file"), std::string::npos) << errors[0].message;
  EXPECT_EQ(read(dir / "a.txt"), "old a");
  EXPECT_EQ(listing(dir), (std::set<std::string>{"a.txt"}));
  fs::remove_all(dir);
}

// Every target is held to folder_problem before any file is written, with its reason (a text
// file's own write said only "cannot write file"): a missing folder, a folder in a target's
// place. Nothing is written, the first file keeps its content.
TEST(ReplaceFiles, EveryTargetsFolderIsCheckedBeforeAnyWrite) {
  const fs::path dir = fresh_dir("folders");
  std::ofstream(dir / "a.txt") << "old a";
  fs::create_directory(dir / "b.txt");
  const std::string a = "new a", b = "new b";
  for (const fs::path& bad : {dir / "no" / "b.txt", dir / "b.txt"}) {
    const Diagnostics errors = replace_files({text_file(dir / "a.txt", a), text_file(bad, b)});
    ASSERT_EQ(errors.size(), 1u) << bad;
    EXPECT_EQ(format(errors), format(folder_problem(bad))) << bad;
    EXPECT_EQ(read(dir / "a.txt"), "old a") << bad;
    EXPECT_EQ(listing(dir), (std::set<std::string>{"a.txt", "b.txt"})) << bad;
  }
  EXPECT_EQ(format(replace_file(text_file(dir / "no" / "b.txt", b))),
            (dir / "no" / "b.txt").string() + ": error: cannot write: no folder " + (dir / "no").string() + "\n");
  fs::remove_all(dir);
}

TEST(ReplaceFiles, TheTemporaryKeepsTheTargetsExtensionAndFolder) {
  const fs::path dir = fresh_dir("name");
  fs::path seen;
  EXPECT_TRUE(replace_file({dir / "image.exr", [&](const fs::path& temporary) -> Diagnostics {
                              seen = temporary;
                              std::ofstream(temporary) << "x";
                              return {};
                            }})
                  .empty());
  EXPECT_EQ(seen.parent_path(), dir);
  EXPECT_EQ(seen.extension(), ".exr");
  EXPECT_NE(seen.filename(), "image.exr");
  EXPECT_EQ(read(dir / "image.exr"), "x");
  fs::remove_all(dir);
}

// An output that is a symbolic link is written through, as writing to it would: the file at
// the end of its links (a relative link read from its own folder, a chain, a dangling link's
// target, made) gets the content, in its own folder, and every link stays a link. The rename
// over the link made it a file of its own.
TEST(ReplaceFiles, ALinkIsWrittenThroughAndKept) {
  const fs::path dir = fresh_dir("links");
  fs::create_directories(dir / "real");
  fs::create_directories(dir / "links");
  std::ofstream(dir / "real" / "a.txt") << "old a";
  fs::create_symlink("../real/a.txt", dir / "links" / "a.txt");
  fs::create_symlink("a.txt", dir / "links" / "chain.txt");
  fs::create_symlink("../real/new.txt", dir / "links" / "dangling.txt");
  const std::string a = "new a", b = "via the chain", c = "made";
  ASSERT_TRUE(replace_file(text_file(dir / "links" / "a.txt", a)).empty());
  EXPECT_EQ(read(dir / "real" / "a.txt"), "new a");
  ASSERT_TRUE(replace_file(text_file(dir / "links" / "chain.txt", b)).empty());
  EXPECT_EQ(read(dir / "real" / "a.txt"), "via the chain");
  ASSERT_TRUE(replace_file(text_file(dir / "links" / "dangling.txt", c)).empty());
  EXPECT_EQ(read(dir / "real" / "new.txt"), "made");
  EXPECT_EQ(fs::read_symlink(dir / "links" / "a.txt"), "../real/a.txt");
  EXPECT_EQ(fs::read_symlink(dir / "links" / "chain.txt"), "a.txt");
  EXPECT_EQ(fs::read_symlink(dir / "links" / "dangling.txt"), "../real/new.txt");
  EXPECT_EQ(listing(dir / "real"), (std::set<std::string>{"a.txt", "new.txt"}));
  EXPECT_EQ(listing(dir / "links"), (std::set<std::string>{"a.txt", "chain.txt", "dangling.txt"}));
  fs::remove_all(dir);
}

// A replaced file keeps its permission bits, set on the temporary before the rename: 0640 and
// 0755 stay so (the default, 0666 less the umask 022 set here, is 0644, so either would show a
// loss), through a symbolic link too (the mode of the file it leads to); `executable` adds the
// three exec bits to the kept ones, as it adds them to the default (0600 becomes 0711). A new
// file gets the default, 0644. A second
// hard link of a replaced file keeps the old content and mode: the rename gives the name
// written a new file.
TEST(ReplaceFiles, AReplacedFileKeepsItsPermissionBitsAndANewOneGetsTheDefault) {
  const fs::path dir = fresh_dir("modes");
  const mode_t umask_before = ::umask(022);
  // As `ls -l` would say it, so that a failure reads "0644", not a byte dump.
  const auto mode = [](const fs::path& p) {
    char octal[8];
    std::snprintf(octal, sizeof octal, "%04o", static_cast<unsigned>(fs::status(p).permissions() & fs::perms::all));
    return std::string(octal);
  };
  const auto make = [&](const std::string& name, fs::perms perms) {
    std::ofstream(dir / name) << "old";
    fs::permissions(dir / name, perms, fs::perm_options::replace);
  };
  make("group.txt", fs::perms(0640));
  make("tool.sh", fs::perms(0755));
  make("private.sh", fs::perms(0600));
  make("linked.txt", fs::perms(0640));
  fs::create_symlink("linked.txt", dir / "link.txt");
  make("shared.txt", fs::perms(0640));
  fs::create_hard_link(dir / "shared.txt", dir / "other-name.txt");
  const std::string text = "new";
  const Diagnostics errors = replace_files({text_file(dir / "group.txt", text), text_file(dir / "tool.sh", text),
                                            text_file(dir / "private.sh", text, true), text_file(dir / "link.txt", text),
                                            text_file(dir / "shared.txt", text), text_file(dir / "new.txt", text)});
  ::umask(umask_before);
  ASSERT_TRUE(errors.empty()) << format(errors);
  EXPECT_EQ(mode(dir / "group.txt"), "0640");
  EXPECT_EQ(mode(dir / "tool.sh"), "0755");
  EXPECT_EQ(mode(dir / "private.sh"), "0711");
  EXPECT_EQ(mode(dir / "linked.txt"), "0640");
  EXPECT_EQ(mode(dir / "shared.txt"), "0640");
  EXPECT_EQ(mode(dir / "new.txt"), "0644");
  for (const char* name : {"group.txt", "tool.sh", "private.sh", "linked.txt", "shared.txt", "new.txt"})
    EXPECT_EQ(read(dir / name), "new") << name;
  EXPECT_EQ(read(dir / "other-name.txt"), "old");
  EXPECT_EQ(mode(dir / "other-name.txt"), "0640");
  EXPECT_FALSE(fs::equivalent(dir / "shared.txt", dir / "other-name.txt"));
  fs::remove_all(dir);
}

// same_file: the same name, made absolute and normal, or the same file by another name (a
// symbolic or hard link); never a file and a name that does not exist, nor two files.
TEST(SameFile, IsTheSameNameOrTheSameFileByAnotherName) {
  const fs::path dir = fresh_dir("same");
  std::ofstream(dir / "a") << "a";
  std::ofstream(dir / "b") << "b";
  fs::create_symlink(dir / "a", dir / "link");
  fs::create_hard_link(dir / "a", dir / "hard");
  EXPECT_TRUE(same_file(dir / "a", dir / "a"));
  EXPECT_TRUE(same_file(dir / "." / "a", dir / "sub" / ".." / "a"));
  EXPECT_TRUE(same_file(dir / "link", dir / "a"));
  EXPECT_TRUE(same_file(dir / "hard", dir / "a"));
  EXPECT_TRUE(same_file(dir / "new", dir / "new"));  // neither exists: the same name
  EXPECT_FALSE(same_file(dir / "a", dir / "b"));
  EXPECT_FALSE(same_file(dir / "new", dir / "a"));
  fs::remove_all(dir);
}

// folder_problem: what the folders alone decide, for a file in one, in a relative name, in
// place of a folder and in a folder this process may not write (the last only where it is not root, whom access()
// lets write anywhere but on a read-only file system).
TEST(FolderProblem, NamesAMissingFolderAFileInItsPlaceATargetThatIsAFolderAFolderNotWritableAndAReadOnlyFile) {
  const fs::path dir = fresh_dir("folder");
  EXPECT_TRUE(folder_problem(dir / "a.png").empty());
  EXPECT_TRUE(folder_problem("a.png").empty());  // the current folder
  const auto message = [](const fs::path& p) {
    const Diagnostics e = folder_problem(p);
    EXPECT_EQ(e.size(), 1u);
    if (e.size() == 1) {
      EXPECT_EQ(e[0].location, p.string());
    }
    return e.empty() ? std::string() : e[0].message;
  };
  EXPECT_EQ(message(dir / "no" / "a.png"), "cannot write: no folder " + (dir / "no").string());
  std::ofstream(dir / "file") << "x";
  EXPECT_EQ(message(dir / "file" / "a.png"), "cannot write: " + (dir / "file").string() + " is not a folder");
  EXPECT_EQ(message(dir), "cannot write: " + dir.string() + " is a folder");
  fs::create_directory(dir / "locked");
  fs::permissions(dir / "locked", fs::perms::owner_read | fs::perms::owner_exec);
  if (::geteuid() != 0) {
    EXPECT_EQ(message(dir / "locked" / "a.png"),
              "cannot write: no new file can be made in " + (dir / "locked").string() + " (Permission denied)");
  }
  fs::permissions(dir / "locked", fs::perms::owner_all);
  // A read-only file (its mode: root may write anything) is not replaced, nor one a link
  // leads to; a link is judged by its target's folder; a loop of links is refused.
  std::ofstream(dir / "ro.png") << "x";
  fs::permissions(dir / "ro.png", fs::perms::owner_read | fs::perms::group_read | fs::perms::others_read);
  EXPECT_EQ(message(dir / "ro.png"), "is read-only; remove it or make it writable");
  fs::create_symlink("ro.png", dir / "link.png");
  EXPECT_EQ(message(dir / "link.png"), "is read-only; remove it or make it writable (" + (dir / "link.png").string() +
                                           " is a symbolic link to " + (dir / "ro.png").string() + ")");
  fs::create_symlink("nowhere/x.png", dir / "dangling.png");
  EXPECT_EQ(message(dir / "dangling.png"), "cannot write: no folder " + (dir / "nowhere").string() + " (" +
                                               (dir / "dangling.png").string() + " is a symbolic link to " +
                                               (dir / "nowhere" / "x.png").string() + ")");
  fs::create_symlink("loop2", dir / "loop1");
  fs::create_symlink("loop1", dir / "loop2");
  EXPECT_EQ(message(dir / "loop1"), "cannot write: it is a symbolic link in a loop (more than 40 links)");
  fs::permissions(dir / "ro.png", fs::perms::owner_all);
  EXPECT_TRUE(folder_problem(dir / "ro.png").empty());
  EXPECT_TRUE(folder_problem(dir / "link.png").empty());
  fs::remove_all(dir);
}

// What a SIGINT handler does (undo_unfinished_replacements), asked in the middle of the second
// file's write: both temporaries gone, the old file as it was, no new one; and once a
// replacement has finished it no longer undoes it.
TEST(ReplaceFiles, AnInterruptionUndoesWhatIsUnderWayAndNothingFinished) {
  const fs::path dir = fresh_dir("interrupted");
  std::ofstream(dir / "a.txt") << "old a";
  std::vector<fs::path> temporaries;
  bool checked = false;
  const auto writer = [&](const std::string& text, bool interrupt) {
    return [&, text, interrupt](const fs::path& temporary) -> Diagnostics {
      std::ofstream(temporary) << text;
      temporaries.push_back(temporary);
      if (!interrupt) return {};
      undo_unfinished_replacements();
      for (const fs::path& t : temporaries) EXPECT_FALSE(fs::exists(t)) << t;
      EXPECT_EQ(read(dir / "a.txt"), "old a");
      EXPECT_FALSE(fs::exists(dir / "b.txt"));
      checked = true;
      return {{"test", "interrupted"}};  // where a signal would end the process
    };
  };
  EXPECT_FALSE(replace_files({{dir / "a.txt", writer("new a", false)}, {dir / "b.txt", writer("new b", true)}}).empty());
  EXPECT_TRUE(checked);
  EXPECT_EQ(temporaries.size(), 2u);
  EXPECT_EQ(listing(dir), (std::set<std::string>{"a.txt"}));
  ASSERT_TRUE(replace_files({{dir / "a.txt", writer("new a", false)}, {dir / "b.txt", writer("new b", false)}}).empty());
  undo_unfinished_replacements();
  EXPECT_EQ(read(dir / "a.txt"), "new a");
  EXPECT_EQ(read(dir / "b.txt"), "new b");
  EXPECT_EQ(listing(dir), (std::set<std::string>{"a.txt", "b.txt"}));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace phong
