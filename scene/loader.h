// Loads a scene written in the phong JSON format (scenes/README.md, scenes/phong-scene.schema.json)
// into a Scene. All format knowledge lives behind this header: the renderer never sees JSON.
// Returns every error it finds (up to a cap), in document order; it never prints or exits.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "scene/diagnostics.h"
#include "scene/scene.h"

namespace phong {

struct LoadResult {
  Scene scene;          // meaningful only when errors is empty
  Diagnostics errors;
  bool ok() const { return errors.empty(); }
};

// The largest image a scene or the command line may ask for: each side, and pixels in all
// (the colour layer alone of 2^26 pixels is 768 MiB of floats).
inline constexpr int kMaxImageSide = 16384;
inline constexpr long long kMaxImagePixels = 1LL << 26;
// The largest radius of a sphere, cylinder, cone or disc: the renderer squares radii, and the
// distances of their size between a camera or light some radii away and the object, and a
// square overflows a double beyond sqrt(1.8e308) = 1.3e154; this leaves 10^4 radii of room.
inline constexpr double kMaxRadius = 1e150;
// The largest and smallest scale factor of an object's composite transform: how long it makes
// any of the object's unit axes, and how short any of the world's comes from (scene/loader.cpp,
// transform()). The renderer inverts a transform's 3×3 part, dividing by its determinant, the
// product of three scale factors, which overflows a double beyond (1.8e308)^(1/3) = 5.6e102
// each and leaves its normal range below (2.2e-308)^(1/3) = 2.8e-103 each: in a scene scaled as
// a whole, every kind it inverts rendered as at scale 1 up to 1e102 and down to 1e-102, and
// vanished at 1e103 and 1e-103. These leave 10^2.7 of room; a radius is also held to kMaxRadius
// as scaled.
inline constexpr double kMaxScale = 1e100, kMinScale = 1e-100;

// Why an image of width × height pixels (sides already within 1…kMaxImageSide) is refused,
// or an empty string if it is not.
std::string image_size_error(long long width, long long height);
// The same for the image a command renders, at the size it renders (the loader checks each
// side only, as a command may replace the scene's size), said before anything is allocated:
// nothing, or one error at the scene's "output" (SCENE#/output) where `output` has the scene's
// own size (`asked` empty), else at the scene file, naming the options that set the size
// (`asked`: "--size 640x480", "--width 20000").
Diagnostics image_size_problem(const std::filesystem::path& scene, const Output& output, const std::string& asked);

// Whether the upper-left 3×3 block of an affine matrix is singular by the rule of the "matrix"
// transform step: |det| ≤ 1e-12 × the product of its row lengths (Hadamard's bound), a
// scale-free measure of how close the rows are to dependent. `determinant` receives det.
bool singular_matrix(const Mat4& m, double* determinant = nullptr);

// Reads and parses the file. Mesh files are resolved relative to its folder.
LoadResult load_scene_file(const std::filesystem::path& path);

// Parses text as if it were the file `path` (which names it in messages and anchors mesh paths).
LoadResult load_scene_text(std::string_view text, const std::filesystem::path& path);

// The format's variants as the loader's tables define them (scene/loader.cpp), in scene.h's
// order: for the test that holds the JSON Schema and the format page to the loader.
struct FormatVariant {
  std::string name;               // an object's "type" or an attenuation "model": the kName
  std::vector<std::string> keys;  // its own keys (an object's besides common_object_keys())
};
std::vector<FormatVariant> object_kinds();
std::vector<std::string> common_object_keys();  // "type", "name", "material", "transform"
std::vector<FormatVariant> attenuation_models();  // keys: the parameters, besides "model"

}  // namespace phong
