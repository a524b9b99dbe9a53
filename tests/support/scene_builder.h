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
