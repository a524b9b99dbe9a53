// The invalid-scene catalogue (tests/scene/invalid/): its scene names, and the diagnostics the
// loader gives for one of them, in the form its NAME.expected file holds. Shared by the test
// (invalid_scenes_test.cpp), which compares the two, and by the tool that rewrites the
// .expected files (update_invalid_expected.cpp), so both mean the same text.
#pragma once

#include <algorithm>
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

#include "scene/loader.h"

namespace phong::test {

inline const std::filesystem::path kSceneTestDir = PHONG_SCENE_TEST_DIR;

// The stems of DIR/invalid/*<extension>, DIR a copy of tests/scene, sorted; empty if the folder
// cannot be read (error says why).
inline std::vector<std::string> catalogue_stems(const std::filesystem::path& dir, const std::string& extension,
                                                std::error_code& error) {
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(dir / "invalid", error)) {
    if (entry.is_regular_file() && entry.path().extension() == extension)
      names.push_back(entry.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

inline void replace_all(std::string& s, const std::string& from, const std::string& to) {
  if (from.empty()) return;
  for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size()))
    s.replace(at, from.size(), to);
}

// The loader's diagnostics for DIR/invalid/NAME.json, loaded by the relative name
// "invalid/NAME.json" from DIR (the current directory is set to it), with DIR's absolute path
// written as "$DIR" (mesh errors show resolved absolute paths). `loaded` tells whether the scene
// loaded at all.
inline std::string actual_diagnostics(const std::filesystem::path& dir, const std::string& name, bool& loaded) {
  std::filesystem::current_path(dir);
  const LoadResult result = load_scene_file(std::filesystem::path("invalid") / (name + ".json"));
  loaded = result.ok();
  std::string text = format(result.errors);
  replace_all(text, std::filesystem::current_path().string(), "$DIR");
  return text;
}

}  // namespace phong::test
