// The POV model of each render pass: which lights, textures and objects it holds, the object
// ids of the id pass, and the mesh declarations every pass shares.
#include "povexport/pov_model.h"

#include <string>

#include "povexport/attenuation.h"
#include "povexport/kinds.h"
#include "povexport/pov_math.h"
#include "scene/text.h"

namespace phong::pov {

Color encode_object_id(int object_index) {
  const auto k = static_cast<std::uint32_t>(object_index + 1);
  return Color(static_cast<double>(k & 0xFFFFu) / 65535.0, static_cast<double>(k >> 16) / 65535.0, 0.0);
}

int decode_object_id(std::uint16_t r, std::uint16_t g) { return static_cast<int>(r) + 65536 * static_cast<int>(g) - 1; }

std::string mesh_identifier(int object_index) { return "Phong_Mesh_" + std::to_string(object_index); }

std::vector<PovMeshDeclaration> declare_meshes(const Scene& scene, const ScenePlan& plan) {
  std::vector<PovMeshDeclaration> out;
  std::vector<std::size_t> slot(plan.mesh_declaration.size(), 0);
  for (std::size_t k = 0; k < plan.mesh_declaration.size() && k < scene.objects.size(); ++k) {
    const int d = plan.mesh_declaration[k];
    if (d < 0) continue;
    if (d == static_cast<int>(k)) {
      const Object& object = scene.objects[k];
      PovMeshDeclaration decl;
      decl.identifier = mesh_identifier(d);
      decl.mesh = std::get<PovMesh2>(convert_shape(object, plan.scale).shape);
      decl.comment = "mesh of object " + std::to_string(k) + ", declared once for every pass of the export" +
                     (object.name.empty() ? "" : "; object name:");
      decl.name = object.name;
      decl.origin = object_origin(d);
      slot[k] = out.size();
      out.push_back(std::move(decl));
    }
    out[slot[static_cast<std::size_t>(d)]].objects.push_back(static_cast<int>(k));
  }
  return out;
}

namespace {

// One texture per material, with the terms the pass carries.
void add_textures(const Scene& scene, bool ambient, bool lit, TermSelection terms, PovScene& pov) {
  for (std::size_t m = 0; m < scene.materials.size(); ++m) {
    const Material& mat = scene.materials[m];
    PovTexture t;
    t.pigment = mat.color;
    t.finish = convert_finish(mat, ambient, lit, terms);
    t.comment = "material " + std::to_string(m);
    t.name = mat.name;
    pov.textures.push_back(t);
  }
}

// Object k as the pass writes it: a mesh as its declaration, any other kind as its shape; its
// matrix, texture (the material's, or in the id pass a flat id colour of its own) and shadow flag.
PovObject pass_object(const Scene& scene, const ScenePlan& plan, std::size_t k, bool id, bool no_shadow, PovScene& pov) {
  const Object& object = scene.objects[k];
  PovObject o;
  o.origin = object_origin(static_cast<int>(k));
  o.comment = "object " + std::to_string(k) + ": " + kind_name(object.shape);
  o.name = object.name;
  const int declared = k < plan.mesh_declaration.size() ? plan.mesh_declaration[k] : -1;
  std::optional<Mat4> frame;
  if (std::holds_alternative<Mesh>(object.shape) && declared >= 0) {
    o.shape = PovDeclared{mesh_identifier(declared)};
  } else {
    ConvertedShape converted = convert_shape(object, plan.scale);
    o.shape = std::move(converted.shape);
    frame = converted.frame;
  }
  if (!is_identity(object.transform) || frame) o.matrix = pov_matrix(object.transform, frame, plan.scale);
  o.no_shadow = no_shadow;
  if (id) {
    PovTexture t;
    t.pigment = encode_object_id(static_cast<int>(k));
    t.finish.ambient = 1;
    t.comment = "id of object " + std::to_string(k);
    o.texture = static_cast<int>(pov.textures.size());
    pov.textures.push_back(t);
  } else {
    o.texture = object.material;
  }
  return o;
}

}  // namespace

PovScene build_pass(const Scene& scene, const ScenePlan& plan, const PassContent& content) {
  using Kind = PassContent::Kind;
  const double s = plan.scale;
  const double range = content.range;
  PovScene pov;
  pov.source = scene.source.empty() ? std::string("scene") : scene.source.string();
  pov.camera = convert_camera(scene.camera, scene.output, s);

  bool no_shadow = false;
  switch (content.kind) {
    case Kind::scene:
      pov.comments.push_back("pass scene: ambient, background and every light");
      pov.ambient_light = scene.ambient / range;
      pov.background = scene.background / range;
      for (std::size_t i = 0; i < scene.lights.size(); ++i) pov.lights.push_back(convert_light(scene, plan, static_cast<int>(i), range));
      no_shadow = !scene.lights.empty() && !scene.lights.front().shadows;
      break;
    case Kind::ambient:
      pov.comments.push_back("pass ambient: ambient term and background only, no lights");
      pov.ambient_light = scene.ambient / range;
      pov.background = scene.background / range;
      break;
    case Kind::light: {
      const Light& light = scene.lights[static_cast<std::size_t>(content.light)];
      pov.comments.push_back("pass light" + std::to_string(content.light) + ": this light only, no ambient, black background");
      pov.ambient_light = Color(0);
      pov.background = Color(0);
      pov.lights.push_back(convert_light(scene, plan, content.light, range));
      if (light.type == LightType::point) pov.window = attenuation_window(light, s);
      no_shadow = !light.shadows;
      break;
    }
    case Kind::id:
      pov.comments.push_back("pass id: object k shows rgb <(k+1) & 0xFFFF, (k+1) >> 16, 0> / 65535");
      pov.ambient_light = Color(1);
      pov.background = Color(0);
      break;
  }
  if (no_shadow) pov.comments.push_back("the lights of this pass cast no shadows: every object is no_shadow");
  if (s != 1) pov.comments.push_back("every length is multiplied by " + format_number(s) + " (a power of two); the image is unchanged");

  if (content.kind != Kind::id)
    add_textures(scene, content.kind == Kind::scene || content.kind == Kind::ambient,
                 content.kind == Kind::scene || content.kind == Kind::light, content.terms, pov);

  for (std::size_t k = 0; k < scene.objects.size(); ++k)
    if (is_exported(scene.objects[k]))
      pov.objects.push_back(pass_object(scene, plan, k, content.kind == Kind::id, no_shadow, pov));
  return pov;
}

}  // namespace phong::pov
