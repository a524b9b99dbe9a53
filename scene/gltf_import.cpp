// glTF 2.0 → phong scene (gltf_import.h). The file is read once (read_gltf_file), its default
// scene walked as the mesh loader walks it (gltf::walk_scene), and every mesh an object takes
// is read from the parsed file once to check it and to bound the scene. The output is built as
// JSON, written compactly where a value fits on a line, and loaded back before it is returned.
// The mappings and their reasoning are scenes/README.md's "Importing glTF"; each constant
// below is named there.
#include "scene/gltf_import.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>
#include <nlohmann/json.hpp>

#include "scene/aabb.h"
#include "scene/file_io.h"
#include "scene/gltf_document.h"
#include "scene/loader.h"
#include "scene/mesh_file.h"
#include "scene/text.h"
#include "scene/vector_math.h"

namespace phong {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

constexpr double kPi = 3.14159265358979323846;
// glTF's dielectric reflectance at normal incidence (ior 1.5: ((1.5 − 1)/(1.5 + 1))² = 0.04).
constexpr double kDielectricF0 = 0.04;
// The least roughness kept: at 0 the GGX lobe is a mirror's (α = 0: ks and n infinite), which
// a point or directional light lights in no pixel; real-time glTF renderers clamp likewise
// (Filament keeps 0.045).
constexpr double kMinRoughness = 0.045;
// The image height an imported camera's aspect ratio is applied to, and the size without one.
constexpr int kImportHeight = 480;
constexpr int kDefaultWidth = 640, kDefaultHeight = 480;
// The default camera's vertical field of view and its direction from the scene's centre.
constexpr double kDefaultFov = 45;
const Vec3 kDefaultViewFrom{0, 0.5, 1};

std::string in_quotes(const std::string& s) { return "\"" + s + "\""; }

// "#/materials/3 "name"" for lists in notes.
std::string element(const std::string& pointer, const std::string& name) {
  return "#" + pointer + (name.empty() ? "" : " " + in_quotes(name));
}

// "a, b, c and 4 more".
std::string list(const std::vector<std::string>& items, std::size_t shown = 8) {
  std::string out;
  for (std::size_t i = 0; i < items.size() && i < shown; ++i)
    out += (i == 0 ? "" : i + 1 == items.size() ? " and " : ", ") + items[i];
  if (items.size() > shown) out += " and " + std::to_string(items.size() - shown) + " more";
  return out;
}

Json vec_json(const Vec3& v) { return Json::array({v.x, v.y, v.z}); }

// The "matrix" transform step: row r gives output coordinate r (scenes/README.md), while glm
// stores columns: m[col][row].
Json matrix_json(const Mat4& m) {
  Json rows = Json::array();
  for (int r = 0; r < 4; ++r) rows.push_back(Json::array({m[0][r], m[1][r], m[2][r], m[3][r]}));
  return rows;
}

// A scalar as JSON text (a name that is not UTF-8 has its bad bytes replaced, not thrown on).
std::string text_of(const Json& x) { return x.dump(-1, ' ', false, Json::error_handler_t::replace); }

// Compact where the value fits in `width` columns, else one member or element per line.
void write_json(const Json& v, int indent, std::string& out, std::size_t width = 110) {
  const auto flat = [](const Json& x, auto&& self) -> std::string {
    if (x.is_object()) {
      std::string s = "{";
      bool first = true;
      for (auto it = x.begin(); it != x.end(); ++it, first = false)
        s += (first ? "" : ", ") + text_of(Json(it.key())) + ": " + self(it.value(), self);
      return s + "}";
    }
    if (x.is_array()) {
      std::string s = "[";
      for (std::size_t i = 0; i < x.size(); ++i) s += (i == 0 ? "" : ", ") + self(x[i], self);
      return s + "]";
    }
    return text_of(x);
  };
  const std::string one_line = flat(v, flat);
  if ((!v.is_object() && !v.is_array()) || one_line.size() + static_cast<std::size_t>(indent) <= width || v.empty()) {
    out += one_line;
    return;
  }
  const std::string pad(static_cast<std::size_t>(indent + 2), ' ');
  out += v.is_object() ? "{\n" : "[\n";
  std::size_t i = 0;
  for (auto it = v.begin(); it != v.end(); ++it, ++i) {
    out += pad;
    if (v.is_object()) out += text_of(Json(it.key())) + ": ";
    write_json(*it, indent + 2, out, width);
    out += i + 1 < v.size() ? ",\n" : "\n";
  }
  out += std::string(static_cast<std::size_t>(indent), ' ') + (v.is_object() ? "}" : "]");
}

// A Phong material from glTF's metallic-roughness parameters, matched to glTF's BRDF
// (specification, appendix B) with light and view along the normal (scenes/README.md).
struct PhongMaterial {
  Color color{1, 1, 1};
  double ka = 0, kd = 0, ks = 0, n = 0;
};

PhongMaterial phong_from_pbr(const Color& base, double metallic, double roughness) {
  const double r = std::max(roughness, kMinRoughness);
  const double alpha = r * r;
  PhongMaterial m;
  m.color = base;
  m.kd = (1 - metallic) * (1 - kDielectricF0) / kPi;  // Lambert c/π, weighted by 1 − F0
  m.ka = m.kd;
  const double luminance = 0.2126 * base.r + 0.7152 * base.g + 0.0722 * base.b;  // Rec. 709
  const double f0 = (1 - metallic) * kDielectricF0 + metallic * luminance;
  m.ks = f0 / (4 * kPi * alpha * alpha);  // GGX D(0) = 1/(π α²), G = 1, 1/(4 N·L N·V) = 1/4
  m.n = 1 / (alpha * alpha) - 1;          // the lobes' curvature at the peak
  return m;
}

struct MeshNode {
  int node;
  Mat4 world;
  std::string pointer;
};
struct CameraNode {
  int node, camera;
  Mat4 world;
  std::string pointer;
};
struct LightNode {
  int node, light;
  Mat4 world;
  std::string pointer;
};

class Importer {
 public:
  Importer(const GltfFile& file, const fs::path& path, MeshFormat format, ImportResult& result)
      : file_(file), model_(file.model), path_(path), format_(format), result_(result) {}

