// The invalid-scene catalogue: every invalid/NAME.json fails to load with exactly the diagnostics
// in invalid/NAME.expected, byte for byte. Scenes are loaded as "invalid/NAME.json" from
// tests/scene, so that is how messages name them; "$DIR" in an .expected file stands for the
// absolute path of tests/scene (mesh errors show resolved absolute paths).
// The test never writes an .expected file, whatever the environment: after a deliberate change of
// a message, rewrite them with the separate tool and review the diff like code:
//   cmake --build build --target update_invalid_expected && build/tests/scene/update_invalid_expected
//   git diff tests/scene/invalid
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "invalid_catalogue.h"

namespace phong {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> stems_with_extension(const std::string& extension) {
  std::error_code error;  // a missing folder gives no names, which the catalogue tests catch
  return test::catalogue_stems(test::kSceneTestDir, extension, error);
}

std::string read_all(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The switch the test once honoured by rewriting every .expected file (and passing): now it
// only makes the test fail, so a run with it set can never report the catalogue as checked.
constexpr const char* kRetiredUpdateSwitch = "PHONG_UPDATE_EXPECTED";

class InvalidScene : public testing::TestWithParam<std::string> {};

TEST_P(InvalidScene, ReportsExactlyTheExpectedDiagnostics) {
  ASSERT_EQ(std::getenv(kRetiredUpdateSwitch), nullptr)
      << kRetiredUpdateSwitch << " is set: this test does not rewrite its expectations; run "
      << "build/tests/scene/update_invalid_expected instead, then this test without it";
  const std::string name = GetParam();
  bool loaded = false;
  const std::string actual = test::actual_diagnostics(test::kSceneTestDir, name, loaded);
  EXPECT_FALSE(loaded) << "invalid/" << name << ".json loaded without errors";

  const fs::path expected_path = test::kSceneTestDir / "invalid" / (name + ".expected");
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

TEST(InvalidSceneCatalogue, TheUpdateSwitchIsNotSet) {
  EXPECT_EQ(std::getenv(kRetiredUpdateSwitch), nullptr)
      << kRetiredUpdateSwitch << " no longer rewrites the .expected files; use update_invalid_expected";
}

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
  std::error_code error;
  EXPECT_GE(test::catalogue_stems(test::kSceneTestDir, ".json", error).size(), 30u);
  EXPECT_FALSE(error) << "tests/scene/invalid: " << error.message();
}

}  // namespace
}  // namespace phong
