// Rewrites tests/scene/invalid/NAME.expected from the loader's actual diagnostics for every
// invalid/NAME.json, after a deliberate change of a message: the test itself never writes its
// expectations. Review the result with `git diff tests/scene/invalid` like code.
//   cmake --build build --target update_invalid_expected && build/tests/scene/update_invalid_expected
// An argument names another folder laid out like tests/scene (a copy, to see what would change).
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>

#include "invalid_catalogue.h"

int main(int argc, char** argv) {
  if (argc > 2) {
    std::fprintf(stderr, "usage: update_invalid_expected [TESTS_SCENE_DIR]\n");
    return 2;
  }
  const std::filesystem::path dir =
      argc == 2 ? std::filesystem::absolute(argv[1]) : phong::test::kSceneTestDir;
  std::error_code error;
  const std::vector<std::string> names = phong::test::catalogue_stems(dir, ".json", error);
  if (error || names.empty()) {
    std::fprintf(stderr, "update_invalid_expected: no scenes in %s/invalid: %s\n", dir.c_str(),
                 error ? error.message().c_str() : "empty folder");
    return 1;
  }
  int changed = 0, status = 0;
  for (const std::string& name : names) {
    bool loaded = false;
    const std::string actual = phong::test::actual_diagnostics(dir, name, loaded);
    if (loaded) {
      std::fprintf(stderr, "invalid/%s.json loads without errors: not written\n", name.c_str());
      status = 1;
      continue;
    }
    const std::filesystem::path path = dir / "invalid" / (name + ".expected");
    std::string before;
    if (std::ifstream in{path, std::ios::binary}) before.assign(std::istreambuf_iterator<char>(in), {});
    if (before == actual) continue;
    std::ofstream out(path, std::ios::binary);
    out << actual;
    if (!out.flush()) {
      std::fprintf(stderr, "%s: cannot write\n", path.c_str());
      status = 1;
      continue;
    }
    std::printf("wrote invalid/%s.expected\n", name.c_str());
    ++changed;
  }
  std::printf("%d of %zu .expected files changed\n", changed, names.size());
  return status;
}