  void run(const fs::path& output, const ImportOptions& options) {
    scene_ = gltf::default_scene(model_);
    if (model_.scenes.empty())
      return error("/scenes", "the file has no scene, so there is nothing to import (a scene lists the nodes to show)");
    if (static_cast<std::size_t>(scene_) >= model_.scenes.size())
      return error("/scene", "\"scene\" " + std::to_string(scene_) + " is not one of the file's " +
                                 std::to_string(model_.scenes.size()) + " scenes");
    if (model_.scenes.size() > 1)
      note("/scenes", "the file has " + std::to_string(model_.scenes.size()) + " scenes; scene " + std::to_string(scene_) +
                          (model_.defaultScene >= 0 ? " (its \"scene\")" : " (the first: the file names no \"scene\")") +
                          " is imported");
    walk();
    if (!result_.errors.empty()) return;

    Json doc;
    doc["format"] = "phong-scene";
    doc["version"] = 1;
    doc["description"] = "";
    doc["output"] = Json::object();
    doc["camera"] = Json::object();
    doc["ambient"] = Json::array({0, 0, 0});
    doc["materials"] = Json::object();
    doc["lights"] = Json::array();
    doc["objects"] = Json::array();

    const fs::path out_dir = fs::absolute(output).lexically_normal().parent_path();
    const fs::path gltf_abs = fs::absolute(path_).lexically_normal();
    if (same_file(output, path_))
      return error("", "the output " + output.string() + " is the glTF file itself; write the scene to another file");
    fs::path relative = gltf_abs.lexically_relative(out_dir);
    if (relative.empty()) relative = gltf_abs;
    relative_ = relative.generic_string();

    objects(doc["objects"]);
    if (!result_.errors.empty()) return;
    materials(doc["materials"], doc["objects"]);
    lights(doc["lights"]);
    if (!result_.errors.empty()) return;
    camera(doc, options);
    if (!result_.errors.empty()) return;
    if (doc["lights"].empty()) headlight(doc);
    note("", "glTF has no ambient light: \"ambient\" is [0, 0, 0] (each material's ka equals its kd, so an "
             "ambient of π·L stands for a uniform environment of radiance L)");
    ignored_content();

    std::string description = "Imported from " + in_quotes(relative_) + " by phong import (scene " + std::to_string(scene_) +
                              "). Its approximations, one per line:";
    for (const ImportNote& n : result_.notes)
      description += "\n" + (n.pointer.empty() ? std::string() : "#" + n.pointer + ": ") + n.message;
    doc["description"] = description;

    std::string text;
    write_json(doc, 0, text);
    text += "\n";
    LoadResult loaded = load_scene_text(text, output);
    if (!loaded.ok()) {
      for (Diagnostic& d : loaded.errors) {
        d.message = "the imported scene does not load: " + d.message;
        result_.errors.push_back(std::move(d));
      }
      return;
    }
    result_.text = std::move(text);
    result_.scene = std::move(loaded.scene);
  }

