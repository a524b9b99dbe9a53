// Scene values for the exporter tests, built in C++ (not through the JSON loader), and the
// closed-form values of the reference scene E0 (povray-semantics.md, E0) in our model.
#pragma once

#include <string>
#include <vector>

#include "scene/scene.h"

namespace phong::test {

inline int add_material(Scene& s, Color color, double ka, double kd, double ks, double n, std::string name = "") {
  Material m;
  m.name = std::move(name);
  m.color = color;
  m.ka = ka;
  m.kd = kd;
  m.ks = ks;
  m.n = n;
  s.materials.push_back(m);
  return static_cast<int>(s.materials.size()) - 1;
}

template <typename T>
T& add_object(Scene& s, std::vector<T>& kind_vector, ObjectKind kind, int material, std::string name = "") {
  T obj;
  obj.material = material;
  obj.object = static_cast<int>(s.objects.size());
  s.objects.push_back({kind, static_cast<int>(kind_vector.size()), std::move(name)});
  kind_vector.push_back(obj);
  return kind_vector.back();
}

inline Sphere& add_sphere(Scene& s, Vec3 c, double r, int material) {
  Sphere& o = add_object(s, s.spheres, ObjectKind::sphere, material);
  o.center = c;
  o.radius = r;
  return o;
}

inline Plane& add_plane(Scene& s, Vec3 point, Vec3 normal, int material) {
  Plane& o = add_object(s, s.planes, ObjectKind::plane, material);
  o.point = point;
  o.normal = normal;
  return o;
}

inline Box& add_box(Scene& s, Vec3 lo, Vec3 hi, int material) {
  Box& o = add_object(s, s.boxes, ObjectKind::box, material);
  o.min = lo;
  o.max = hi;
  return o;
}

inline Triangle& add_triangle(Scene& s, Vec3 a, Vec3 b, Vec3 c, int material) {
  Triangle& o = add_object(s, s.triangles, ObjectKind::triangle, material);
  o.vertices[0] = a;
  o.vertices[1] = b;
  o.vertices[2] = c;
  return o;
}

inline Mesh& add_mesh(Scene& s, std::vector<Vec3> positions, std::vector<Vec3> normals, std::vector<glm::ivec3> indices,
                      int material) {
  Mesh& o = add_object(s, s.meshes, ObjectKind::mesh, material);
  o.positions = std::move(positions);
  o.normals = std::move(normals);
  o.indices = std::move(indices);
  return o;
}

inline Light& add_point_light(Scene& s, Vec3 position, Color intensity, bool shadows = true) {
  Light l;
  l.type = LightType::point;
  l.position = position;
  l.intensity = intensity;
  l.shadows = shadows;
  s.lights.push_back(l);
  return s.lights.back();
}

inline Light& add_directional_light(Scene& s, Vec3 direction, Color intensity, bool shadows = true) {
  Light l;
  l.type = LightType::directional;
  l.direction = direction;
  l.intensity = intensity;
  l.shadows = shadows;
  s.lights.push_back(l);
  return s.lights.back();
}

inline Camera orthographic_camera(Vec3 position, Vec3 look_at, double height, Vec3 up = {0, 1, 0}) {
  Camera c;
  c.type = CameraType::orthographic;
  c.position = position;
  c.look_at = look_at;
  c.up = up;
  c.height = height;
  return c;
}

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
