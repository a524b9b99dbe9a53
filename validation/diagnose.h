// Diagnosis: why another renderer's image of a scene differs from phong's, in words a person
// acts on. The image is fitted on the interior pixels (edges excluded) against phong's own term
// layers, and named hypotheses (an encoding slip, Blinn–Phong instead of Phong, missing
// shadows, …) are tested by rendering or recomputing the variant and measuring whether it
// explains the image: the residual before and after. Each finding has a stable code
// (docs/testing-your-renderer.md lists them). A correct image gives no finding.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "scene/scene.h"

namespace phong {

struct DiagnosisFinding {
  std::string code;         // "encoding", "blinn_phong", "missing_shadows", "specular_without_light",
                            // "no_face_forward", "pixel_offset", "mirrored", "fov_axis", "attenuation_model",
                            // "term_gain", "object_color", "light_direction", "normal_transform",
                            // "shadows_beyond_light", "shadow_acne"
  std::string message;      // one sentence: what the image shows and what to check in the renderer
  int light = -1;           // the light concerned, or -1
  double residual_before = 0;  // RMS difference over the interior pixels, linear, before the hypothesis
  double residual_after = 0;   // the same with the hypothesis applied
  std::string parameter;    // what the fit found, e.g. "exponent 35", "factor 0.5", "1/d²"; may be empty
  double value = 0;         // the number behind `parameter` where there is one (exponent, factor), else 0
};

// The image under test, linear RGB (3 floats a pixel, row 0 at the top), at the size and
// samples of `scene.output`; `interior[p]` is 1 for the pixels to compare (not an edge).
struct ImageUnderTest {
  int width = 0, height = 0;
  std::vector<float> rgb;
  std::vector<std::uint8_t> interior;
  // phong's own image of the scene at this size (its colour layer, as render() makes it), where
  // the caller has rendered it already; empty: diagnose() renders it.
  std::vector<float> reference;
};

// The most samples (interior pixels × samples per pixel) a diagnosis traces: ~1.1 GB of
// geometry and layers. A larger image is diagnosed on an even spread of 16×16 blocks of its
// interior pixels, as many as that allows.
inline constexpr std::size_t kDiagnosisSamples = std::size_t{1} << 22;

// Findings, the most explaining first (largest drop in residual). Renders phong variants of
// `scene` with `threads` threads. step_done, if set, is called on the calling thread after each
// of its steps (the geometry, then each hypothesis: `total` in all), for a progress display.
std::vector<DiagnosisFinding> diagnose(const Scene& scene, const ImageUnderTest& image, int threads = 0,
                                       const std::function<void(int done, int total)>& step_done = {},
                                       std::size_t max_samples = kDiagnosisSamples);

}  // namespace phong
