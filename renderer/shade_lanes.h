// Shading in lanes: the Phong terms of four samples at once, in AVX2 code chosen at run time
// (renderer/simd.h), each sample's bit for bit the Terms of shade_function(plan) (shading.h).
// render.cpp shades each row of a tile's samples so where plan.shade_lanes, before the row's
// pixels sum them.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "renderer/lanes.h"
#include "renderer/shading.h"

namespace phong {

// One sample to shade: what a ShadeFunction takes.
struct SampleToShade {
  const Ray* ray;
  const Hit* hit;  // found
  const Surface* surface;
  const std::uint8_t* shadowed;  // its lights' shadow answers traced ahead (ShadeScratch::shadowed), or null
};

// The Terms of samples shaded in lanes, each component's side by side: component c of term t
// (0 ambient, 1 diffuse, 2 specular) of sample k is values[(3t + c)·stride + k], so four
// samples' are one store.
struct ShadedTerms {
  std::vector<double> values;
  std::size_t stride = 0;  // a multiple of 4

  void resize(std::size_t samples) {
    stride = (samples + 3) & ~std::size_t{3};
    values.resize(9 * stride);
  }
  const double* term(int t, int c) const { return values.data() + static_cast<std::size_t>(3 * t + c) * stride; }
  Terms at(std::size_t k) const {
    return {Color{term(0, 0)[k], term(0, 1)[k], term(0, 2)[k]}, Color{term(1, 0)[k], term(1, 1)[k], term(1, 2)[k]},
            Color{term(2, 0)[k], term(2, 1)[k], term(2, 2)[k]}};
  }
};

// Sample k's Terms into out.at(k) (`out` resized for `count` samples: ShadedTerms::resize), four
// samples at a time in lanes, for a plan with plan.shade_lanes (AVX2), its lights culled or not.
// Each lane does the IEEE operations of shade_function(plan)'s path, in its order: add_light's
// branches become lane masks (a lane whose light is behind, out of reach or shadowed keeps its
// sums), and what a double would compute in a call (safe_length out of range, pow for an exponent
// that is not a whole one up to 1024, f_att) is that call, lane by lane. Shadow rays are traced a
// lane at a time where no answer was traced ahead (with `scratch`'s occluder hints where
// plan.occluder_hints), the same answers as the shading's own.
// std::invalid_argument for a plan without shade_lanes, a scratch made for another plan, or an
// `out` resized for fewer samples.
void shade_in_lanes(const RenderPlan& plan, const SampleToShade* samples, std::size_t count, ShadeScratch& scratch,
                    ShadedTerms& out);

// A light's state for a group of samples, between shade_in_lanes' phases (ShadeScratch::light_lanes).
// Aligned by hand: code compiled for SSE2 (which allocates it) aligns Lanes4 to 16 bytes, where
// the AVX2 code reads it with 32-byte aligned loads.
struct alignas(32) LightLanes {
  Lanes4 L[3], d, NdotL, f_att;
  LaneMask4 lit;  // so far: toward the light (d ≠ 0), in front (N·L > 0), in reach (f_att ≠ 0), unshadowed
};

}  // namespace phong