 private:
  void error(const std::string& pointer, const std::string& message) {
    result_.errors.push_back({file_.file + (pointer.empty() ? "" : "#" + pointer), message});
  }
  void note(const std::string& pointer, const std::string& message) { result_.notes.push_back({pointer, message}); }

  // ----- the node hierarchy -----

  void walk() {
    gltf::walk_scene(
        model_, scene_,
        [&](int n, const Mat4& world, const std::string& at) {
          const tinygltf::Node& node = model_.nodes[static_cast<std::size_t>(n)];
          if (node.mesh >= 0) {
            if (static_cast<std::size_t>(node.mesh) >= model_.meshes.size())
              error(at + "/mesh", "mesh " + std::to_string(node.mesh) + " does not exist (the file has " +
                                      std::to_string(model_.meshes.size()) + " meshes)");
            else
              meshes_.push_back({n, world, at});
            if (node.skin >= 0) skinned_.push_back(element(at, node.name));
          }
          if (node.camera >= 0) {
            if (static_cast<std::size_t>(node.camera) >= model_.cameras.size())
              error(at + "/camera", "camera " + std::to_string(node.camera) + " does not exist (the file has " +
                                        std::to_string(model_.cameras.size()) + " cameras)");
            else
              cameras_.push_back({n, node.camera, world, at});
          }
          if (const auto ext = node.extensions.find("KHR_lights_punctual"); ext != node.extensions.end()) {
            const tinygltf::Value& light = ext->second.Get("light");
            const std::string lat = at + "/extensions/KHR_lights_punctual/light";
            if (!light.IsNumber() || light.GetNumberAsInt() < 0 ||
                static_cast<std::size_t>(light.GetNumberAsInt()) >= model_.lights.size())
              error(lat, "expected the index of one of the file's " + std::to_string(model_.lights.size()) +
                             " KHR_lights_punctual lights");
            else
              lights_.push_back({n, light.GetNumberAsInt(), world, at});
          }
        },
        [&](const std::string& at, const std::string& message) {
          error(at, message);
          return result_.errors.size() < kMaxReportedErrors;
        });
  }

  // ----- objects -----

  static bool finite(const Mat4& m) {
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r)
        if (!std::isfinite(m[c][r])) return false;
    return true;
  }

  void objects(Json& out) {
    std::vector<std::string> singular, skipped_modes;
    for (const MeshNode& mn : meshes_) {
      const tinygltf::Node& node = model_.nodes[static_cast<std::size_t>(mn.node)];
      const tinygltf::Mesh& mesh = model_.meshes[static_cast<std::size_t>(node.mesh)];
      if (!finite(mn.world)) {
        error(mn.pointer, "the node's world transform overflows (an entry is not a finite number)");
        continue;
      }
      if (singular_matrix(mn.world)) {
        singular.push_back(element(mn.pointer, node.name));
        continue;
      }
      // The primitives phong renders (points and lines are left out), and whether one object
      // can take them all: one material and normals on all or none (the loader keeps a mesh's
      // normals only where every vertex has one).
      std::vector<int> kept;
      for (std::size_t p = 0; p < mesh.primitives.size(); ++p) {
        const tinygltf::Primitive& prim = mesh.primitives[p];
        const std::string pat = "/meshes/" + std::to_string(node.mesh) + "/primitives/" + std::to_string(p);
        if (prim.mode >= 0 && prim.mode < 4) {
          skipped_modes.push_back("#" + pat + " (mode " + std::to_string(prim.mode) + ")");
          continue;
        }
        if (prim.material >= 0 && static_cast<std::size_t>(prim.material) >= model_.materials.size()) {
          error(pat + "/material", "material " + std::to_string(prim.material) + " does not exist (the file has " +
                                       std::to_string(model_.materials.size()) + " materials)");
          continue;
        }
        kept.push_back(static_cast<int>(p));
      }
      if (kept.empty()) continue;
      bool one = kept.size() == mesh.primitives.size();
      for (int p : kept) {
        const tinygltf::Primitive& a = mesh.primitives[static_cast<std::size_t>(p)];
        const tinygltf::Primitive& b = mesh.primitives[static_cast<std::size_t>(kept[0])];
        if (a.material != b.material || a.attributes.count("NORMAL") != b.attributes.count("NORMAL")) one = false;
      }
      const std::string name = node.name.empty() ? "node " + std::to_string(mn.node) : node.name;
      if (one) {
        add_object(out, mn, node.mesh, -1, mesh.primitives[static_cast<std::size_t>(kept[0])].material, name);
      } else {
        for (int p : kept)
          add_object(out, mn, node.mesh, p, mesh.primitives[static_cast<std::size_t>(p)].material,
                     name + " primitive " + std::to_string(p));
      }
      if (result_.errors.size() >= kMaxReportedErrors) return;
    }
    if (!singular.empty())
      note("", "nodes whose world transform is singular (a zero scale hides them) are left out: " + list(singular));
    if (!skipped_modes.empty())
      note("", "points and lines are left out (phong renders triangles only): " + list(skipped_modes));
    if (!skinned_.empty())
      note("", "skins are ignored: skinned meshes are placed by their node's transform, in their bind pose: " +
                   list(skinned_));
    if (out.empty() && result_.errors.empty())
      error("/scenes/" + std::to_string(scene_),
            meshes_.empty() ? "the scene has no node with a mesh, so there is nothing to render"
                            : "no node of the scene has a mesh phong can render (see the notes)");
  }

