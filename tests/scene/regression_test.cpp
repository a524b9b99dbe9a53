// Regression inputs for the loaders: every file in regression/ once crashed, hung or exhausted
// memory in a loader (found by fuzzing or by hand, see docs/robustness.md). Each must now load
// or give diagnostics that name a location, quickly; none may crash (the sanitizer build of
// .ci/run runs this too). scene_*.json go through the scene loader, obj_*.obj through the OBJ
// loader, mesh_*.ply/.stl/.off/.gltf/.glb through load_mesh_file (a mesh_file_fuzzer artifact
// is its format byte and the file: drop the first byte and name it by the format the byte picks).
// A new fuzz artifact needs no code: copy it here with a telling name.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

#include "scene/loader.h"
#include "scene/mesh_file.h"
#include "scene/obj_loader.h"

namespace phong {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> regression_files() {
  std::vector<std::string> names;
  std::error_code status;
  for (const fs::directory_entry& e : fs::directory_iterator(fs::path(PHONG_SCENE_TEST_DIR) / "regression", status))
    if (e.is_regular_file()) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

class LoaderRegression : public testing::TestWithParam<std::string> {};

TEST_P(LoaderRegression, LoadsOrReportsLocatedDiagnosticsQuickly) {
  const fs::path path = fs::path(PHONG_SCENE_TEST_DIR) / "regression" / GetParam();
  const auto start = std::chrono::steady_clock::now();
  Diagnostics errors;
  if (const auto format = mesh_format_of(path)) {
    const MeshLoadResult r = load_mesh_file(path, *format);
    errors = r.errors;
    if (r.ok()) {
      for (const glm::ivec3& t : r.mesh.indices)
        for (int k = 0; k < 3; ++k) {
          ASSERT_GE(t[k], 0);
          ASSERT_LT(t[k], static_cast<int>(r.mesh.positions.size()));
        }
    }
  } else {
    errors = load_scene_file(path).errors;
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  for (const Diagnostic& d : errors) {
    EXPECT_FALSE(d.location.empty()) << d.format();
    EXPECT_FALSE(d.message.empty()) << d.format();
  }
  // Generous for the sanitizer build; the release build takes well under a second.
  EXPECT_LT(seconds, 20.0) << GetParam() << " took " << seconds << " s";
}

// The inputs this suite was written for (docs/robustness.md): the folder must hold them, so the
// parametrised test above cannot pass by finding nothing to run.
TEST(LoaderRegressionInputs, TheFolderHoldsEveryKnownInput) {
  const std::vector<std::string> found = regression_files();
  for (const char* name : {"obj_degenerate_face_9000_corners.obj", "obj_many_degenerate_faces.obj",
                           "obj_zigzag_polygon_3000_corners.obj", "scene_deep_array.json", "scene_deep_in_name.json",
                           "scene_deep_in_objects.json", "scene_deep_object.json", "scene_mesh_file_is_dev_zero.json"})
    EXPECT_TRUE(std::binary_search(found.begin(), found.end(), std::string(name)))
        << "regression/" << name << " is missing";
}

INSTANTIATE_TEST_SUITE_P(Inputs, LoaderRegression, testing::ValuesIn(regression_files()),
                         [](const testing::TestParamInfo<std::string>& p) {
                           std::string n;
                           for (const char c : p.param) n += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
                           return n;
                         });

}  // namespace
}  // namespace phong
