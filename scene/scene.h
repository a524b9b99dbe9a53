// The scene description: plain data, what the loader produces and what the renderer and the
// exporter consume; it knows nothing of JSON, OpenImageIO or POV-Ray. All geometry is double
// precision, in scene units, right-handed with y up; colours are linear RGB.
//
// The kinds of object and of attenuation are each one std::variant below (Shape, Attenuation):
// the type list every layer visits, so a kind that a layer forgets is a compile error there.
// docs/adding-a-kind.md is the recipe for a new one.
#pragma once

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

namespace phong {

using Vec3 = glm::dvec3;
using Mat4 = glm::dmat4;
using Color = glm::dvec3;

// The largest N of an N×N sample grid (the loader and the command line both take 1…kMaxSamples).
inline constexpr int kMaxSamples = 64;

struct Output {
  int width = 640;
  int height = 480;
  int samples = 1;  // N: an N×N grid of sample positions per pixel, 1…kMaxSamples
};

enum class CameraType { perspective, orthographic };

struct Camera {
  CameraType type = CameraType::perspective;
  Vec3 position{0, 0, 5};
  Vec3 look_at{0, 0, 0};
  Vec3 up{0, 1, 0};
  double fov = 45;     // perspective: vertical field of view, degrees, in (0, 180)
  double height = 2;   // orthographic: vertical extent of the view, scene units, > 0
};

struct Material {
  std::string name;     // key in "materials", or "" for an inline material
  Color color{1, 1, 1}; // O
  double ka = 0.1;      // Ka
  double kd = 0.6;      // Kd
  double ks = 0.0;      // Ks
  double n = 40;        // specular exponent
};

// Attenuation models: f_att(d) for a point light at distance d, each model with its JSON name
// (kName) and parameters. `factor` is the one definition of f_att (docs/model.md, "Attenuation").
struct NoAttenuation {
  static constexpr const char* kName = "none";
  double factor(double) const { return 1.0; }
};

struct InverseSquare {
  static constexpr const char* kName = "inverse_square";
  double min_distance = 1e-6;  // d is clamped to at least this (guard), > 0
  double factor(double d) const {
    const double dd = std::max(d, min_distance);
    return 1.0 / (dd * dd);
  }
};

struct Windowed {
  static constexpr const char* kName = "windowed";
  double radius = 1;    // r0, > 0
  double exponent = 2;  // n, > 0
  double factor(double d) const {
    if (d >= radius) return 0.0;
    return std::max(1.0 - std::pow(d / radius, exponent), 0.0);
  }
};

struct PovFade {
  static constexpr const char* kName = "pov_fade";
  double distance = 1;  // D, > 0
  double power = 2;     // p, >= 0
  double factor(double d) const { return 2.0 / (1.0 + std::pow(d / distance, power)); }
};

using Attenuation = std::variant<NoAttenuation, InverseSquare, Windowed, PovFade>;

inline double attenuation_factor(const Attenuation& a, double d) {
  return std::visit([d](const auto& model) { return model.factor(d); }, a);
}
inline bool attenuates(const Attenuation& a) { return !std::holds_alternative<NoAttenuation>(a); }

enum class LightType { point, directional };

struct Light {
  LightType type = LightType::point;
  Vec3 position{0, 0, 0};     // point lights
  Vec3 direction{0, -1, 0};   // directional lights: unit vector the light travels along
  Color intensity{1, 1, 1};   // Ip
  Attenuation attenuation;    // point lights only; directional lights are never attenuated
  bool shadows = true;
  std::string name;           // optional "name" key, for reports; may be empty
};

// Object shapes, in object space; Object adds what every kind has. kName is the kind's JSON
// "type".
struct Sphere {
  static constexpr const char* kName = "sphere";
  Vec3 center{0, 0, 0};
  double radius = 1;  // > 0
};

struct Plane {
  static constexpr const char* kName = "plane";
  Vec3 point{0, 0, 0};
  Vec3 normal{0, 1, 0};  // unit
};

struct Box {
  static constexpr const char* kName = "box";
  Vec3 min{-1, -1, -1};
  Vec3 max{1, 1, 1};  // > min on every axis
};

struct Triangle {
  static constexpr const char* kName = "triangle";
  Vec3 vertices[3]{};
};

// A triangle mesh, from a mesh file (OBJ, PLY, STL, OFF, glTF) or inline arrays. With normals (one per position) it is
// smooth-shaded by barycentric interpolation of the unit vertex normals in object space, the
// blend then mapped by the inverse transpose of the transform (POV-Ray's mesh2 rule).
struct Mesh {
  static constexpr const char* kName = "mesh";
  std::vector<Vec3> positions;
  std::vector<Vec3> normals;        // empty, or one unit normal per position
  std::vector<glm::ivec3> indices;  // triangles, indices into positions
  std::filesystem::path file;       // the mesh file it came from, if any (for reports)
};

// A right circular cylinder from the centre of its base disc to the centre of its cap disc;
// open: the lateral surface only, else closed by both discs.
struct Cylinder {
  static constexpr const char* kName = "cylinder";
  Vec3 base{0, 0, 0};
  Vec3 cap{0, 1, 0};  // != base
  double radius = 1;  // > 0
  bool open = false;
};

// A right circular cone, or a frustum: the disc of base_radius at base to the disc of
// cap_radius at cap (one of them may be 0, a point); open: no end discs.
struct Cone {
  static constexpr const char* kName = "cone";
  Vec3 base{0, 0, 0};
  double base_radius = 1;  // >= 0, not both 0
  Vec3 cap{0, 1, 0};       // != base
  double cap_radius = 0;   // >= 0
  bool open = false;
};

// A flat annulus: the points of the plane through center with the given normal whose distance
// from center is in [hole_radius, radius].
struct Disc {
  static constexpr const char* kName = "disc";
  Vec3 center{0, 0, 0};
  Vec3 normal{0, 0, 1};     // unit
  double radius = 1;        // > 0
  double hole_radius = 0;   // >= 0, < radius
};

// The kinds of object, in the order of the docs' format page.
using Shape = std::variant<Sphere, Plane, Box, Triangle, Mesh, Cylinder, Cone, Disc>;

// One element of the JSON "objects" array; its index in Scene::objects is its object id (the
// id layer's value and the reports' object number).
struct Object {
  Shape shape;
  Mat4 transform{1.0};  // the composite of its "transform" list, object to world
  int material = 0;     // index into Scene::materials
  std::string name;     // optional "name" key, for reports; may be empty
};

// The JSON name (kName) of the alternative a Shape or an Attenuation holds: an object's "type",
// an attenuation "model".
template <class... Kinds>
const char* kind_name(const std::variant<Kinds...>& v) {
  return std::visit([](const auto& k) { return std::decay_t<decltype(k)>::kName; }, v);
}

// How `phong validate` judges this scene against POV-Ray: by default the tolerance derives
// from the output format's error floor; a scene may declare a larger one, with its reason.
struct ValidationSettings {
  double tolerance_lsb = 0;  // 0: derived; else the largest allowed error, in LSB of 16-bit
  double max_class_percent = 0;  // 0: the default (0.1 %); else each pixel class's limit, % of the image
  std::string reason;        // required with either
};

struct Scene {
  std::filesystem::path source;  // the scene file; mesh files are relative to its folder
  Output output;
  Camera camera;
  Color ambient{1, 1, 1};        // Ia
  Color background{0, 0, 0};     // colour of rays that hit nothing
  std::vector<Material> materials;
  std::vector<Light> lights;

  std::vector<Object> objects;

  ValidationSettings validation;
};

}  // namespace phong
