// Builds Scene values in tests directly in C++, without going through the JSON loader, so each
// module's tests depend only on the scene description.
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

// Appends an object of shape S and returns its shape (valid until the next object is added).
template <typename S>
S& add_object(Scene& s, S shape, int material, std::string name = "") {
  Object& o = s.objects.emplace_back();
  o.shape.template emplace<S>(std::move(shape));
  o.material = material;
  o.name = std::move(name);
  return std::get<S>(o.shape);
}

inline Sphere& add_sphere(Scene& s, Vec3 c, double r, int material) {
  return add_object(s, Sphere{c, r}, material);
}

inline Plane& add_plane(Scene& s, Vec3 point, Vec3 normal, int material) {
  return add_object(s, Plane{point, normal}, material);
}

inline Box& add_box(Scene& s, Vec3 lo, Vec3 hi, int material) {
  return add_object(s, Box{lo, hi}, material);
}

inline Triangle& add_triangle(Scene& s, Vec3 a, Vec3 b, Vec3 c, int material) {
  return add_object(s, Triangle{{a, b, c}}, material);
}

inline Mesh& add_mesh(Scene& s, std::vector<Vec3> positions, std::vector<Vec3> normals, std::vector<glm::ivec3> indices,
                      int material) {
  Mesh m;
  m.positions = std::move(positions);
  m.normals = std::move(normals);
  m.indices = std::move(indices);
  return add_object(s, std::move(m), material);
}

// The last object added: its transform, material and name.
inline Object& last_object(Scene& s) { return s.objects.back(); }

inline Light& add_point_light(Scene& s, Vec3 position, Color intensity = Color(1), bool shadows = true) {
  Light l;
  l.type = LightType::point;
  l.position = position;
  l.intensity = intensity;
  l.shadows = shadows;
  s.lights.push_back(l);
  return s.lights.back();
}

inline Light& add_directional_light(Scene& s, Vec3 direction, Color intensity = Color(1), bool shadows = true) {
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

}  // namespace phong::test
