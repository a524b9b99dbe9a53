// The reference scene E0 (docs/model.md, "A worked example") for the exporter tests, built in C++, and
// its closed-form values in our model.
#pragma once

#include <string>
#include <vector>

#include <glm/vec4.hpp>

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

// A scene that needs several passes and shares a mesh: 16×12 pixels, 2×2 samples, a windowed
// light (its own pass; bright enough for highlights above 1) and a point light with shadows, a
// floor plane, a sphere, and one octahedron mesh (smooth normals) used by two objects, the
// second moved and with another material, plus a flat-shaded triangle mesh of its own.
inline Scene multipass_mesh_scene() {
  Scene s;
  s.source = "multipass.json";
  s.output = {16, 12, 2};
  s.camera.position = {0.4, 1.2, 5};
  s.camera.look_at = {0, 0, 0};
  s.camera.fov = 50;
  s.ambient = {0.3, 0.3, 0.3};
  s.background = {0.05, 0.1, 0.2};
  const int red = add_material(s, {0.9, 0.2, 0.1}, 0.2, 0.7, 0.5, 20);
  const int grey = add_material(s, {0.6, 0.6, 0.6}, 0.3, 0.8, 0.1, 5);
  add_plane(s, {0, -1, 0}, {0, 1, 0}, grey);
  add_sphere(s, {-1.3, -0.3, 0}, 0.7, red);
  const std::vector<Vec3> octa = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  const std::vector<glm::ivec3> faces = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  add_mesh(s, octa, octa, faces, red);
  last_object(s).transform[3] = glm::dvec4(0.6, 0, 0.3, 1);
  add_mesh(s, octa, octa, faces, grey);
  Mat4& b = last_object(s).transform;
  b[0][0] = b[1][1] = b[2][2] = 0.5;
  b[3] = glm::dvec4(1.6, 0.2, -1, 1);
  add_mesh(s, {{-2, 1, -2}, {2, 1, -2}, {0, 2.5, -2}}, {}, {{0, 1, 2}}, grey);
  add_point_light(s, {1.5, 2.5, 2}, {1.8, 1.6, 1.5}).attenuation = Windowed{6, 2};
  add_point_light(s, {-3, 4, 3}, {0.5, 0.5, 0.6});
  return s;
}

}  // namespace phong::test
