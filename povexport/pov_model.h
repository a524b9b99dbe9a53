// A small model of the POV-Ray 3.7 SDL the exporter writes, and the pure conversion of our Scene
// into it, one model per render pass (docs/model.md, "POV-Ray 3.7 semantics"). It holds
// numbers in POV-Ray's terms (rescaled lengths, compensated light colours, unit plane normals),
// never text: sdl_writer.h formats it. Nothing here reads files or prints.
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "scene/aabb.h"
#include "scene/diagnostics.h"
#include "scene/scene.h"

namespace phong::pov {

// ---------------------------------------------------------------------------------------------
// The POV-Ray side.

// Written as `perspective|orthographic location direction right up`, with no look_at, angle or
// sky, so POV-Ray shoots exactly the rays of make_camera_frame (docs/model.md, "Camera").
struct PovCamera {
  bool orthographic = false;
  Vec3 location{0, 0, 0};
  Vec3 direction{0, 0, 1};
  Vec3 right{1, 0, 0};
  Vec3 up{0, 1, 0};
};

// Every term is written; brilliance 1, metallic 0, emission 0 and reflection 0 are constants.
// Our specular term is POV-Ray's `phong` (R·L)^phong_size, except for n = 0 (see convert_finish).
struct PovFinish {
  double ambient = 0;
  double diffuse = 0;
  double phong = 0;
  double phong_size = 1;
  double specular = 0;     // Blinn term; used only to express n = 0 exactly
  double roughness = 0.05;
};

// `comment` fields hold generated text only (the writer strips line breaks); `name` fields hold
// text from the scene file, which the writer sanitises and writes only inside a comment.
struct PovTexture {
  Color pigment{0, 0, 0};
  PovFinish finish;
  std::string comment;
  std::string name;
};

struct PovLight {
  Vec3 location{0, 0, 0};
  Color color{1, 1, 1};
  bool parallel = false;
  Vec3 point_at{0, 0, 0};  // parallel lights only
  double fade_distance = 0;
  double fade_power = 0;   // fade is written only when fade_power > 0
  std::string comment;
  std::string origin;      // JSON pointer of the light, for diagnostics: "lights/0"
};

// A windowed light's attenuation as a function pattern blending every texture with black:
// f(p) = max(1 − (|p − center| / radius)^exponent, 0), evaluated by POV-Ray at the hit point.
struct PovWindow {
  Vec3 center{0, 0, 0};
  double radius = 1;
  double exponent = 2;
};

struct PovSphere { Vec3 center{0, 0, 0}; double radius = 1; };
struct PovPlane { Vec3 normal{0, 1, 0}; double distance = 0; };  // unit normal, n·p = distance
struct PovBox { Vec3 corner1{-1, -1, -1}; Vec3 corner2{1, 1, 1}; };
struct PovTriangle { Vec3 vertices[3]{}; };
// `cylinder { base, cap, radius [open] }`: POV-Ray's Cone in its cylinder form.
struct PovCylinder { Vec3 base{0, 0, 0}; Vec3 cap{0, 1, 0}; double radius = 1; bool open = false; };
// `cone { base, base_radius, cap, cap_radius [open] }`; POV-Ray itself turns it so that the
// larger end is at its top (Cone::Compute_Cone_Data), which changes nothing it draws.
struct PovCone {
  Vec3 base{0, 0, 0};
  double base_radius = 1;
  Vec3 cap{0, 1, 0};
  double cap_radius = 0;
  bool open = false;
};
// `disc { center, normal, radius [, hole_radius] }`; the hole radius is written only when > 0.
struct PovDisc { Vec3 center{0, 0, 0}; Vec3 normal{0, 0, 1}; double radius = 1; double hole_radius = 0; };
struct PovMesh2 {
  std::vector<Vec3> vertices;
  std::vector<Vec3> normals;  // empty, or one per vertex (normal_indices = face_indices)
  std::vector<glm::ivec3> faces;
};
// An object declared in an include file (PovScene::includes) by `#declare identifier = …`,
// written as `object { identifier … }`: the passes of an export share one copy of each mesh.
struct PovDeclared { std::string identifier; };
using PovShape =
    std::variant<PovSphere, PovPlane, PovBox, PovTriangle, PovMesh2, PovCylinder, PovCone, PovDisc, PovDeclared>;

struct PovObject {
  PovShape shape;
  std::optional<Mat4> matrix;  // object to world, affine; written as `matrix <…>` before the texture
  int texture = 0;             // index into PovScene::textures
  bool no_shadow = false;
  std::string comment;
  std::string name;
  std::string origin;          // "objects/3"
};

struct PovScene {
  std::vector<std::string> comments;  // generated header lines
  std::string source;                 // the scene file, for diagnostics
  Color ambient_light{1, 1, 1};
  int max_trace_level = 5;
  Color background{0, 0, 0};
  PovCamera camera;
  std::vector<PovLight> lights;
  std::optional<PovWindow> window;    // set in a windowed light's pass
  std::vector<PovTexture> textures;
  std::vector<PovObject> objects;
  std::vector<std::string> includes;  // files #included after the header (declared meshes), by generated name
};

// One mesh as an include file declares it: `#declare identifier = mesh2 { … }`, shared by every
// pass and by every object with the same mesh data.
struct PovMeshDeclaration {
  std::string identifier;    // "Phong_Mesh_<k>", k the first object (JSON index) with this mesh
  PovMesh2 mesh;             // POV units
  std::vector<int> objects;  // the objects (JSON indices) that use it
  std::string comment;
  std::string name;          // the first object's name
  std::string origin;        // "objects/<k>"
};

// ---------------------------------------------------------------------------------------------
// The conversion.

enum class TermSelection { all, diffuse, specular };

// World-space axis-aligned bounds of one bounded object (planes give an empty box). Exact for
// untransformed spheres and boxes and for triangles, meshes, cylinders, cones and discs; the box
// of the transformed box for transformed spheres and boxes. Non-finite points are left out.
Aabb object_bounds(const Object& object);

// The extent that decides the rescale: bounded objects, the camera (with the corners of an
// orthographic view) and point lights.
Aabb scene_bounds(const Scene& scene);

// POV-Ray's tolerances are absolute (hits need t ≥ 1e-4 and < 1e7, shadow occluders
// 1e-3 < t < d − 1e-3; docs/model.md, "Tolerances and the shadow cache"). They are comfortable for extents of about
// 64..4096 units: inside that range the scale is 1, outside it is the power of two that brings
// the extent into [64, 4096]. A power of two scales every double exactly.
inline constexpr double comfortable_extent_min = 64;
inline constexpr double comfortable_extent_max = 4096;
double choose_scale(double extent);

// Lower bound on the distance from a point to any point of the object's surface, in scene
// units (exact for planes and for untransformed spheres, boxes, triangles, meshes, cylinders,
// cones and discs; conservative under any other transform).
double distance_lower_bound(const Object& object, const Vec3& point);

// Everything that depends only on the scene, computed once and shared by every pass.
struct ScenePlan {
  double scale = 1;                       // POV length = scale × scene length
  Aabb bounds;                            // scene_bounds, scene units
  double parallel_distance = 0;           // POV units from the bounds' centre to a directional light
  std::vector<double> light_clearance;    // per light: distance_lower_bound to every object (scene units)
  std::vector<double> fade_epsilon;       // per light: inverse_square's fade_distance (POV units), else 0
  std::vector<int> mesh_declaration;      // per object: the object whose mesh declaration it uses (the first
                                          // with equal positions, normals and indices), -1 for non-meshes and
                                          // meshes without triangles (not exported)
  Diagnostics errors;                     // invalid indices, non-affine or singular transforms, shapes
                                          // POV-Ray cannot take, …
};
ScenePlan plan_scene(const Scene& scene);

// The camera in POV-Ray's terms: make_camera_frame's D, R, U, with the location (and an
// orthographic view's R and U) multiplied by the scale.
PovCamera convert_camera(const Camera& camera, const Output& output, double scale);

// One material's finish for a pass: `ambient` keeps Ka (else 0), `lit` keeps the light terms
// selected by `terms` (else 0). Specular with n > 0 is `phong Ks phong_size n`: POV-Ray's phong
// is Ks·(R·L)^n where R·L > 0, ours Ks·max(V·R,0)^n where L·N > 0, identical for n > 0. For n = 0
// ours is Ks wherever L·N > 0 while phong would need R·L > 0, so n = 0 is written as the Blinn
// term `specular Ks roughness 1e30`: POV-Ray stores 1/roughness = 1e-30 and pow(N·H, 1e-30) is
// 1.0 exactly in double, and N·H > 0 wherever N·L > 0 (N faces the viewer).
inline constexpr double zero_exponent_roughness = 1e30;
PovFinish convert_finish(const Material& material, bool ambient, bool lit, TermSelection terms);

// fade_distance ε, fade_power 2 and colour × 1/(2ε²) give 1/(ε² + d²): 1/d² within a relative
// (ε/d)². ε is a power of two (so the compensation is exact) at most 1e-5 of the light's
// clearance (or of the scene extent), in POV units.
double inverse_square_epsilon(double clearance_pov, double extent_pov);

// One light in POV-Ray's terms: position × scale, colour / range, fade per attenuation model
// (windowed lights get no fade: their pass carries a PovWindow), directional lights as
// `parallel point_at`, placed parallel_distance behind the bounds' centre.
PovLight convert_light(const Scene& scene, const ScenePlan& plan, int light, double range);

// The window pattern of a windowed point light (one whose attenuation is Windowed), in POV units.
PovWindow convert_window(const Light& light, double scale);

// Object-id encoding for the id pass: k = object index + 1 in rgb <(k & 0xFFFF)/65535,
// (k >> 16)/65535, 0>, exact through POV-Ray's float32 colours and 16-bit rounding.
Color encode_object_id(int object_index);
// round(R·65535) + 65536·round(G·65535) − 1, from the raw 16-bit samples: −1 = background.
int decode_object_id(std::uint16_t r, std::uint16_t g);

// What one pass renders.
struct PassContent {
  enum class Kind { scene, ambient, light, id } kind = Kind::scene;
  int light = -1;                        // Kind::light
  TermSelection terms = TermSelection::all;
  double range = 1;
};

// The distinct meshes of the scene, one declaration each (ScenePlan::mesh_declaration), in
// object order. build_pass refers to them by identifier.
std::vector<PovMeshDeclaration> declare_meshes(const Scene& scene, const ScenePlan& plan);
std::string mesh_identifier(int object_index);  // "Phong_Mesh_<k>"

// The POV model of one pass: Kind::scene = ambient + background + every light (all lights must
// share one shadow flag); Kind::ambient = ambient + background, no lights; Kind::light = one
// light, ambient 0, black background, every object no_shadow if the light casts no shadows;
// Kind::id = flat id colours, ambient_light 1, no lights, black background. Mesh objects are
// PovDeclared shapes naming their declaration (declare_meshes); the caller puts the include
// files that declare them in PovScene::includes.
PovScene build_pass(const Scene& scene, const ScenePlan& plan, const PassContent& content);

// What the export reproduces exactly and what it approximates (with a bound), for this scene.
struct Approximation {
  std::string what;
  std::string bound;
};
struct Fidelity {
  std::vector<std::string> exact;
  std::vector<Approximation> approximations;
};
Fidelity describe_fidelity(const Scene& scene, const ScenePlan& plan, double range);

}  // namespace phong::pov
