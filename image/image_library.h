// phong's executable does not link OpenImageIO: Debian's libOpenImageIO pulls in 262 shared
// libraries (OpenCV, FFmpeg, GDAL, …) whose loading and symbol resolution took ~0.35 s of
// every run, more than a simple scene takes to trace. The image functions of image_io.h and
// compare.h are therefore also built into a module, libphong-oiio.so (beside the executable in
// the build tree, in PREFIX/lib/phong/ once installed: image_module_paths()), which the
// executable starts loading on a thread of its own as main() begins, so that the
// loading overlaps parsing the scene, building the BVH and tracing. Tests and tools link
// phong_image directly and never see this.
#pragma once

#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "image/compare.h"
#include "image/image_io.h"

namespace phong {

// The table the module hands out: pointers to its (OIIO-linked) implementations.
struct ImageFunctions {
  Diagnostics (*write_image)(const ImageLayers&, const std::filesystem::path&, const WriteOptions&);
  bool (*read_image)(const std::filesystem::path&, ImageData&, Diagnostics&);
  ErrorStats (*compare_images)(const ImageData&, const ImageData&, std::span<const std::uint8_t>, double,
                               std::span<const double>);
  ImageData (*box_downsample)(const ImageData&, int);
  Diagnostics (*write_heatmap)(const ImageData&, const ImageData&, std::span<const std::uint8_t>,
                               std::span<const HeatmapClass>, double, const std::filesystem::path&);
  Diagnostics (*encode_image)(const ImageLayers&, const std::string&, const WriteOptions&, std::vector<unsigned char>&,
                              const std::string&);
  ImageLibraryVersion (*image_library_version)();
  Diagnostics (*check_image_output)(const std::filesystem::path&, const WriteOptions&);
  Diagnostics (*check_image_encoding)(const std::string&, const WriteOptions&, const std::string&);
  void (*undo_unfinished_replacements)();  // the module's own copy's (scene/file_io.h)
};

// The module's one exported symbol.
extern "C" const ImageFunctions* phong_image_functions();
inline constexpr const char* kImageModule = "libphong-oiio.so";

// Where the executable looks for the module, in order: beside itself (the build tree), then
// at the install layout's path relative to it (bin/ → lib/phong/, CMake's
// PHONG_INSTALL_MODULEDIR), so that a moved or copied install prefix still finds it. Both are
// found from /proc/self/exe, i.e. with symbolic links to the executable resolved.
std::vector<std::filesystem::path> image_module_paths();

// The module that loaded (after image_library_ready() returned no error), else empty.
std::filesystem::path loaded_image_module();

// In the executable (phong_image_deferred): begin loading the module on a background thread.
// Idempotent. The functions of image_io.h and compare.h wait for it; call
// image_library_ready() before the first of them to turn a failed load into a diagnostic.
void start_loading_image_library();
Diagnostics image_library_ready();
// Whether the load has finished (either way), without waiting for it.
bool image_library_loaded();
// The module's undo_unfinished_replacements (its image writes' files), if it has loaded;
// async-signal-safe (app/interrupts.h), so it does not wait for the load.
void undo_unfinished_image_writes();

}  // namespace phong
