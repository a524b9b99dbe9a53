// The reference scene E0 (povray-semantics.md, E0) for the exporter tests, built in C++, and
// its closed-form values in our model.
#pragma once

#include <string>
#include <vector>

#include "../support/scene_builder.h"
#include "scene/scene.h"

namespace phong::test {

// E0 in our terms, every length × k: a 1×1 orthographic view from (0,0,−5k) along +z onto the
// plane z = 0 (normal −z), O = 0.5, Ka = 0.1, Kd = 0.6, Ks = 0.5, n = 10, Ia = 1, one point light
// at (3k,0,−4k), intensity 1. At the hit point P = 0: N = (0,0,−1), V = (0,0,−1),
// L = (3,0,−4)/5 = (0.6,0,−0.8), N·L = 0.8, R = 2(L·N)N − L = (−0.6,0,−0.8), V·R = 0.8, d = 5k.
inline Scene e0_scene(double k = 1) {
  Scene s;
  s.source = "e0.json";
  s.output = {1, 1, 1};
  s.camera = orthographic_camera({0, 0, -5 * k}, {0, 0, 0}, k);
  s.ambient = {1, 1, 1};
  s.background = {0, 0, 0};
  add_material(s, {0.5, 0.5, 0.5}, 0.1, 0.6, 0.5, 10);
  add_plane(s, {0, 0, 0}, {0, 0, -1}, 0);
  add_point_light(s, {3 * k, 0, -4 * k}, {1, 1, 1});
  return s;
}

// Ia·Ka·O = 1·0.1·0.5
inline constexpr double e0_ambient = 0.05;
// Kd·O·(N·L) = 0.6·0.5·0.8
inline constexpr double e0_diffuse = 0.24;
// Ks·(V·R)^n = 0.5·0.8^10
inline constexpr double e0_specular = 0.0536870912;
// Ambient plus one unattenuated light: 0.3436870912.
inline constexpr double e0_value = e0_ambient + e0_diffuse + e0_specular;

}  // namespace phong::test
