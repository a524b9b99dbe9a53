// The image functions as the executable sees them (image_library.h): each waits for the
// module loaded in the background and calls its implementation.
#include <dlfcn.h>

#include <cstdio>
#include <cstdlib>
#include <future>
#include <string>

#include "image/image_library.h"

namespace phong {

namespace {

struct Loaded {
  const ImageFunctions* functions = nullptr;
  std::string error;
};

// The module sits beside the executable (CMake puts it there).
std::filesystem::path module_path() {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return (ec ? std::filesystem::path(".") : exe.parent_path()) / kImageModule;
}

Loaded load_module() {
  const std::filesystem::path path = module_path();
  // RTLD_LAZY: functions are bound on first call, only data relocations at load.
  void* handle = dlopen(path.c_str(), RTLD_LAZY | RTLD_LOCAL);
  if (handle == nullptr) return {nullptr, std::string("cannot load the image library: ") + dlerror()};
  using Entry = const ImageFunctions* (*)();
  auto entry = reinterpret_cast<Entry>(dlsym(handle, "phong_image_functions"));
  if (entry == nullptr) return {nullptr, path.string() + " is not phong's image library: " + dlerror()};
  return {entry(), {}};
}

// Started by the first call (the static is initialised once, thread-safely).
const std::shared_future<Loaded>& loading() {
  static const std::shared_future<Loaded> future = std::async(std::launch::async, load_module).share();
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

void start_loading_image_library() { loading(); }

Diagnostics image_library_ready() {
  const Loaded& loaded = loading().get();
  if (loaded.functions == nullptr) return {{module_path().string(), loaded.error}};
  return {};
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

ImageData box_downsample(const ImageData& image, int factor) { return functions().box_downsample(image, factor); }

Diagnostics write_heatmap(const ImageData& a, const ImageData& b, std::span<const std::uint8_t> pixel_class,
                          std::span<const HeatmapClass> classes, double full_scale, const std::filesystem::path& path) {
  return functions().write_heatmap(a, b, pixel_class, classes, full_scale, path);
}

}  // namespace phong
