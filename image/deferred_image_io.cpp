// The image functions as the executable sees them (image_library.h): each waits for the
// module loaded in the background and calls its implementation.
#include <dlfcn.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <future>
#include <string>

#include "image/image_library.h"

namespace phong {

namespace {

struct Loaded {
  const ImageFunctions* functions = nullptr;
  std::filesystem::path path;  // the module that loaded, or the one that failed to
  std::string error;
};

std::filesystem::path executable_folder() {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::filesystem::path(".") : exe.parent_path();
}

// The first candidate that exists is loaded; its failure (a missing OpenImageIO library, say)
// is the error, rather than a search on past it.
Loaded load_module() {
  const std::vector<std::filesystem::path> candidates = image_module_paths();
  const auto found = std::find_if(candidates.begin(), candidates.end(), [](const std::filesystem::path& p) {
    std::error_code ec;
    return std::filesystem::exists(p, ec);
  });
  if (found == candidates.end())
    return {nullptr, candidates.front(),
            "cannot load the image library: not beside the executable, nor at " + candidates.back().string() +
                ": install phong with `cmake --install BUILD --prefix PREFIX` (it goes to PREFIX/" +
                PHONG_INSTALL_MODULEDIR + "/) and move or copy the whole prefix, or keep " + kImageModule +
                " beside the executable"};
  const std::filesystem::path& path = *found;
  // RTLD_LAZY: functions are bound on first call, only data relocations at load.
  void* handle = dlopen(path.c_str(), RTLD_LAZY | RTLD_LOCAL);
  if (handle == nullptr) return {nullptr, path, std::string("cannot load the image library: ") + dlerror()};
  using Entry = const ImageFunctions* (*)();
  auto entry = reinterpret_cast<Entry>(dlsym(handle, "phong_image_functions"));
  if (entry == nullptr) return {nullptr, path, path.string() + " is not phong's image library: " + dlerror()};
  return {entry(), path, {}};
}

// The module's functions once loaded, for a signal handler (which may not wait on the future).
std::atomic<const ImageFunctions*> loaded_functions{nullptr};

// Started by the first call (the static is initialised once, thread-safely).
const std::shared_future<Loaded>& loading() {
  static const std::shared_future<Loaded> future = std::async(std::launch::async, [] {
                                                     Loaded loaded = load_module();
                                                     loaded_functions = loaded.functions;
                                                     return loaded;
                                                   }).share();
  return future;
}

const ImageFunctions& functions() {
  const Loaded& loaded = loading().get();
  if (loaded.functions == nullptr) {  // image_library_ready() was not asked first: a bug in main()
    std::fprintf(stderr, "phong: error: %s\n", loaded.error.c_str());
    std::abort();
  }
  return *loaded.functions;
}

}  // namespace

std::vector<std::filesystem::path> image_module_paths() {
  const std::filesystem::path folder = executable_folder();
  return {folder / kImageModule, (folder / PHONG_MODULE_FROM_BINDIR / kImageModule).lexically_normal()};
}

void start_loading_image_library() { loading(); }

Diagnostics image_library_ready() {
  const Loaded& loaded = loading().get();
  if (loaded.functions == nullptr) return {{loaded.path.string(), loaded.error}};
  return {};
}

void undo_unfinished_image_writes() {
  if (const ImageFunctions* f = loaded_functions.load(); f != nullptr) f->undo_unfinished_replacements();
}

bool image_library_loaded() { return loading().wait_for(std::chrono::seconds(0)) == std::future_status::ready; }

std::filesystem::path loaded_image_module() {
  const Loaded& loaded = loading().get();
  return loaded.functions != nullptr ? loaded.path : std::filesystem::path();
}

Diagnostics write_image(const ImageLayers& image, const std::filesystem::path& path, const WriteOptions& options) {
  return functions().write_image(image, path, options);
}

bool read_image(const std::filesystem::path& path, ImageData& out, Diagnostics& errors) {
  return functions().read_image(path, out, errors);
}

ErrorStats compare_images(const ImageData& a, const ImageData& b, std::span<const std::uint8_t> mask, double unit,
                          std::span<const double> thresholds) {
  return functions().compare_images(a, b, mask, unit, thresholds);
}

Diagnostics encode_image(const ImageLayers& image, const std::string& format, const WriteOptions& options,
                         std::vector<unsigned char>& bytes, const std::string& where) {
  return functions().encode_image(image, format, options, bytes, where);
}

Diagnostics check_image_output(const std::filesystem::path& path, const WriteOptions& options) {
  return functions().check_image_output(path, options);
}

Diagnostics check_image_encoding(const std::string& format, const WriteOptions& options, const std::string& where) {
  return functions().check_image_encoding(format, options, where);
}

ImageLibraryVersion image_library_version() { return functions().image_library_version(); }

ImageData box_downsample(const ImageData& image, int factor) { return functions().box_downsample(image, factor); }

Diagnostics write_heatmap(const ImageData& a, const ImageData& b, std::span<const std::uint8_t> pixel_class,
                          std::span<const HeatmapClass> classes, double full_scale, const std::filesystem::path& path) {
  return functions().write_heatmap(a, b, pixel_class, classes, full_scale, path);
}

}  // namespace phong