  void add_object(Json& out, const MeshNode& mn, int mesh, int primitive, int material, const std::string& name) {
    GltfPick pick;
    pick.index = mesh;
    pick.primitive = primitive;
    // Each mesh (or primitive) is read once: to check it, and for its bounds.
    const auto key = std::make_pair(mesh, primitive);
    auto known = bounds_.find(key);
    if (known == bounds_.end()) {
      const MeshLoadResult loaded = load_gltf_mesh(file_, path_, format_, pick);
      for (const Diagnostic& d : loaded.errors) result_.errors.push_back(d);
      Aabb box;
      for (const Vec3& p : loaded.mesh.positions) box.grow(p);
      known = bounds_.emplace(key, std::make_pair(loaded.ok(), box)).first;
    }
    if (!known->second.first) return;
    const Aabb& box = known->second.second;
    for (int corner = 0; corner < 8; ++corner) {
      const Vec3 p{corner & 1 ? box.hi.x : box.lo.x, corner & 2 ? box.hi.y : box.lo.y, corner & 4 ? box.hi.z : box.lo.z};
      scene_bounds_.grow(Vec3(mn.world * glm::dvec4(p, 1.0)));
    }
    used_materials_.insert(material);
    Json o;
    o["type"] = "mesh";
    o["name"] = name;
    o["file"] = relative_;
    o["mesh"] = mesh;
    if (primitive >= 0) o["primitive"] = primitive;
    o["material"] = Json();  // named once the material keys are known
    o["transform"] = Json::array({Json{{"matrix", matrix_json(mn.world)}}});
    object_materials_.push_back(material);
    out.push_back(std::move(o));
  }

  // ----- materials -----

