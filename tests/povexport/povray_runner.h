// Runs the real POV-Ray on the passes of an export and reads its 16-bit PNGs as raw integers
// (ignoring the gAMA chunk), for the end-to-end tests. POV-Ray is looked up at run time
// ($PHONG_POVRAY, else `povray` on PATH), oiiotool on PATH; tests skip when one is absent,
// except in CI (CI=true), where a missing tool is a failure.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "../support/requirements.h"
#include "povexport/exporter.h"

namespace phong::test {

struct Image16 {
  int width = 0;
  int height = 0;
  std::vector<std::uint16_t> rgb;  // row 0 at the top, 3 channels
  std::uint16_t at(int x, int y, int c) const {
    return rgb[(static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)) * 3 +
               static_cast<std::size_t>(c)];
  }
};

std::optional<std::filesystem::path> find_povray();
std::optional<std::filesystem::path> find_on_path(const std::string& program);

// The raw 16-bit samples of a PNG16 (no gamma), or nullopt with `error` set.
std::optional<Image16> read_png16(const std::filesystem::path& path, std::string& error);

// Renders every pass of e (concurrently: POV-Ray spends most of a tiny render asleep, ~0.7 s)
// in a fresh folder under /tmp, running POV-Ray from that folder with relative file names, as
// OUT.sh does. Fills `error` with POV-Ray's log and the SDL on failure; the folder is kept then.
struct Renders {
  std::vector<Image16> images;  // one per pass, in order
  std::string error;
  std::filesystem::path folder;
};
Renders render_passes(const pov::Export& e, const std::string& test_name);  // includes beside the passes

// POV-Ray's 16-bit encoding of a linear value (docs/model.md, "Header and output"): round to nearest, clipped.
std::uint16_t quantize16(double value);

// Σ over the beauty passes of the raw 16-bit sample, for 1-sample-per-pixel exports.
int sum_beauty(const pov::Export& e, const Renders& r, int x, int y, int c);

}  // namespace phong::test

// One LSB of 16-bit output: POV-Ray computes colours in float32, so a value on a rounding tie
// may land one step away (docs/model.md, "Geometry and float32 data").
inline constexpr int kOneLsb16 = 1;

#define PHONG_REQUIRE_TOOL(found, what) PHONG_REQUIRE(found, what)
#define PHONG_REQUIRE_POVRAY() \
  PHONG_REQUIRE_TOOL(::phong::test::find_povray(), "POV-Ray (no `povray` on PATH and PHONG_POVRAY unset)")
#define PHONG_REQUIRE_OIIOTOOL() PHONG_REQUIRE_TOOL(::phong::test::find_on_path("oiiotool"), "oiiotool (OpenImageIO)")
