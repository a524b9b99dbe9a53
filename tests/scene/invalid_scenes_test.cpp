// The invalid-scene catalogue: every invalid/NAME.json fails to load with exactly the diagnostics
// in invalid/NAME.expected, byte for byte. Scenes are loaded as "invalid/NAME.json" from
// tests/scene, so that is how messages name them; "$DIR" in an .expected file stands for the
// absolute path of tests/scene (mesh errors show resolved absolute paths).
// To (re)write the .expected files from the actual output, run the tests with
// PHONG_UPDATE_EXPECTED=1 and review the diff: message quality is reviewed like code.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "scene/loader.h"

namespace phong {
namespace {

namespace fs = std::filesystem;

const fs::path test_dir = PHONG_SCENE_TEST_DIR;

std::vector<std::string> stems_with_extension(const std::string& extension) {
  std::vector<std::string> names;
  std::error_code status;
  for (const fs::directory_entry& entry : fs::directory_iterator(test_dir / "invalid", status)) {
    if (entry.is_regular_file() && entry.path().extension() == extension)
      names.push_back(entry.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

std::string read_all(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void replace_all(std::string& s, const std::string& from, const std::string& to) {
  if (from.empty()) return;
  for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size()))
    s.replace(at, from.size(), to);
}

class InvalidScene : public testing::TestWithParam<std::string> {};

TEST_P(InvalidScene, ReportsExactlyTheExpectedDiagnostics) {
  fs::current_path(test_dir);
  const std::string name = GetParam();
  const LoadResult result = load_scene_file(fs::path("invalid") / (name + ".json"));
  EXPECT_FALSE(result.ok()) << "invalid/" << name << ".json loaded without errors";
  std::string actual = format(result.errors);
  replace_all(actual, fs::current_path().string(), "$DIR");

  const fs::path expected_path = test_dir / "invalid" / (name + ".expected");
  if (std::getenv("PHONG_UPDATE_EXPECTED")) {
    std::ofstream(expected_path, std::ios::binary) << actual;
    return;
  }
  ASSERT_TRUE(fs::exists(expected_path)) << "invalid/" << name << ".json has no invalid/" << name
                                         << ".expected; its actual diagnostics are:\n"
                                         << actual;
  EXPECT_EQ(read_all(expected_path), actual) << "for invalid/" << name << ".json";
}

std::string test_name(const testing::TestParamInfo<std::string>& info) {
  std::string name = info.param;
  for (char& c : name) {
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  }
  return name;
}

INSTANTIATE_TEST_SUITE_P(Catalogue, InvalidScene, testing::ValuesIn(stems_with_extension(".json")),
                         test_name);

TEST(InvalidSceneCatalogue, EveryExpectedFileHasItsScene) {
  const std::vector<std::string> scenes = stems_with_extension(".json");
  for (const std::string& name : stems_with_extension(".expected")) {
    EXPECT_TRUE(std::binary_search(scenes.begin(), scenes.end(), name))
        << "invalid/" << name << ".expected has no invalid/" << name << ".json";
  }
}

TEST(InvalidSceneCatalogue, EverySceneHasItsExpectedFile) {
  const std::vector<std::string> expected = stems_with_extension(".expected");
  for (const std::string& name : stems_with_extension(".json")) {
    EXPECT_TRUE(std::binary_search(expected.begin(), expected.end(), name))
        << "invalid/" << name << ".json has no invalid/" << name << ".expected";
  }
}

TEST(InvalidSceneCatalogue, CoversAtLeastThirtyErrors) {
  EXPECT_GE(stems_with_extension(".json").size(), 30u);
}

}  // namespace
}  // namespace phong
