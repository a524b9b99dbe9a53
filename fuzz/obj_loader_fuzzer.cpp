// libFuzzer target: the Wavefront OBJ loader (tinyobjloader plus phong's triangulation and
// normal repair). Any byte string must give a mesh or diagnostics, never a crash, a hang or
// undefined behaviour; a mesh it accepts must be well-formed.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "fuzz/mesh_checks.h"
#include "scene/obj_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const phong::ObjLoadResult result = phong::load_obj_text(text, "fuzz.obj");
  if (!result.ok()) {
    if (result.errors.size() > static_cast<std::size_t>(phong::max_obj_errors) + 1)
      __builtin_trap();
    return 0;
  }
  phong::fuzz::check_mesh(result.mesh);
  return 0;
}
