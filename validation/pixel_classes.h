// Which pixels may legitimately differ between phong and POV-Ray, decided sample by sample
// from phong's own render: for every sample of the N×N grid, the primary hit and every light's
// decisions (lit or not, shadowed or not) are replayed against POV-Ray's documented tolerances
// (docs/model.md, "POV-Ray 3.7 semantics"). A decision that would come out differently inside
// one of those bands puts the sample, and so its pixel, in that band's class. It also yields
// the object id of every sample and the largest value of any sample, for the harness's range.
// It does not compare anything with POV-Ray: the harness does (validation/harness.cpp).
#pragma once

#include <cstdint>
#include <vector>

#include "scene/scene.h"
#include "validation/harness.h"

namespace phong {

// POV-Ray's absolute tolerances, in POV units (the exporter scales scene lengths by `scale`).
struct PovTolerances {
  double scale = 1;             // POV length = scale × scene length
  double shadow_band = 1e-3;    // occluders count only at shadow_band < t < d − shadow_band
  double min_depth = 1e-4;      // primary hits need t ≥ min_depth …
  double max_depth = 1e7;       // … and t < max_depth
  double light_skip = 1e-10;    // a light is skipped where N·L < light_skip
};

inline constexpr std::uint8_t class_bit(PixelClass c) { return static_cast<std::uint8_t>(1u << static_cast<unsigned>(c)); }

struct SampleClasses {
  int width = 0, height = 0, samples = 1;  // the image; the grid is (N·W) × (N·H)
  std::vector<int> ids;                    // per sample, row-major on the grid: object index, −1 background
  double max_sample = 0;                   // largest channel of any sample's colour (background included)
  // Per pixel: the classes of its samples that do not depend on a light (near_camera, grazing
  // primary rays), and the union over lights of the light-dependent ones.
  std::vector<std::uint8_t> primary, lights;
  // Per pixel and light, only where not 0: (pixel, light, classes), sorted.
  struct LightEntry {
    std::uint32_t pixel = 0;
    std::int32_t light = 0;
    std::uint8_t classes = 0;
  };
  std::vector<LightEntry> per_light;

  // The classes of pixel p that matter for a comparison of `light` (−1: the ambient term, no
  // light; −2: the whole image, every light).
  std::uint8_t classes_for(std::size_t pixel, int light) const;
};

inline constexpr int kAllLights = -2;

SampleClasses classify_samples(const Scene& scene, const PovTolerances& pov, int threads);

}  // namespace phong
