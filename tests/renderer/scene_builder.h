// Small helpers to build Scene values in tests without going through JSON.
#pragma once

#include "renderer/render.h"
#include "renderer/shading.h"
#include "scene/scene.h"

namespace phong::test {

inline int add_material(Scene& s, Color color, double ka, double kd, double ks, double n) {
  Material m;
  m.color = color;
  m.ka = ka;
  m.kd = kd;
  m.ks = ks;
  m.n = n;
  s.materials.push_back(m);
  return static_cast<int>(s.materials.size()) - 1;
}

template <typename T>
T& add_object(Scene& s, std::vector<T>& kind_vector, ObjectKind kind, int material) {
  T obj;
  obj.material = material;
  obj.object = static_cast<int>(s.objects.size());
  s.objects.push_back({kind, static_cast<int>(kind_vector.size()), ""});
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

inline Light& add_point_light(Scene& s, Vec3 position, Color intensity = Color(1)) {
  Light l;
  l.type = LightType::point;
  l.position = position;
  l.intensity = intensity;
  s.lights.push_back(l);
  return s.lights.back();
}

inline Light& add_directional_light(Scene& s, Vec3 direction, Color intensity = Color(1)) {
  Light l;
  l.type = LightType::directional;
  l.direction = direction;
  l.intensity = intensity;
  s.lights.push_back(l);
  return s.lights.back();
}

// A 1×1 orthographic camera at `position` looking along `dir`: its one ray starts at
// `position` exactly and travels along normalize(dir).
inline void one_ray_camera(Scene& s, Vec3 position, Vec3 dir, Vec3 up = Vec3(0, 1, 0)) {
  s.camera.type = CameraType::orthographic;
  s.camera.position = position;
  s.camera.look_at = position + dir;
  s.camera.up = up;
  s.camera.height = 1;
  s.output.width = 1;
  s.output.height = 1;
  s.output.samples = 1;
}

inline ImageLayers render_layers(const Scene& s, int threads = 1) {
  return render(compile(s, s.output), {.threads = threads, .layers = true});
}

}  // namespace phong::test
