// Formats a POV model (pov_model.h) as POV-Ray 3.7 SDL text. Pure: the model decides every
// value, this file only spells it. Numbers are written with 17 significant digits (they
// round-trip through POV-Ray's strtod exactly) after a finiteness check; text from the scene
// (material and object names) appears only in comments, sanitised to [A-Za-z0-9_ -].
#pragma once

#include <string>
#include <string_view>

#include "povexport/pov_model.h"
#include "scene/diagnostics.h"

namespace phong::pov {

// A number as SDL: 17 significant digits, which POV-Ray's strtod reads back as the same double
// ("0.10000000000000001", "1e+30", "-2.5"), unlike the shortest round trip of scene/text.h's
// format_number for people. Requires a finite value; −0 is written as 0.
std::string sdl_number(double value);

// Keeps [A-Za-z0-9_ -], replaces every other byte by '_', and truncates to 80 characters.
std::string sanitize_comment(std::string_view text);

struct SdlText {
  std::string text;
  Diagnostics errors;  // non-finite numbers, colours beyond float32; the text is unusable then
};

// A pass: header, #include of PovScene::includes, camera, lights, textures, objects.
SdlText write_sdl(const PovScene& scene);

// An include file: `#declare Phong_Mesh_<k> = mesh2 { … }` and nothing else (no #version, no
// texture: the passes that include it give those). `source` names the scene in diagnostics.
SdlText write_declaration(const PovMeshDeclaration& declaration, const std::string& source);

// What the writer accepts as a generated identifier ([A-Za-z_][A-Za-z0-9_]*) and as an include
// file name ([A-Za-z0-9_.-]+, not starting with '.' or '-'); anything else is an error, never
// written.
bool is_sdl_identifier(std::string_view text);
bool is_include_name(std::string_view text);

}  // namespace phong::pov
