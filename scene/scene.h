// The scene description: plain data, in per-kind arrays, referred to by index.
// This is what the loader produces and what the renderer and the exporter consume; it knows
// nothing of JSON, OpenImageIO or POV-Ray. All geometry is double precision, in scene units,
// right-handed with y up; colours are linear RGB.
//
// To add a primitive kind:
//   1. add its struct below and a vector of it in Scene, and an ObjectKind value;
//   2. parse it in scene/loader.cpp, document it in scenes/README.md and the JSON Schema;
//   3. intersect it in renderer/ (the exhaustive switch on ObjectKind will not compile until
//      you do, under -Werror=switch);
//   4. export it in povexport/, and add a validation scene.
#pragma once

#include <filesystem>
#include <string>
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

enum class AttenuationModel { none, inverse_square, windowed, pov_fade };

struct Attenuation {
  AttenuationModel model = AttenuationModel::none;
  double radius = 1;          // windowed: r0, > 0
  double exponent = 2;        // windowed: n, > 0
  double distance = 1;        // pov_fade: D, > 0
  double power = 2;           // pov_fade: p, >= 0
  double min_distance = 1e-6; // inverse_square: d is clamped to at least this (guard), > 0
};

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

// Objects. Every object carries the composite of its "transform" list (object to world) and
// its index in the JSON "objects" array (the object id of the id layer and of reports).
struct ObjectCommon {
  Mat4 transform{1.0};
  int material = 0;  // index into Scene::materials
  int object = 0;    // index into Scene::objects
};

struct Sphere : ObjectCommon {
  Vec3 center{0, 0, 0};
  double radius = 1;
};

struct Plane : ObjectCommon {
  Vec3 point{0, 0, 0};
  Vec3 normal{0, 1, 0};  // unit
};

struct Box : ObjectCommon {
  Vec3 min{-1, -1, -1};
  Vec3 max{1, 1, 1};
};

struct Triangle : ObjectCommon {
  Vec3 vertices[3]{};
};

// A triangle mesh, from an OBJ file or inline arrays. With normals (one per position) it is
// smooth-shaded by barycentric interpolation of the unit vertex normals in object space, the
// blend then mapped by the inverse transpose of the transform (POV-Ray's mesh2 rule).
struct Mesh : ObjectCommon {
  std::vector<Vec3> positions;
  std::vector<Vec3> normals;        // empty, or one unit normal per position
  std::vector<glm::ivec3> indices;  // triangles, indices into positions
  std::filesystem::path file;       // the OBJ file it came from, if any (for reports)
};

enum class ObjectKind { sphere, plane, box, triangle, mesh };

// One entry per element of the JSON "objects" array, in document order.
struct ObjectRef {
  ObjectKind kind = ObjectKind::sphere;
  int index = 0;      // into the vector of that kind
  std::string name;   // optional "name" key, for reports; may be empty
};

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

  std::vector<ObjectRef> objects;
  std::vector<Sphere> spheres;
  std::vector<Plane> planes;
  std::vector<Box> boxes;
  std::vector<Triangle> triangles;
  std::vector<Mesh> meshes;

  ValidationSettings validation;
};

const char* to_string(ObjectKind kind);
const char* to_string(AttenuationModel model);

}  // namespace phong
