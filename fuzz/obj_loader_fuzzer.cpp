// libFuzzer target: the Wavefront OBJ loader (tinyobjloader plus phong's triangulation and
// normal repair). Any byte string must give a mesh or diagnostics, never a crash, a hang or
// undefined behaviour; a mesh it accepts must be well-formed.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "scene/obj_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const phong::ObjLoadResult result = phong::load_obj_text(text, "fuzz.obj");
  if (!result.ok()) {
    if (result.errors.size() > static_cast<std::size_t>(phong::max_obj_errors) + 1)
      __builtin_trap();
    return 0;
  }
  const phong::Mesh& mesh = result.mesh;
  const auto count = static_cast<int>(mesh.positions.size());
  if (!mesh.normals.empty() && mesh.normals.size() != mesh.positions.size()) __builtin_trap();
  for (const phong::Vec3& p : mesh.positions)
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) __builtin_trap();
  for (const phong::Vec3& n : mesh.normals)
    if (!std::isfinite(n.x) || !std::isfinite(n.y) || !std::isfinite(n.z)) __builtin_trap();
  for (const auto& t : mesh.indices)
    for (int k = 0; k < 3; ++k)
      if (t[k] < 0 || t[k] >= count) __builtin_trap();
  return 0;
}
