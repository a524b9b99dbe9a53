// Writes the synthetic report folder of report_fixture.h into the folder given, for
// html_check.py to open in a browser: report_fixture DIR.
#include <cstdio>

#include "report_fixture.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s REPORT_DIR\n", argv[0]);
    return 2;
  }
  const std::filesystem::path dir = argv[1];
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  phong::test::write_report_fixture(dir);
  std::printf("%s\n", (dir / "index.html").c_str());
  return std::filesystem::exists(dir / "index.html") ? 0 : 1;
}
