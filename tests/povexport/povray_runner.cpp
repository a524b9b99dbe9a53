// Renders exported passes for the end-to-end tests with the harness's own POV-Ray runner
// (validation/povray_runner.h) and image reader, concurrently.
#include "povray_runner.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <thread>

#include <unistd.h>

#include "image/image_io.h"
#include "validation/povray_runner.h"

namespace phong::test {

std::optional<std::filesystem::path> find_povray() {
  const std::filesystem::path p = phong::find_povray();
  if (p.empty()) return std::nullopt;
  return p;
}

std::optional<std::filesystem::path> find_on_path(const std::string& program) {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "/usr/bin:/bin");
  for (std::string dir; std::getline(dirs, dir, ':');) {
    const std::filesystem::path candidate = std::filesystem::path(dir.empty() ? "." : dir) / program;
    if (::access(candidate.c_str(), X_OK) == 0) return candidate;
  }
  return std::nullopt;
}

std::uint16_t quantize16(double value) {
  const double v = value < 0 ? 0 : value > 1 ? 1 : value;
  return static_cast<std::uint16_t>(std::floor(v * 65535.0 + 0.5));
}

// The 16-bit samples of a PNG16, read as stored (no gamma).
std::optional<Image16> read_png16(const std::filesystem::path& path, std::string& error) {
  ImageData data;
  Diagnostics errors;
  if (!read_image(path, data, errors) || data.channels < 3) {
    error = errors.empty() ? path.string() + ": expected RGB" : format(errors);
    return std::nullopt;
  }
  Image16 img;
  img.width = data.width;
  img.height = data.height;
  for (std::size_t p = 0; p < static_cast<std::size_t>(data.width) * static_cast<std::size_t>(data.height); ++p)
    for (std::size_t c = 0; c < 3; ++c)
      img.rgb.push_back(static_cast<std::uint16_t>(
          std::lround(data.pixels[p * static_cast<std::size_t>(data.channels) + c] * 65535.0f)));
  return img;
}

Renders render_passes(const pov::Export& e, const std::string& test_name) {
  Renders r;
  const auto povray = find_povray();
  if (!povray) {
    r.error = "povray not found";
    return r;
  }
  r.folder = std::filesystem::path("/tmp") / ("phong_povexport_" + test_name + "_" + std::to_string(::getpid()));
  std::error_code ec;
  std::filesystem::remove_all(r.folder, ec);
  std::filesystem::create_directories(r.folder, ec);
  if (ec) {
    r.error = "cannot create " + r.folder.string();
    return r;
  }
  if (const Diagnostics inc = pov::write_includes(e, r.folder); !inc.empty()) {
    r.error = format(inc);
    return r;
  }
  const std::size_t n = e.passes.size();
  std::vector<Diagnostics> failures(n);
  std::vector<std::thread> threads;
  for (std::size_t i = 0; i < n; ++i) {
    const pov::Pass& pass = e.passes[i];
    const std::filesystem::path stem = r.folder / pass.name;
    std::ofstream(stem.string() + ".pov") << pass.sdl;
    threads.emplace_back([&, i, stem] {
      const std::filesystem::path in = stem.string() + ".pov", out = stem.string() + ".png";
      failures[i] = run_povray(*povray, pov::povray_arguments(e.passes[i], in, out), in, out, stem.string() + ".log");
    });
  }
  for (std::thread& t : threads) t.join();
  for (std::size_t i = 0; i < n; ++i) {
    const std::string stem = e.passes[i].name;
    if (!failures[i].empty()) {
      r.error += "povray failed on pass " + stem + ": " + format(failures[i]) + "\nSDL:\n" + e.passes[i].sdl;
      continue;
    }
    std::string error;
    auto img = read_png16(r.folder / (stem + ".png"), error);
    if (!img) {
      r.error += error + "\n";
      continue;
    }
    r.images.push_back(std::move(*img));
  }
  if (r.error.empty()) std::filesystem::remove_all(r.folder, ec);
  return r;
}

int sum_beauty(const pov::Export& e, const Renders& r, int x, int y, int c) {
  int sum = 0;
  for (std::size_t i = 0; i < e.passes.size() && i < r.images.size(); ++i)
    if (e.passes[i].kind == pov::PassKind::beauty) sum += r.images[i].at(x, y, c);
  return sum;
}

}  // namespace phong::test