  void materials(Json& out, Json& objects) {
    // Keys: the material's name where it is unique, else "material N"; the default material
    // "glTF default".
    std::map<int, std::string> keys;
    std::set<std::string> taken;
    std::map<std::string, int> name_count;
    for (const tinygltf::Material& m : model_.materials) ++name_count[m.name];
    // In the file's order, the default material (-1) last.
    std::vector<int> used(used_materials_.begin(), used_materials_.end());
    if (!used.empty() && used.front() < 0) std::rotate(used.begin(), used.begin() + 1, used.end());
    for (int index : used) {
      std::string key = index < 0 ? "glTF default"
                        : !model_.materials[static_cast<std::size_t>(index)].name.empty() &&
                                  name_count[model_.materials[static_cast<std::size_t>(index)].name] == 1
                            ? model_.materials[static_cast<std::size_t>(index)].name
                            : "material " + std::to_string(index);
      while (taken.count(key)) key += " #" + std::to_string(index);
      taken.insert(key);
      keys[index] = key;
    }
    std::vector<std::string> textures, emissive, alpha, single_sided, tinted, clamped, out_of_range, extensions;
    for (int index : used) {
      const tinygltf::Material fallback;  // glTF's default material: every property at its default
      const tinygltf::Material& m = index < 0 ? fallback : model_.materials[static_cast<std::size_t>(index)];
      const std::string at = index < 0 ? "" : "/materials/" + std::to_string(index);
      const std::string which = index < 0 ? "the default material" : element(at, m.name);
      const auto& pbr = m.pbrMetallicRoughness;
      Color base{1, 1, 1};
      double opacity = 1;
      if (pbr.baseColorFactor.size() == 4) {
        base = Color(pbr.baseColorFactor[0], pbr.baseColorFactor[1], pbr.baseColorFactor[2]);
        opacity = pbr.baseColorFactor[3];
      }
      double metallic = pbr.metallicFactor, roughness = pbr.roughnessFactor;
      const Color clamped_base = glm::clamp(base, Color(0), Color(1));
      const double clamped_metallic = std::clamp(metallic, 0.0, 1.0), clamped_roughness = std::clamp(roughness, 0.0, 1.0);
      if (clamped_base != base || clamped_metallic != metallic || clamped_roughness != roughness)
        out_of_range.push_back(which);
      base = clamped_base;
      metallic = clamped_metallic;
      roughness = clamped_roughness;
      const PhongMaterial p = phong_from_pbr(base, metallic, roughness);
      out[keys[index]] = Json{{"color", vec_json(p.color)}, {"ka", p.ka}, {"kd", p.kd}, {"ks", p.ks}, {"n", p.n}};

      std::vector<std::string> maps;
      if (pbr.baseColorTexture.index >= 0) maps.push_back("baseColorTexture");
      if (pbr.metallicRoughnessTexture.index >= 0) maps.push_back("metallicRoughnessTexture");
      if (m.normalTexture.index >= 0) maps.push_back("normalTexture");
      if (m.occlusionTexture.index >= 0) maps.push_back("occlusionTexture");
      if (m.emissiveTexture.index >= 0) maps.push_back("emissiveTexture");
      if (!maps.empty()) textures.push_back(which + " (" + list(maps) + ")");
      if (m.emissiveFactor.size() == 3 && (m.emissiveFactor[0] > 0 || m.emissiveFactor[1] > 0 || m.emissiveFactor[2] > 0))
        emissive.push_back(which);
      if (opacity < 1 || m.alphaMode != "OPAQUE")
        alpha.push_back(which + " (" + m.alphaMode + ", alpha " + format_number(opacity) + ")");
      if (!m.doubleSided) single_sided.push_back(which);
      if (metallic > 0 && (base.r != base.g || base.g != base.b)) tinted.push_back(which);
      if (roughness < kMinRoughness) clamped.push_back(which + " (" + format_number(roughness) + ")");
      for (const auto& [name, value] : m.extensions) extensions.push_back(which + " (" + name + ")");
    }
    if (!out_of_range.empty())
      note("", "material factors outside [0, 1] are clamped to it: " + list(out_of_range));
    if (!textures.empty())
      note("", "textures are ignored (images are never read; each factor stands alone): " + list(textures));
    if (!emissive.empty()) note("", "emission is ignored (phong's model has no emissive term): " + list(emissive));
    if (!alpha.empty()) note("", "transparency is ignored (surfaces are opaque): " + list(alpha));
    if (!single_sided.empty())
      note("", "back faces of single-sided materials (doubleSided false) are shaded: phong's surfaces are two-sided: " +
                   list(single_sided));
    if (!tinted.empty())
      note("", "a metal's coloured reflectance becomes grey (phong's highlight takes the light's colour; ks uses the "
               "base colour's luminance): " + list(tinted));
    if (!clamped.empty())
      note("", "roughness below " + format_number(kMinRoughness) + " is raised to it (at 0 the highlight of a point "
               "or directional light would be infinitely small and bright): " + list(clamped));
    if (!extensions.empty()) note("", "material extensions are ignored: " + list(extensions));
    note("", "metallic-roughness materials become Phong materials matched to glTF's BRDF with light and view along "
             "the normal (kd = (1 − metallic)·0.96/π, ks = F0/(4π·α²), n = 1/α² − 1, α = roughness²); glTF's "
             "Fresnel and masking at other angles are not modelled");
    std::size_t i = 0;
    for (Json& o : objects) o["material"] = keys[object_materials_[i++]];
  }

  // ----- lights -----

