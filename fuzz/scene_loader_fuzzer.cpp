// libFuzzer target: the JSON scene loader. Any byte string must give either a Scene or
// diagnostics, never a crash, a hang, undefined behaviour or an unbounded allocation.
// The text is parsed as if it were a file in tests/scene/invalid/, so that mesh references
// such as "models/triangle.obj" resolve to the small OBJ files kept there.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "scene/loader.h"

#ifndef PHONG_FUZZ_SCENE_DIR
#error "PHONG_FUZZ_SCENE_DIR must name the folder the fuzzed scenes pretend to be in"
#endif

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const phong::LoadResult result =
      phong::load_scene_text(text, PHONG_FUZZ_SCENE_DIR "/fuzz.json");
  // Every diagnostic must name a location and say something.
  for (const phong::Diagnostic& d : result.errors)
    if (d.location.empty() || d.message.empty()) __builtin_trap();
  return 0;
}
