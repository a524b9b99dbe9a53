// POV-Ray process handling and PNG reading for the end-to-end tests.
#include "povray_runner.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <thread>

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <OpenImageIO/imageio.h>

namespace phong::test {

std::optional<std::filesystem::path> find_povray() {
  if (const char* env = std::getenv("PHONG_POVRAY"); env != nullptr && *env != '\0') {
    if (::access(env, X_OK) == 0) return std::filesystem::path(env);
    return std::nullopt;
  }
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path != nullptr ? path : "/usr/local/bin:/usr/bin:/bin");
  for (std::string dir; std::getline(dirs, dir, ':');) {
    const std::filesystem::path candidate = std::filesystem::path(dir.empty() ? "." : dir) / "povray";
    if (::access(candidate.c_str(), X_OK) == 0) return candidate;
  }
  return std::nullopt;
}

std::uint16_t quantize16(double value) {
  const double v = value < 0 ? 0 : value > 1 ? 1 : value;
  return static_cast<std::uint16_t>(std::floor(v * 65535.0 + 0.5));
}

namespace {

// Runs povray with `args` in `folder`, output to `log`; returns the exit status (−1 on failure).
int run(const std::filesystem::path& povray, const std::vector<std::string>& args, const std::filesystem::path& folder,
        const std::filesystem::path& log) {
  std::vector<std::string> argv_storage{povray.string()};
  argv_storage.insert(argv_storage.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : argv_storage) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) return -1;
  if (pid == 0) {
    if (::chdir(folder.c_str()) != 0) ::_exit(127);
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      ::dup2(fd, 1);
      ::dup2(fd, 2);
      ::close(fd);
    }
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  int status = 0;
  if (::waitpid(pid, &status, 0) != pid) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::optional<Image16> read_png16(const std::filesystem::path& path, std::string& error) {
  auto in = OIIO::ImageInput::open(path.string());
  if (!in) {
    error = "cannot open " + path.string() + ": " + OIIO::geterror();
    return std::nullopt;
  }
  const OIIO::ImageSpec& spec = in->spec();
  if (spec.nchannels < 3) {
    error = path.string() + ": expected RGB";
    return std::nullopt;
  }
  std::vector<std::uint16_t> all(static_cast<std::size_t>(spec.width) * static_cast<std::size_t>(spec.height) *
                                 static_cast<std::size_t>(spec.nchannels));
  // Raw integer samples: OIIO does not apply the PNG's gAMA chunk to integer data.
  if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::UINT16, all.data())) {
    error = path.string() + ": " + in->geterror();
    return std::nullopt;
  }
  Image16 img;
  img.width = spec.width;
  img.height = spec.height;
  for (std::size_t p = 0; p < static_cast<std::size_t>(spec.width) * static_cast<std::size_t>(spec.height); ++p)
    for (std::size_t c = 0; c < 3; ++c) img.rgb.push_back(all[p * static_cast<std::size_t>(spec.nchannels) + c]);
  return img;
}

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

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
  const std::size_t n = e.passes.size();
  std::vector<int> status(n, -1);
  std::vector<std::thread> threads;
  for (std::size_t i = 0; i < n; ++i) {
    const pov::Pass& pass = e.passes[i];
    const std::string stem = pass.name;
    std::ofstream(r.folder / (stem + ".pov")) << pass.sdl;
    threads.emplace_back([&, i, stem] {
      status[i] = run(*povray, pov::povray_arguments(e.passes[i], stem + ".pov", stem + ".png"), r.folder,
                      r.folder / (stem + ".log"));
    });
  }
  for (std::thread& t : threads) t.join();
  for (std::size_t i = 0; i < n; ++i) {
    const std::string stem = e.passes[i].name;
    if (status[i] != 0) {
      r.error += "povray failed on pass " + stem + " (status " + std::to_string(status[i]) + "):\n" +
                 slurp(r.folder / (stem + ".log")) + "\nSDL:\n" + e.passes[i].sdl;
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