  void lights(Json& out) {
    if (!lights_.empty()) note("", "lights cast shadows (glTF's lights are physical: geometry blocks them)");
    for (const LightNode& ln : lights_) {
      const tinygltf::Light& l = model_.lights[static_cast<std::size_t>(ln.light)];
      const std::string at = "/extensions/KHR_lights_punctual/lights/" + std::to_string(ln.light);
      Color color{1, 1, 1};
      if (l.color.size() == 3) color = Color(l.color[0], l.color[1], l.color[2]);
      if (!(color.r >= 0 && color.g >= 0 && color.b >= 0)) {
        error(at + "/color", "expected a colour of 3 numbers ≥ 0, got " + format_vec(color));
        continue;
      }
      if (!(l.intensity >= 0)) {
        error(at + "/intensity", "expected an intensity ≥ 0, got " + format_number(l.intensity));
        continue;
      }
      if (!finite(ln.world)) {
        error(ln.pointer, "the node's world transform overflows (an entry is not a finite number)");
        continue;
      }
      Json j;
      const std::string name = !l.name.empty() ? l.name : model_.nodes[static_cast<std::size_t>(ln.node)].name;
      if (l.type == "point" || l.type == "spot") {
        j["type"] = "point";
        if (!name.empty()) j["name"] = name;
        j["position"] = vec_json(Vec3(ln.world[3]));
        j["intensity"] = vec_json(l.intensity * color);
        j["attenuation"] = Json{{"model", "inverse_square"}};
        j["shadows"] = true;
        if (l.type == "spot")
          note(at, "a spot light (cone " + format_number(l.spot.innerConeAngle) + " to " +
                       format_number(l.spot.outerConeAngle) +
                       " rad) becomes a point light: it lights every direction, not only its cone");
        if (l.range > 0)
          note(at, "range " + format_number(l.range) +
                       " is ignored: the light falls off as 1/d² everywhere (glTF's recommended window "
                       "(1 − (d/range)⁴)² multiplies that by at least 0.99 only up to d = 0.266·range, by 0.5 at "
                       "0.736·range, and makes it 0 beyond range)");
      } else if (l.type == "directional") {
        const std::optional<Vec3> d = unit(glm::dmat3(ln.world) * Vec3(0, 0, -1));
        if (!d) {
          error(ln.pointer, "the directional light's node maps its −z axis to no direction (its transform is "
                            "singular)");
          continue;
        }
        j["type"] = "directional";
        if (!name.empty()) j["name"] = name;
        j["direction"] = vec_json(*d);
        j["intensity"] = vec_json(l.intensity * color);
        j["shadows"] = true;
      } else {
        error(at + "/type", "light type " + in_quotes(l.type) + " is not one of KHR_lights_punctual's (\"point\", "
                                                             "\"spot\", \"directional\")");
        continue;
      }
      out.push_back(std::move(j));
    }
  }

  // ----- the camera -----

  void camera(Json& doc, const ImportOptions& options) {
    if (cameras_.empty()) {
      if (!options.camera.empty())
        return error("", "no camera named " + in_quotes(options.camera) + ": scene " + std::to_string(scene_) +
                             " has no cameras");
      return default_camera(doc);
    }
    const CameraNode* picked = &cameras_.front();
    if (!options.camera.empty()) {
      picked = nullptr;
      for (const CameraNode& c : cameras_)
        if (model_.cameras[static_cast<std::size_t>(c.camera)].name == options.camera ||
            model_.nodes[static_cast<std::size_t>(c.node)].name == options.camera) {
          picked = &c;
          break;
        }
      // No such name: a whole number is a camera's number, as the list below gives it (so that
      // an unnamed camera on an unnamed node can be picked); its first node in node order.
      const std::string& text = options.camera;
      int number = -1;
      const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), number);
      if (picked == nullptr && ec == std::errc() && end == text.data() + text.size() && number >= 0) {
        for (const CameraNode& c : cameras_)
          if (c.camera == number) {
            picked = &c;
            break;
          }
      }
      if (picked == nullptr) {
        std::vector<std::string> names;
        for (const CameraNode& c : cameras_) names.push_back(camera_label(c));
        return error("", "no camera or camera node is named " + in_quotes(options.camera) + " in scene " +
                             std::to_string(scene_) + ", nor is it a camera's number; its cameras: " + list(names, 20));
      }
    } else if (cameras_.size() > 1) {
      note("", "the scene has " + std::to_string(cameras_.size()) + " cameras; the first in node order, " +
                   camera_label(*picked) + ", is used (--camera NAME or NUMBER picks another)");
    }
    const CameraNode& c = *picked;
    const tinygltf::Camera& cam = model_.cameras[static_cast<std::size_t>(c.camera)];
    const std::string at = "/cameras/" + std::to_string(c.camera);
    if (!finite(c.world))
      return error(c.pointer, "the camera node's world transform overflows (an entry is not a finite number)");
    const glm::dmat3 linear(c.world);
    const Vec3 x = linear[0], y = linear[1], z = linear[2];
    const std::optional<Vec3> forward = unit(-z), up = unit(y);
    if (!forward || !up || glm::length(glm::cross(*forward, *up)) < 1e-9)
      return error(c.pointer, "the camera node's world transform is singular: its −z (view) and y (up) axes "
                              "give no view");
    const double sx = safe_length(x), sy = safe_length(y), sz = safe_length(z);
    const double tol = 1e-6 * std::max({sx, sy, sz});
    if (std::abs(glm::dot(x, y)) > tol * sy || std::abs(glm::dot(y, z)) > tol * sz || std::abs(glm::dot(z, x)) > tol * sx ||
        std::abs(sx - sy) > tol || std::abs(sy - sz) > tol)
      note(c.pointer, "the camera node's world transform is not a rotation with a uniform scale (it shears or "
                      "scales unevenly): the camera looks along its −z axis with its y axis up, made orthogonal");
    if (glm::determinant(linear) < 0)
      note(c.pointer, "the camera node's world transform mirrors: the image is not mirrored here");

    const Vec3 position(c.world[3]);
    Json camera;
    double aspect = 0;
    if (cam.type == "perspective") {
      const double yfov = cam.perspective.yfov;
      if (!(yfov > 0 && yfov < kPi))
        return error(at + "/perspective/yfov", "expected a vertical field of view in (0, π) radians, got " +
                                                   format_number(yfov));
      camera["type"] = "perspective";
      camera["fov"] = yfov * (180 / kPi);
      aspect = cam.perspective.aspectRatio;
      if (!(aspect > 0))
        note(at + "/perspective", "no aspectRatio (the viewport's applies): the image is " + std::to_string(kDefaultWidth) +
                                      "×" + std::to_string(kDefaultHeight));
      note(at + "/perspective", "znear " + format_number(cam.perspective.znear) +
                                    (cam.perspective.zfar > 0 ? " and zfar " + format_number(cam.perspective.zfar) + " are"
                                                              : std::string(" is")) +
                                    " ignored: phong's camera does not clip");
    } else if (cam.type == "orthographic") {
      const double xmag = cam.orthographic.xmag, ymag = cam.orthographic.ymag;
      if (!(ymag > 0)) return error(at + "/orthographic/ymag", "expected a half height > 0, got " + format_number(ymag));
      if (!(xmag > 0)) return error(at + "/orthographic/xmag", "expected a half width > 0, got " + format_number(xmag));
      camera["type"] = "orthographic";
      // The magnifications are in the camera node's space: its scale scales the view.
      camera["height"] = 2 * ymag * sy;
      aspect = (xmag * sx) / (ymag * sy);
      note(at + "/orthographic", "znear " + format_number(cam.orthographic.znear) + " and zfar " +
                                     format_number(cam.orthographic.zfar) + " are ignored: phong's camera does not clip");
    } else {
      return error(at + "/type", "camera type " + in_quotes(cam.type) + " is not \"perspective\" or \"orthographic\"");
    }
    // look_at one unit (or |position|, so that it stays apart from position in doubles) ahead.
    const double ahead = std::max(1.0, safe_length(position));
    camera["position"] = vec_json(position);
    camera["look_at"] = vec_json(position + *forward * ahead);
    camera["up"] = vec_json(*up);
    // Keys in the format page's order.
    Json ordered;
    ordered["type"] = camera["type"];
    for (const char* k : {"position", "look_at", "up", "fov", "height"})
      if (camera.contains(k)) ordered[k] = camera[k];
    doc["camera"] = ordered;
    output_size(doc, aspect, at);
    view_ = {position, *forward};
  }

  std::string camera_label(const CameraNode& c) const {
    const std::string& camera_name = model_.cameras[static_cast<std::size_t>(c.camera)].name;
    const std::string& node_name = model_.nodes[static_cast<std::size_t>(c.node)].name;
    return (camera_name.empty() ? "camera " + std::to_string(c.camera) : in_quotes(camera_name) + " (camera " +
                                                                             std::to_string(c.camera) + ")") +
           " at node " + std::to_string(c.node) + (node_name.empty() ? "" : " " + in_quotes(node_name));
  }

  // The image: kImportHeight tall and as wide as the aspect ratio makes it, to whole pixels.
  void output_size(Json& doc, double aspect, const std::string& at) {
    int width = kDefaultWidth, height = kDefaultHeight;
    if (aspect > 0) {
      height = kImportHeight;
      double w = std::round(aspect * height);
      if (w > kMaxImageSide) {
        w = kMaxImageSide;
        height = static_cast<int>(std::clamp(std::round(w / aspect), 1.0, static_cast<double>(kMaxImageSide)));
      } else if (w < 1) {
        w = 1;
        height = static_cast<int>(std::clamp(std::round(1 / aspect), 1.0, static_cast<double>(kMaxImageSide)));
      }
      width = static_cast<int>(w);
      const double got = static_cast<double>(width) / height;
      if (std::abs(got - aspect) > 1e-12 * aspect)
        note(at, "aspect ratio " + format_number(aspect) + " becomes " + std::to_string(width) + "×" +
                     std::to_string(height) + " pixels, " + format_number(got) +
                     " (whole pixels): the horizontal field of view differs by that ratio");
    }
    doc["output"] = Json{{"width", width}, {"height", height}};
  }

  // No camera: a perspective one that holds the bounding sphere of the meshes' boxes.
  void default_camera(Json& doc) {
    const Vec3 centre = scene_bounds_.center();
    double radius = scene_bounds_.half_diagonal();
    if (!(radius > 0) || !std::isfinite(radius)) radius = 1;
    const double distance = radius / std::sin(kDefaultFov / 2 * kPi / 180);
    const Vec3 from = glm::normalize(kDefaultViewFrom);
    const Vec3 position = centre + from * distance;
    doc["camera"] = Json{{"type", "perspective"}, {"position", vec_json(position)}, {"look_at", vec_json(centre)},
                         {"up", Json::array({0, 1, 0})}, {"fov", kDefaultFov}};
    doc["output"] = Json{{"width", kDefaultWidth}, {"height", kDefaultHeight}};
    view_ = {position, glm::normalize(centre - position)};
    note("", "the scene has no camera: a perspective camera (vertical fov " + format_number(kDefaultFov) + "°, " +
                 std::to_string(kDefaultWidth) + "×" + std::to_string(kDefaultHeight) + ") looks at the centre " +
                 format_vec(centre) + " of the meshes' bounding boxes from the front (+z) and " +
                 format_number(std::round(std::atan(0.5) * 1800 / kPi) / 10) + "° above, " +
                 format_number(distance) + " away, so their bounding sphere (radius " + format_number(radius) +
                 ") fills the view's height");
  }

  // No light: a directional light along the view, so that what the camera sees is lit.
  void headlight(Json& doc) {
    doc["lights"].push_back(Json{{"type", "directional"},
                                 {"name", "headlight"},
                                 {"direction", vec_json(view_.second)},
                                 {"intensity", Json::array({kPi, kPi, kPi})},
                                 {"shadows", false}});
    note("", "the file has no lights (KHR_lights_punctual): a directional headlight along the camera's view, "
             "intensity π (the diffuse term of a dielectric facing the camera is 0.96 × its base colour) and no "
             "shadows, lights the scene");
  }

  void ignored_content() {
    if (!model_.animations.empty())
      note("/animations", std::to_string(model_.animations.size()) +
                              " animation(s) are ignored: the scene is imported as its nodes place it");
    for (std::size_t k = 0; k < model_.extensionsUsed.size(); ++k) {
      const std::string& e = model_.extensionsUsed[k];
      if (e != "KHR_lights_punctual") note("/extensionsUsed/" + std::to_string(k), e + " is ignored");
    }
  }

  const GltfFile& file_;
  const tinygltf::Model& model_;
  fs::path path_;
  MeshFormat format_;
  ImportResult& result_;
  int scene_ = -1;
  std::string relative_;
  std::vector<MeshNode> meshes_;
  std::vector<CameraNode> cameras_;
  std::vector<LightNode> lights_;
  std::vector<std::string> skinned_;
  std::set<int> used_materials_;
  std::vector<int> object_materials_;
  std::map<std::pair<int, int>, std::pair<bool, Aabb>> bounds_;
  Aabb scene_bounds_;
  std::pair<Vec3, Vec3> view_{};  // the camera's position and unit view direction
};

}  // namespace

ImportResult import_gltf(const fs::path& gltf, const fs::path& output, const ImportOptions& options) {
  ImportResult result;
  result.gltf = gltf.string();
  const std::optional<MeshFormat> format = mesh_format_of(gltf);
  if (!format || (*format != MeshFormat::gltf && *format != MeshFormat::glb)) {
    result.errors.push_back({result.gltf, "phong import reads glTF 2.0 files (.gltf, .glb, by extension in any case)"});
    return result;
  }
  const GltfFileResult read = read_gltf_file(gltf, *format);
  if (!read.errors.empty()) {
    result.errors = read.errors;
    return result;
  }
  Importer(*read.file, gltf, *format, result).run(output, options);
  if (!result.errors.empty()) result.text.clear();
  return result;
}

std::string format_notes(const ImportResult& result) {
  std::string text;
  for (const ImportNote& n : result.notes)
    text += result.gltf + (n.pointer.empty() ? "" : "#" + n.pointer) + ": note: " + n.message + "\n";
  return text;
}

}  // namespace phong
