// The phong JSON scene loader, format version 1 (scenes/README.md is the reference): the phong
// format on top of the generic JSON reader (json_reader.h), which parses with places, collects
// every error with its JSON pointer and sorts them into document order. The kinds of object and
// the attenuation models are read through one table each (kObjectKinds, kAttenuationModels):
// their names, keys and "did you mean" candidates all come from it, and the compiler checks it
// against scene.h's type lists. Nothing here prints.
#include "scene/loader.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <glm/geometric.hpp>
#include <glm/matrix.hpp>
#include <glm/trigonometric.hpp>
#include <optional>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "scene/json_reader.h"
#include "scene/mesh_file.h"
#include "scene/mesh_normals.h"
#include "scene/obj_loader.h"
#include "scene/text.h"
#include "scene/vector_math.h"

namespace phong {
namespace {

using json::At;
using json::Bound;
using json::Field;
using json::Json;
using json::Keys;
using json::closest;
using json::describe;
using json::describe_value;
using json::did_you_mean;
using json::field;
using json::quote;
using json::plain_list;
using json::quoted_list;

using json::Reporter;

// A fixed list of keys that a constexpr table can hold.
struct KeyList {
  std::array<std::string_view, 8> items{};
  std::size_t size = 0;
  constexpr KeyList(std::initializer_list<std::string_view> keys) {
    for (std::string_view key : keys) items[size++] = key;  // (more than 8: not a constant)
  }
  Keys keys() const { return Keys(items.begin(), items.begin() + static_cast<std::ptrdiff_t>(size)); }
};

// The index of T among the alternatives of std::variant V; not a constant if T is none of them.
template <class T, class V, std::size_t I = 0>
constexpr std::size_t alternative_index() {
  if constexpr (I == std::variant_size_v<V>) {
    static_assert(I < std::variant_size_v<V>, "not an alternative of the variant");
    return I;
  } else if constexpr (std::is_same_v<T, std::variant_alternative_t<I, V>>) {
    return I;
  } else {
    return alternative_index<T, V, I + 1>();
  }
}

// Whether row i of a table is alternative i of its variant, for every i: each alternative has
// exactly one row, in the variant's order.
template <class Row, std::size_t N>
constexpr bool rows_in_variant_order(const Row (&rows)[N]) {
  for (std::size_t i = 0; i < N; ++i)
    if (rows[i].alternative != i) return false;
  return true;
}

class Loader : public json::Reader {
 public:
  Loader(Reporter& reporter, Scene& scene) : Reader(reporter), scene_(scene) {}

  void load(const Json& root) {
    const At at;
    if (!root.is_object()) {
      out_.error(at, "expected an object (a phong scene), got " + describe(root));
      return;
    }
    if (!header(root, at)) return;
    check_keys(root, at,
               {"$schema", "description", "format", "version", "output", "camera", "ambient",
                "background", "materials", "lights", "objects", "validation"});
    if (auto f = field(root, at, "$schema")) string_value(*f->value, f->at);
    if (auto f = field(root, at, "description")) string_value(*f->value, f->at);
    if (auto f = field(root, at, "output")) output(*f->value, f->at);
    if (auto f = field(root, at, "camera")) camera(*f->value, f->at);
    if (auto f = field(root, at, "ambient")) assign(scene_.ambient, color(*f->value, f->at));
    if (auto f = field(root, at, "background")) assign(scene_.background, color(*f->value, f->at));
    if (auto f = field(root, at, "materials")) materials(*f->value, f->at);
    if (auto f = field(root, at, "lights")) lights(*f->value, f->at);
    if (auto f = field(root, at, "objects")) objects(*f->value, f->at);
    if (auto f = field(root, at, "validation")) validation(*f->value, f->at);
    attach_mesh_files();
  }

 private:
  template <class T>
  static void assign(T& target, const std::optional<T>& value) {
    if (value) target = *value;
  }

  template <class T>
  static bool read(T& target, const std::optional<T>& value) {
    if (value) target = *value;
    return value.has_value();
  }

  // A colour: linear RGB, each component >= 0.
  std::optional<Color> color(const Json& v, const At& at) {
    return vec3(v, at, Bound::non_negative);
  }

  // ----- the document -----

  bool header(const Json& root, const At& at) {
    bool ok = true;
    if (auto f = field(root, at, "format")) {
      if (!f->value->is_string() || f->value->get<std::string>() != "phong-scene") {
        out_.error(f->at, "expected \"phong-scene\", got " + describe_value(*f->value));
        ok = false;
      }
    } else {
      out_.error(at,
                 "missing required key \"format\" (a phong scene starts with "
                 "\"format\": \"phong-scene\", \"version\": 1)");
      ok = false;
    }
    if (auto f = field(root, at, "version")) {
      const Json& v = *f->value;
      const bool integral = v.is_number_integer() || v.is_number_unsigned() ||
                            (v.is_number_float() && std::floor(v.get<double>()) == v.get<double>());
      if (!integral) {
        out_.error(f->at, "expected the version number 1, got " + describe(v));
        ok = false;
      } else if (v != 1) {
        out_.error(f->at, "unsupported version " + describe(v) + " (this build reads version 1)");
        ok = false;
      }
    } else {
      out_.error(at, "missing required key \"version\" (this build reads version 1)");
      ok = false;
    }
    return ok;
  }

  void output(const Json& v, const At& at) {
    if (!is_object(v, at)) return;
    check_keys(v, at, {"width", "height", "samples"});
    std::optional<long long> width, height;
    if (auto f = field(v, at, "width")) width = integer(*f->value, f->at, 1, kMaxImageSide);
    if (auto f = field(v, at, "height")) height = integer(*f->value, f->at, 1, kMaxImageSide);
    if (auto f = field(v, at, "samples")) {
      if (auto s = integer(*f->value, f->at, 1, kMaxSamples)) scene_.output.samples = static_cast<int>(*s);
    }
    // Their product is held to kMaxImagePixels by the command that renders the image, at the
    // size it renders (image_size_problem): the command line may replace this one.
    if (width) scene_.output.width = static_cast<int>(*width);
    if (height) scene_.output.height = static_cast<int>(*height);
  }

  void validation(const Json& v, const At& at) {
    if (!is_object(v, at)) return;
    check_keys(v, at, {"tolerance_lsb", "max_class_percent", "reason"});
    const auto tolerance = field(v, at, "tolerance_lsb");
    const auto limit = field(v, at, "max_class_percent");
    if (!tolerance && !limit)
      out_.error(at, "missing required key \"tolerance_lsb\" or \"max_class_percent\" (what the scene changes)");
    const auto reason = required(v, at, "reason");
    if (tolerance) assign(scene_.validation.tolerance_lsb, number(*tolerance->value, tolerance->at, Bound::positive));
    if (limit) {
      if (auto p = number(*limit->value, limit->at, Bound::positive)) {
        if (*p > 100) out_.error(limit->at, "expected a percentage of the image, at most 100");
        else scene_.validation.max_class_percent = *p;
      }
    }
    if (reason) {
      if (auto text = string_value(*reason->value, reason->at)) {
        if (text->empty()) out_.error(reason->at, "expected a non-empty reason for the tolerance");
        scene_.validation.reason = *text;
      }
    }
  }

  void camera(const Json& v, const At& at) {
    if (!is_object(v, at)) return;
    Camera& camera = scene_.camera;
    std::optional<std::string> type = "perspective";
    if (auto f = field(v, at, "type"))
      type = choice(*f->value, f->at, "camera type", {"perspective", "orthographic"});
    const Keys perspective{"type", "position", "look_at", "up", "fov"};
    const Keys orthographic{"type", "position", "look_at", "up", "height"};
    if (!type) {
      check_keys(v, at, {"type", "position", "look_at", "up", "fov", "height"});
    } else if (*type == "perspective") {
      camera.type = CameraType::perspective;
      check_keys(v, at, perspective, {"height"}, [](std::string_view) {
        return "\"height\" applies only to an orthographic camera (a perspective camera takes "
               "\"fov\")";
      });
    } else {
      camera.type = CameraType::orthographic;
      check_keys(v, at, orthographic, {"fov"}, [](std::string_view) {
        return "\"fov\" applies only to a perspective camera (an orthographic camera takes "
               "\"height\")";
      });
    }
    const auto position = field(v, at, "position");
    const auto look_at = field(v, at, "look_at");
    const auto up = field(v, at, "up");
    bool ok = true;
    if (position) ok &= read(camera.position, vec3(*position->value, position->at));
    if (look_at) ok &= read(camera.look_at, vec3(*look_at->value, look_at->at));
    if (up) ok &= read(camera.up, direction(*up->value, up->at, false));
    if (type && *type == "perspective") {
      if (auto f = field(v, at, "fov")) {
        if (auto fov = number(*f->value, f->at)) {
          if (*fov > 0 && *fov < 180)
            camera.fov = *fov;
          else
            out_.error(f->at, "expected a number in (0, 180), got " + describe(*f->value));
        }
      }
    }
    if (type && *type == "orthographic") {
      if (auto f = field(v, at, "height"))
        assign(camera.height, number(*f->value, f->at, Bound::positive));
    }
    if (!ok) return;
    const Vec3 view = camera.look_at - camera.position;
    if (view == Vec3{0, 0, 0}) {
      const At& where = look_at ? look_at->at : position ? position->at : at;
      out_.error(where, "look_at equals position " + format_vec(camera.position) +
                            ", so the view direction is undefined");
      return;
    }
    const auto d = unit(view);
    const auto u = unit(camera.up);
    if (!d) {
      out_.error(look_at ? look_at->at : at, "the view direction (look_at - position) overflows");
      return;
    }
    if (u && glm::length(glm::cross(*d, *u)) < 1e-9) {
      if (up) {
        out_.error(up->at, "up " + format_vec(camera.up) +
                               " is parallel to the view direction (look_at - position)");
      } else {
        out_.error(at,
                   "the default up [0, 1, 0] is parallel to the view direction "
                   "(look_at - position); give \"up\"");
      }
    }
  }

  void material_fields(const Json& v, const At& at, Material& m) {
    if (!is_object(v, at, "a material object")) return;
    check_keys(v, at, {"color", "ka", "kd", "ks", "n"});
    if (auto f = field(v, at, "color")) assign(m.color, color(*f->value, f->at));
    if (auto f = field(v, at, "ka")) assign(m.ka, number(*f->value, f->at, Bound::non_negative));
    if (auto f = field(v, at, "kd")) assign(m.kd, number(*f->value, f->at, Bound::non_negative));
    if (auto f = field(v, at, "ks")) assign(m.ks, number(*f->value, f->at, Bound::non_negative));
    if (auto f = field(v, at, "n")) assign(m.n, number(*f->value, f->at, Bound::non_negative));
  }

  void materials(const Json& v, const At& at) {
    if (!is_object(v, at, "an object (material name → material)")) return;
    std::size_t position = 0;
    for (auto it = v.begin(); it != v.end(); ++it, ++position) {
      Material m;
      m.name = it.key();
      material_fields(it.value(), at.member(it.key(), position), m);
      material_names_.emplace_back(it.key());
      material_index_[it.key()] = static_cast<int>(scene_.materials.size());
      scene_.materials.push_back(std::move(m));
    }
  }

  std::optional<int> material_reference(const Json& v, const At& at) {
    if (v.is_string()) {
      const std::string name = v.get<std::string>();
      if (auto it = material_index_.find(name); it != material_index_.end()) return it->second;
      Keys names(material_names_.begin(), material_names_.end());
      std::string message = "unknown material " + quote(name);
      if (auto best = closest(name, names)) {
        message += " (did you mean " + quote(*best) + "?)";
      } else if (names.empty()) {
        message += " (\"materials\" defines none)";
      } else if (names.size() <= 8) {
        message += " (\"materials\" defines " + quoted_list(names, " and ") + ")";
      } else {
        message += " (not among the " + std::to_string(names.size()) + " in \"materials\")";
      }
      out_.error(at, message);
      return std::nullopt;
    }
    if (v.is_object()) {
      Material m;
      material_fields(v, at, m);
      scene_.materials.push_back(std::move(m));
      return static_cast<int>(scene_.materials.size() - 1);
    }
    out_.error(at, "expected a material name or a material object, got " + describe(v));
    return std::nullopt;
  }

  void lights(const Json& v, const At& at) {
    if (!is_array(v, at, "an array of lights")) return;
    for (std::size_t i = 0; i < v.size() && !out_.saturated(); ++i) light(v[i], at.element(i));
  }

  void light(const Json& v, const At& at) {
    if (!is_object(v, at, "a light object")) return;
    auto type_field = required(v, at, "type");
    if (!type_field) return;
    const auto type =
        choice(*type_field->value, type_field->at, "light type", {"point", "directional"});
    if (!type) return;
    Light light;
    if (*type == "point") {
      light.type = LightType::point;
      check_keys(v, at, {"type", "name", "position", "intensity", "attenuation", "shadows"}, {"direction"},
                 [](std::string_view) {
                   return "\"direction\" applies only to a directional light (a point light "
                          "takes \"position\")";
                 });
      if (auto f = required(v, at, "position")) assign(light.position, vec3(*f->value, f->at));
      if (auto f = field(v, at, "attenuation")) light.attenuation = attenuation(*f->value, f->at);
    } else {
      light.type = LightType::directional;
      check_keys(v, at, {"type", "name", "direction", "intensity", "shadows"}, {"position", "attenuation"},
                 [](std::string_view key) -> std::string {
                   if (key == "position")
                     return "\"position\" applies only to a point light (a directional light "
                            "takes \"direction\")";
                   return "a directional light is never attenuated (\"attenuation\" applies only "
                          "to point lights)";
                 });
      if (auto f = required(v, at, "direction"))
        assign(light.direction, direction(*f->value, f->at));
    }
    if (auto f = field(v, at, "intensity")) assign(light.intensity, color(*f->value, f->at));
    if (auto f = field(v, at, "shadows")) assign(light.shadows, boolean(*f->value, f->at));
    if (auto f = field(v, at, "name")) assign(light.name, string_value(*f->value, f->at));
    scene_.lights.push_back(light);
  }

  // Declared here, defined after the tables they read (kAttenuationModels, kObjectKinds).
  Attenuation attenuation(const Json& v, const At& at);
  void objects(const Json& v, const At& at);
  void object(const Json& v, const At& at);

 public:
  // ----- the rows' parse functions: each reads its own keys of `v` (the whole JSON object at
  // `at`) into its shape or model, defaults being scene.h's -----

  void no_attenuation(const Json&, const At&, NoAttenuation&) {}

  void inverse_square(const Json& v, const At& at, InverseSquare& m) {
    if (auto f = field(v, at, "min_distance"))
      assign(m.min_distance, number(*f->value, f->at, Bound::positive));
  }

  void windowed(const Json& v, const At& at, Windowed& m) {
    if (auto f = required(v, at, "radius"))
      assign(m.radius, number(*f->value, f->at, Bound::positive));
    if (auto f = field(v, at, "exponent"))
      assign(m.exponent, number(*f->value, f->at, Bound::positive));
  }

  void pov_fade(const Json& v, const At& at, PovFade& m) {
    if (auto f = required(v, at, "distance"))
      assign(m.distance, number(*f->value, f->at, Bound::positive));
    if (auto f = field(v, at, "power"))
      assign(m.power, number(*f->value, f->at, Bound::non_negative));
  }

  void sphere(const Json& v, const At& at, const Object& object, Sphere& s) {
    if (auto f = field(v, at, "center")) assign(s.center, vec3(*f->value, f->at));
    if (auto f = required(v, at, "radius")) assign(s.radius, radius(*f->value, f->at, Bound::positive, object));
  }

  void plane(const Json& v, const At& at, const Object&, Plane& p) {
    if (auto f = field(v, at, "point")) assign(p.point, vec3(*f->value, f->at));
    if (auto f = required(v, at, "normal")) assign(p.normal, direction(*f->value, f->at));
  }

  void box(const Json& v, const At& at, const Object&, Box& b) {
    auto min = required(v, at, "min");
    auto max = required(v, at, "max");
    const bool ok_min = min && read(b.min, vec3(*min->value, min->at));
    const bool ok_max = max && read(b.max, vec3(*max->value, max->at));
    if (ok_min && ok_max) {
      for (int axis = 0; axis < 3; ++axis) {
        if (!(b.min[axis] < b.max[axis])) {
          static constexpr const char* names[] = {"x", "y", "z"};
          out_.error(max->at, "expected max > min on every axis, but on " +
                                  std::string(names[axis]) + " max is " +
                                  format_number(b.max[axis]) + " and min is " +
                                  format_number(b.min[axis]));
          break;
        }
      }
    }
  }

  void triangle(const Json& v, const At& at, const Object& object, Triangle& t) {
    if (auto f = required(v, at, "vertices")) triangle_vertices(*f->value, f->at, object.name, t);
  }

  void cylinder(const Json& v, const At& at, const Object& object, Cylinder& c) {
    const auto base = required(v, at, "base");
    const auto cap = required(v, at, "cap");
    const bool ok_base = base && read(c.base, vec3(*base->value, base->at));
    const bool ok_cap = cap && read(c.cap, vec3(*cap->value, cap->at));
    if (auto f = required(v, at, "radius")) assign(c.radius, radius(*f->value, f->at, Bound::positive, object));
    if (auto f = field(v, at, "open")) assign(c.open, boolean(*f->value, f->at));
    if (ok_base && ok_cap) axis(c.base, c.cap, cap->at);
  }

  void cone(const Json& v, const At& at, const Object& object, Cone& c) {
    const auto base = required(v, at, "base");
    const auto base_radius = required(v, at, "base_radius");
    const auto cap = required(v, at, "cap");
    const auto cap_radius = required(v, at, "cap_radius");
    const bool ok_base = base && read(c.base, vec3(*base->value, base->at));
    const bool ok_base_radius =
        base_radius && read(c.base_radius, radius(*base_radius->value, base_radius->at, Bound::non_negative, object));
    const bool ok_cap = cap && read(c.cap, vec3(*cap->value, cap->at));
    const bool ok_cap_radius =
        cap_radius && read(c.cap_radius, radius(*cap_radius->value, cap_radius->at, Bound::non_negative, object));
    if (auto f = field(v, at, "open")) assign(c.open, boolean(*f->value, f->at));
    if (ok_base_radius && ok_cap_radius && c.base_radius == 0 && c.cap_radius == 0)
      out_.error(cap_radius->at,
                 "base_radius and cap_radius are both 0, so the cone is a line and has no "
                 "surface; give one of them a radius > 0");
    if (ok_base && ok_cap) axis(c.base, c.cap, cap->at);
  }

  void disc(const Json& v, const At& at, const Object& object, Disc& d) {
    if (auto f = field(v, at, "center")) assign(d.center, vec3(*f->value, f->at));
    if (auto f = required(v, at, "normal")) assign(d.normal, direction(*f->value, f->at));
    const auto outer = required(v, at, "radius");
    const auto hole = field(v, at, "hole_radius");
    const bool ok_radius = outer && read(d.radius, radius(*outer->value, outer->at, Bound::positive, object));
    const bool ok_hole = hole && read(d.hole_radius, number(*hole->value, hole->at, Bound::non_negative));
    if (ok_radius && ok_hole && !(d.hole_radius < d.radius))
      out_.error(hole->at, "hole_radius " + format_number(d.hole_radius) + " is not below radius " +
                               format_number(d.radius) +
                               ", so nothing of the disc is left; give a hole_radius below the radius");
  }

 private:
  // A sphere's, cylinder's, cone's or disc's radius: intersecting one squares it and the
  // distances of its size, so above kMaxRadius the object would vanish from the image (a
  // radius of 1e300: r² is +inf, every root NaN). So also as its object's transform (already
  // read, valid or the identity) scales it, each within its own limit: radius 1e100 under
  // {"scale": 1e60} is 1e160 in the world, and that sphere vanished as well.
  std::optional<double> radius(const Json& v, const At& at, Bound bound, const Object& object) {
    const std::optional<double> r = number(v, at, bound);
    if (!r) return r;
    const std::string why = "phong squares a radius, and the distances of its size, so it must be at most " +
                            format_number(kMaxRadius);
    const std::string overflows = " (a square overflows a double beyond 1.3e+154); scale the scene down";
    if (*r > kMaxRadius) {
      out_.error(at, "radius " + describe(v) + " is too large: " + why + overflows);
      return std::nullopt;
    }
    const auto [stretch, axis] = largest_scale(object.transform);
    if (*r * stretch <= kMaxRadius * (1 + kRounding)) return r;
    out_.error(at, "radius " + describe(v) + " is " + format_number(*r * stretch) +
                       " under its transform (which scales the " + "xyz"[axis] + " axis by " + format_number(stretch) +
                       "), too large: " + why + " as placed" + overflows);
    return std::nullopt;
  }

  // The axis of a cylinder or cone runs from base to cap: it needs a direction, and the
  // renderer and the exporter need its length as a finite double.
  void axis(const Vec3& base, const Vec3& cap, const At& cap_at) {
    if (cap == base) {
      out_.error(cap_at, "cap equals base " + format_vec(base) +
                             ", so the axis is undefined; give a cap apart from the base");
    } else if (!std::isfinite(safe_length(cap - base))) {
      out_.error(cap_at, "the axis from base to cap overflows (its length exceeds the largest "
                         "double); bring base and cap closer");
    }
  }

  void triangle_vertices(const Json& v, const At& at, const std::string& name, Triangle& t) {
    if (!v.is_array() || v.size() != 3) {
      out_.error(
          at, "expected an array of 3 vertices (each an array of 3 numbers), got " + describe(v));
      return;
    }
    bool ok = true;
    for (std::size_t i = 0; i < 3; ++i) ok &= read(t.vertices[i], vec3(v[i], at.element(i)));
    if (!ok) return;
    const Vec3 normal = glm::cross(t.vertices[1] - t.vertices[0], t.vertices[2] - t.vertices[0]);
    const std::string which = name.empty() ? "the triangle" : "triangle " + quote(name);
    if (normal == Vec3{0, 0, 0}) {
      out_.error(at, which + " has zero area (its vertices are collinear)");
    } else if (!std::isfinite(glm::length(normal))) {
      out_.error(at, which + " is too large: its normal overflows a double");
    }
  }

 public:
  void mesh(const Json& v, const At& at, const Object&, Mesh& m) {
    const auto file = field(v, at, "file");
    const auto positions = field(v, at, "positions");
    const auto indices = field(v, at, "indices");
    const auto normals = field(v, at, "normals");
    const auto picked = field(v, at, "mesh");
    const auto primitive = field(v, at, "primitive");
    std::optional<std::string> shading = "file";
    if (auto f = field(v, at, "shading"))
      shading = choice(*f->value, f->at, "shading", {"file", "flat", "smooth"});
    if (normals && normals->value->is_string()) {
      out_.error(normals->at, "\"normals\" is the array of an inline mesh's vertex normals; to choose "
                              "how a mesh is shaded, write \"shading\": \"file\", \"flat\" or \"smooth\"");
      return;
    }
    if (file && (positions || indices || normals)) {
      out_.error(at,
                 "a mesh takes either \"file\" or inline \"positions\" and \"indices\" "
                 "(and \"normals\"), not both");
      return;
    }
    if (!file && !positions && !indices) {
      out_.error(at, "a mesh needs either \"file\" or \"positions\" and \"indices\"");
      return;
    }
    if (picked && !file) {
      out_.error(picked->at, "\"mesh\" picks a mesh of a glTF file by its name or index, so it needs "
                             "\"file\"; an inline mesh is one mesh already");
      return;
    }
    if (primitive && !picked) {
      out_.error(primitive->at, "\"primitive\" picks one primitive of the mesh that \"mesh\" picks, so it "
                                "needs \"mesh\" (the mesh's name or index)");
      return;
    }
    if (file) {
      GltfPick pick;
      if (picked && !mesh_pick(*picked->value, picked->at, pick)) return;
      if (primitive) {
        const auto k = integer(*primitive->value, primitive->at, 0, INT32_MAX);
        if (!k) return;
        pick.primitive = static_cast<int>(*k);
      }
      if (shading) mesh_file(*file->value, file->at, m, picked ? &*picked : nullptr, pick, *shading);
      return;
    }
    if (!positions) out_.error(at, "missing required key \"positions\"");
    if (!indices) out_.error(at, "missing required key \"indices\"");
    if (!positions || !indices) return;

    const Json& p = *positions->value;
    bool ok = is_array(p, positions->at, "an array of positions (each an array of 3 numbers)");
    if (ok) {
      m.positions.resize(p.size());
      for (std::size_t i = 0; i < p.size() && !out_.saturated(); ++i)
        ok &= read(m.positions[i], vec3(p[i], positions->at.element(i)));
    }
    const Json& t = *indices->value;
    if (is_array(t, indices->at, "an array of triangles (each an array of 3 indices)")) {
      if (t.empty())
        out_.error(indices->at, "a mesh needs at least one triangle, got an empty array");
      m.indices.resize(t.size());
      const long long count = static_cast<long long>(m.positions.size());
      for (std::size_t i = 0; i < t.size() && !out_.saturated(); ++i) {
        const At tri = indices->at.element(i);
        if (!t[i].is_array() || t[i].size() != 3) {
          out_.error(tri, "expected an array of 3 indices, got " + describe(t[i]));
          continue;
        }
        for (std::size_t c = 0; c < 3; ++c) {
          const At corner = tri.element(c);
          if (auto k = integer(t[i][c], corner)) {
            if (ok && (*k < 0 || *k >= count)) {
              out_.error(corner, "index " + std::to_string(*k) + " out of range (mesh has " +
                                     std::to_string(count) +
                                     (count == 1 ? " position)" : " positions)"));
            } else {
              m.indices[i][static_cast<int>(c)] = static_cast<int>(*k);
            }
          }
        }
      }
    }
    if (normals) {
      const Json& n = *normals->value;
      if (!is_array(n, normals->at, "an array of normals (each an array of 3 numbers)")) return;
      if (ok && n.size() != m.positions.size()) {
        out_.error(normals->at, "expected " + std::to_string(m.positions.size()) +
                                    " normals (one per position), got " + std::to_string(n.size()));
        return;
      }
      m.normals.resize(n.size());
      for (std::size_t i = 0; i < n.size() && !out_.saturated(); ++i)
        read(m.normals[i], direction(n[i], normals->at.element(i)));
    }
    if (shading) apply_shading(m, *shading);
  }

 private:
  // "mesh": the name of a mesh of the glTF file, or its index in the file's "meshes".
  bool mesh_pick(const Json& v, const At& at, GltfPick& pick) {
    if (v.is_string()) {
      pick.name = v.get<std::string>();
      if (pick.name.empty()) {
        out_.error(at, "expected the name of a mesh of the glTF file, got an empty string");
        return false;
      }
      return true;
    }
    if (v.is_number()) {
      const auto k = integer(v, at, 0, INT32_MAX);
      if (k) pick.index = static_cast<int>(*k);
      return k.has_value();
    }
    out_.error(at, "expected the name of a mesh of the glTF file (a string) or its index in \"meshes\" (an "
                   "integer ≥ 0), got " + describe(v));
    return false;
  }

  // "shading": "file" keeps the normals the mesh carries (the file's, or inline "normals"; none:
  // flat), "flat" drops them, "smooth" replaces them by angle-weighted vertex normals.
  static void apply_shading(Mesh& m, const std::string& shading) {
    if (shading == "flat") {
      m.normals.clear();
      m.normals.shrink_to_fit();
    } else if (shading == "smooth" && !m.indices.empty()) {
      smooth_normals(m);
    }
  }

  void mesh_file(const Json& v, const At& at, Mesh& m, const Field* picked, const GltfPick& pick,
                 const std::string& shading) {
    auto name = string_value(v, at);
    if (!name) return;
    if (name->empty()) {
      out_.error(at, "expected a file name, got an empty string");
      return;
    }
    // Resolved lexically ("a/../b" is "b"), and opened as shown in messages.
    const std::filesystem::path resolved = scene_.source.parent_path() / *name;
    std::error_code status;
    std::filesystem::path absolute = std::filesystem::absolute(resolved, status);
    if (status) absolute = resolved;
    absolute = absolute.lexically_normal();
    const std::optional<MeshFormat> format = mesh_format_of(absolute);
    if (!format && !std::filesystem::is_regular_file(absolute, status)) {
      std::string text, reason;  // a file that cannot be read says why, whatever its name
      read_text_file(absolute, text, reason);
      out_.error(at, "cannot read mesh file " + quote(*name) + " (resolved to " + absolute.string() + "): " + reason);
      return;
    }
    if (!format) {
      const std::string ext = absolute.extension().string();
      out_.error(at, "mesh file " + quote(*name) + (ext.empty() ? " has no extension" : " has the extension " + quote(ext)) +
                         ", which names no format phong reads; mesh files are " +
                         std::string(mesh_file_extensions()) + " (by extension, in any case)");
      return;
    }
    if (picked != nullptr && *format != MeshFormat::gltf && *format != MeshFormat::glb) {
      out_.error(picked->at, "\"mesh\" picks a mesh of a glTF file (.gltf, .glb); " + quote(*name) +
                                 " is a " + std::string(mesh_format_name(*format)) +
                                 " file, whose triangles are all one mesh");
      return;
    }
    // One entry per file and pick: the default scene, "n" name or "i" index, and the primitive.
    std::string key = absolute.string();
    if (!pick.whole_scene())
      key += std::string(1, '\0') + (pick.index < 0 ? "n" + pick.name : "i" + std::to_string(pick.index)) +
             std::string(1, '\0') + std::to_string(pick.primitive);

    auto cached = meshes_.find(key);
    if (cached == meshes_.end()) {
      std::string reason;
      MeshLoadResult loaded;
      const auto cannot_read = [&](const std::string& why) {
        return Diagnostic{"", "cannot read mesh file " + quote(*name) + " (resolved to " +
                                  absolute.string() + "): " + why};
      };
      if (*format == MeshFormat::obj) {
        if (!read_obj_file(absolute, loaded, reason)) loaded.errors.push_back(cannot_read(reason));
      } else if (*format == MeshFormat::gltf || *format == MeshFormat::glb) {
        auto parsed = gltf_files_.find(absolute.string());
        if (parsed == gltf_files_.end())
          parsed = gltf_files_.emplace(absolute.string(), read_gltf_file(absolute, *format)).first;
        if (parsed->second.errors.empty()) {
          loaded = load_gltf_mesh(*parsed->second.file, absolute, *format, pick);
        } else {
          loaded.mesh.file = absolute;
          loaded.errors = parsed->second.errors;
        }
      } else {
        loaded = load_mesh_file(absolute, *format);
      }
      if (*format != MeshFormat::obj) {
        if (loaded.errors.size() == 1 && loaded.errors[0].message.starts_with(kCannotReadFile))
          loaded.errors[0] = cannot_read(loaded.errors[0].message.substr(kCannotReadFile.size()));
      }
      cached = meshes_.emplace(key, std::move(loaded)).first;
    }
    const MeshLoadResult& loaded = cached->second;
    for (const Diagnostic& d : loaded.errors) {
      out_.error(at, d.location.empty()
                         ? d.message
                         : "in mesh file " + quote(*name) + ": " + d.location + ": " + d.message);
    }
    if (!loaded.ok()) return;
    m.file = absolute;  // its arrays arrive in attach_mesh_files()
    ++mesh_uses_[key];
    file_meshes_.push_back({key, shading});
  }

  // Gives each mesh read from a file its geometry once the whole scene is read: the last
  // mesh using a file takes the loaded arrays, earlier ones (the same file twice) copy them.
  // A 1.3 M-triangle mesh is 70 MB, and copying it cost 0.12–0.16 s. Then its shading.
  void attach_mesh_files() {
    gltf_files_.clear();  // every mesh is read: the parsed files (their buffers) are not needed
    std::size_t next = 0;
    for (Object& object : scene_.objects) {
      auto* mesh = std::get_if<Mesh>(&object.shape);
      if (mesh == nullptr || mesh->file.empty()) continue;
      Mesh& m = *mesh;
      // Only mesh_file() sets m.file, recording its key and shading, in the objects' order.
      const auto& [key, shading] = file_meshes_.at(next++);
      Mesh& loaded = meshes_.at(key).mesh;
      if (--mesh_uses_.at(key) == 0) {
        m.positions = std::move(loaded.positions);
        m.normals = std::move(loaded.normals);
        m.indices = std::move(loaded.indices);
      } else {
        m.positions = loaded.positions;
        m.normals = loaded.normals;
        m.indices = loaded.indices;
      }
      apply_shading(m, shading);
    }
  }

  // ----- transforms -----

  // M = step_k · … · step_1: the first step is applied to the object first.
  std::optional<Mat4> transform(const Json& v, const At& at) {
    if (!is_array(v, at, "an array of transform steps")) return std::nullopt;
    Mat4 m{1.0};
    bool ok = true;
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (auto step = transform_step(v[i], at.element(i)))
        m = *step * m;
      else
        ok = false;
    }
    if (!ok) return std::nullopt;
    // Steps that are each fine can overflow or underflow together ({"scale": 1e200} twice):
    // the renderer and the exporter need a finite composite whose axes stay non-zero.
    for (int col = 0; col < 4; ++col)
      for (int row = 0; row < 4; ++row)
        if (!std::isfinite(m[col][row])) {
          out_.error(at, "the composite transform overflows (an entry exceeds the largest double)");
          return std::nullopt;
        }
    for (int col = 0; col < 3; ++col)
      if (m[col][0] == 0 && m[col][1] == 0 && m[col][2] == 0) {
        out_.error(at, std::string("the composite transform maps the ") + "xyz"[col] +
                           " axis to a point (its scale factors underflow to 0)");
        return std::nullopt;
      }
    // The renderer's inverse of the 3×3 part needs every scale factor within kMinScale and
    // kMaxScale: beyond them an object vanished from the image ({"scale": 1e200}) or went NaN.
    const std::string why = ": phong inverts a transform, dividing by the product of its three scale factors, so "
                            "each must be at ";
    if (const auto [factor, axis] = largest_scale(m); factor > kMaxScale * (1 + kRounding)) {
      out_.error(at, std::string("the composite transform scales the ") + "xyz"[axis] + " axis by " +
                         format_number(factor) + ", too much" + why + "most " + format_number(kMaxScale) +
                         " (a product of three overflows a double beyond 5.6e+102 each); scale the scene down");
      return std::nullopt;
    }
    if (const auto [factor, axis] = smallest_scale(m); factor < kMinScale * (1 - kRounding)) {
      out_.error(at, std::string("the composite transform scales the ") + "xyz"[axis] + " axis by " +
                         format_number(factor) + ", too little" + why + "least " + format_number(kMinScale) +
                         " (a product of three underflows a double below 2.8e-103 each); scale the scene up, or "
                         "flatten the object less");
      return std::nullopt;
    }
    return m;
  }

  // How far a scale factor, or a radius as scaled, may pass its limit by rounding: a rotation's
  // unit axes come out a few ULP long or short, and 1e100 · 1e50 is 1.0000000000000002e150, so
  // a scale of exactly 1e100 after a rotation, or a radius of 1e100 scaled by 1e50, stays in.
  static constexpr double kRounding = 1e-12;

  // The longest that m's 3×3 part makes one of the object's unit axes (the length of a column),
  // and which axis; lengths by safe_length, which does not overflow where the renderer's would.
  static std::pair<double, int> largest_scale(const Mat4& m) {
    std::pair<double, int> largest{0, 0};
    for (int col = 0; col < 3; ++col)
      if (const double length = safe_length(Vec3(m[col])); length > largest.first) largest = {length, col};
    return largest;
  }

  // The shortest that one of the world's unit axes comes from, 1 / the length of a column of
  // the inverse of m's 3×3 part, and which axis (for a scale [sx, sy, sz]: the smallest |s| and
  // its axis). Column j of the inverse is (row j+1 × row j+2) / det, det = row j · (row j+1 ×
  // row j+2), so the factor is |row j · n|, n the unit normal of the other two rows: no
  // determinant is formed (it is what overflows or underflows), and the rows are made unit
  // before their cross product, so that neither can underflow. 0 where two rows are parallel.
  static std::pair<double, int> smallest_scale(const Mat4& m) {
    const auto row = [&](int r) { return Vec3(m[0][r % 3], m[1][r % 3], m[2][r % 3]); };
    std::pair<double, int> smallest{std::numeric_limits<double>::infinity(), 0};
    for (int r = 0; r < 3; ++r) {
      const std::optional<Vec3> a = unit(row(r + 1)), b = unit(row(r + 2));
      const std::optional<Vec3> n = a && b ? unit(glm::cross(*a, *b)) : std::nullopt;
      const double factor = n ? std::abs(glm::dot(row(r), *n)) : 0.0;
      if (factor < smallest.first) smallest = {factor, r};
    }
    return smallest;
  }

  std::optional<Mat4> transform_step(const Json& v, const At& at) {
    static const Keys steps{"translate", "rotate", "scale", "matrix"};
    if (!is_object(v, at,
                   "a transform step (an object with one key: \"translate\", \"rotate\", "
                   "\"scale\" or \"matrix\")"))
      return std::nullopt;
    if (v.size() != 1) {
      Keys present;
      for (auto it = v.begin(); it != v.end(); ++it) present.emplace_back(it.key());
      out_.error(at,
                 "a transform step has exactly one key (\"translate\", \"rotate\", \"scale\" "
                 "or \"matrix\"), got " +
                     (present.empty()
                          ? std::string("none")
                          : std::to_string(present.size()) + ": " + quoted_list(present, ", ")));
      return std::nullopt;
    }
    const std::string& key = v.begin().key();
    const Json& value = v.begin().value();
    const At child = at.member(key, 0);
    if (key == "translate") {
      auto t = vec3(value, child);
      if (!t) return std::nullopt;
      Mat4 m{1.0};
      m[3] = glm::dvec4(*t, 1.0);
      return m;
    }
    if (key == "rotate") return rotate_step(value, child);
    if (key == "scale") return scale_step(value, child);
    if (key == "matrix") return matrix_step(value, child);
    out_.error_at_member(at, 0, "unknown key " + quote(key) + did_you_mean(key, steps));
    return std::nullopt;
  }

  std::optional<Mat4> rotate_step(const Json& v, const At& at) {
    if (!is_object(v, at, "an object with \"axis\" and \"degrees\"")) return std::nullopt;
    check_keys(v, at, {"axis", "degrees"});
    std::optional<Vec3> axis;
    std::optional<double> degrees;
    if (auto f = required(v, at, "axis")) axis = direction(*f->value, f->at);
    if (auto f = required(v, at, "degrees")) degrees = number(*f->value, f->at);
    if (!axis || !degrees) return std::nullopt;
    return rotation(*axis, *degrees);
  }

  // Right-handed rotation by `degrees` about the unit `k` (counter-clockwise seen from the tip
  // of k), by Rodrigues' formula R = c·I + s·[k]× + (1 − c)·k·kᵀ. Multiples of 90° are exact.
  static Mat4 rotation(const Vec3& k, double degrees) {
    const double turn = std::fmod(degrees, 360.0);  // in (-360, 360)
    double c = 0, s = 0;
    if (turn == 0) {
      c = 1;
      s = 0;
    } else if (turn == 90 || turn == -270) {
      c = 0;
      s = 1;
    } else if (turn == 180 || turn == -180) {
      c = -1;
      s = 0;
    } else if (turn == 270 || turn == -90) {
      c = 0;
      s = -1;
    } else {
      c = std::cos(glm::radians(turn));
      s = std::sin(glm::radians(turn));
    }
    const double r[3][3] = {
        {c + (1 - c) * k.x * k.x, (1 - c) * k.x * k.y - s * k.z, (1 - c) * k.x * k.z + s * k.y},
        {(1 - c) * k.y * k.x + s * k.z, c + (1 - c) * k.y * k.y, (1 - c) * k.y * k.z - s * k.x},
        {(1 - c) * k.z * k.x - s * k.y, (1 - c) * k.z * k.y + s * k.x, c + (1 - c) * k.z * k.z}};
    Mat4 m{1.0};
    for (int row = 0; row < 3; ++row)
      for (int col = 0; col < 3; ++col) m[col][row] = r[row][col];  // glm is column-major
    return m;
  }

  std::optional<Mat4> scale_step(const Json& v, const At& at) {
    Vec3 factors{1, 1, 1};
    bool ok = true;
    const auto nonzero = [&](const Json& x, const At& where) -> std::optional<double> {
      if (!x.is_number()) {
        out_.error(where, "expected a non-zero number, got " + describe(x));
        return std::nullopt;
      }
      auto value = number(x, where);
      if (value && *value == 0) {
        out_.error(where, "expected a non-zero scale factor, got " + describe(x));
        return std::nullopt;
      }
      return value;
    };
    if (v.is_number()) {
      auto s = nonzero(v, at);
      if (!s) return std::nullopt;
      factors = Vec3{*s, *s, *s};
    } else if (v.is_array() && v.size() == 3) {
      for (int i = 0; i < 3; ++i) {
        const auto index = static_cast<std::size_t>(i);
        if (auto s = nonzero(v[index], at.element(index)))
          factors[i] = *s;
        else
          ok = false;
      }
    } else {
      out_.error(at, "expected a number or an array of 3 numbers, got " + describe(v));
      return std::nullopt;
    }
    if (!ok) return std::nullopt;
    Mat4 m{1.0};
    for (int i = 0; i < 3; ++i) m[i][i] = factors[i];
    return m;
  }

  std::optional<Mat4> matrix_step(const Json& v, const At& at) {
    if (!v.is_array() || v.size() != 4) {
      out_.error(at, "expected an array of 4 rows of 4 numbers, got " + describe(v));
      return std::nullopt;
    }
    double a[4][4] = {};
    bool ok = true;
    for (std::size_t row = 0; row < 4; ++row) {
      const At row_at = at.element(row);
      const Json& r = v[row];
      if (!r.is_array() || r.size() != 4) {
        out_.error(row_at, "expected a row of 4 numbers, got " + describe(r));
        ok = false;
        continue;
      }
      for (std::size_t col = 0; col < 4; ++col) {
        if (auto x = number(r[col], row_at.element(col)))
          a[row][col] = *x;
        else
          ok = false;
      }
    }
    if (!ok) return std::nullopt;
    if (a[3][0] != 0 || a[3][1] != 0 || a[3][2] != 0 || a[3][3] != 1) {
      out_.error(at.element(3), "the last row must be [0, 0, 0, 1] (an affine transform), got [" +
                                    format_number(a[3][0]) + ", " + format_number(a[3][1]) + ", " +
                                    format_number(a[3][2]) + ", " + format_number(a[3][3]) + "]");
      return std::nullopt;
    }
    Mat4 m{1.0};
    for (int row = 0; row < 4; ++row)
      for (int col = 0; col < 4; ++col)
        m[col][row] = a[static_cast<std::size_t>(row)][static_cast<std::size_t>(col)];
    double det = 0;
    if (singular_matrix(m, &det)) {
      out_.error(at, "the matrix is singular (its upper-left 3×3 block has determinant " +
                         format_number(det) + "), so it has no inverse");
      return std::nullopt;
    }
    return m;
  }

  Scene& scene_;
  std::vector<std::string> material_names_;
  std::unordered_map<std::string, int> material_index_;
  std::unordered_map<std::string, MeshLoadResult> meshes_;  // by absolute path (+ the glTF pick)
  std::unordered_map<std::string, GltfFileResult> gltf_files_;  // parsed glTF files, by absolute path
  std::unordered_map<std::string, int> mesh_uses_;           // meshes still to take each one
  std::vector<std::pair<std::string, std::string>> file_meshes_;  // key, shading; object order
};

// ---------------------------------------------------------------------------------------------
// The tables: one row per attenuation model and per kind of object, in scene.h's order. Each
// row's name is its type's kName; the compiler holds each table to its variant (a row per
// alternative, in the variant's order), so a new model or kind does not compile until it has
// its row here.

// One attenuation model: its "model" name, its parameters, and how to read them.
struct AttenuationRow {
  const char* name;
  KeyList parameters;
  Attenuation (*parse)(Loader&, const Json&, const At&);
  std::size_t alternative;  // of Attenuation
};

template <class Model, void (Loader::*Parse)(const Json&, const At&, Model&)>
Attenuation parse_model(Loader& loader, const Json& v, const At& at) {
  Model model;
  (loader.*Parse)(v, at, model);
  return model;
}

template <class Model, void (Loader::*Parse)(const Json&, const At&, Model&)>
constexpr AttenuationRow model_row(KeyList parameters) {
  return {Model::kName, parameters, &parse_model<Model, Parse>,
          alternative_index<Model, Attenuation>()};
}

constexpr AttenuationRow kAttenuationModels[] = {
    model_row<NoAttenuation, &Loader::no_attenuation>({}),
    model_row<InverseSquare, &Loader::inverse_square>({"min_distance"}),
    model_row<Windowed, &Loader::windowed>({"radius", "exponent"}),
    model_row<PovFade, &Loader::pov_fade>({"distance", "power"}),
};
static_assert(std::size(kAttenuationModels) == std::variant_size_v<Attenuation>,
              "every Attenuation model needs its row in kAttenuationModels");
static_assert(rows_in_variant_order(kAttenuationModels),
              "kAttenuationModels lists each Attenuation model once, in the variant's order");

// One kind of object: its "type", its own keys (besides kCommonObjectKeys), and how to read
// them into Object::shape.
struct ObjectKindRow {
  const char* name;
  KeyList keys;
  void (*parse)(Loader&, const Json&, const At&, Object&);
  std::size_t alternative;  // of Shape
};

template <class Kind, void (Loader::*Parse)(const Json&, const At&, const Object&, Kind&)>
void parse_shape(Loader& loader, const Json& v, const At& at, Object& object) {
  Kind shape;
  (loader.*Parse)(v, at, object, shape);
  object.shape = std::move(shape);
}

template <class Kind, void (Loader::*Parse)(const Json&, const At&, const Object&, Kind&)>
constexpr ObjectKindRow kind_row(KeyList keys) {
  return {Kind::kName, keys, &parse_shape<Kind, Parse>, alternative_index<Kind, Shape>()};
}

constexpr ObjectKindRow kObjectKinds[] = {
    kind_row<Sphere, &Loader::sphere>({"center", "radius"}),
    kind_row<Plane, &Loader::plane>({"point", "normal"}),
    kind_row<Box, &Loader::box>({"min", "max"}),
    kind_row<Triangle, &Loader::triangle>({"vertices"}),
    kind_row<Mesh, &Loader::mesh>({"file", "mesh", "primitive", "shading", "positions", "indices", "normals"}),
    kind_row<Cylinder, &Loader::cylinder>({"base", "cap", "radius", "open"}),
    kind_row<Cone, &Loader::cone>({"base", "base_radius", "cap", "cap_radius", "open"}),
    kind_row<Disc, &Loader::disc>({"center", "normal", "radius", "hole_radius"}),
};
static_assert(std::size(kObjectKinds) == std::variant_size_v<Shape>,
              "every Shape kind needs its row in kObjectKinds");
static_assert(rows_in_variant_order(kObjectKinds),
              "kObjectKinds lists each Shape kind once, in the variant's order");

// The keys every object takes, whatever its kind.
constexpr KeyList kCommonObjectKeys{"type", "name", "material", "transform"};

// What the loader derives from a table: the names, and every row's keys (in row order, each
// once), for the choice of a name and for "this key belongs to another row".
template <class Row, std::size_t N>
Keys names_of(const Row (&rows)[N]) {
  Keys names;
  for (const Row& row : rows) names.emplace_back(row.name);
  return names;
}

template <class Row, std::size_t N, class RowKeys>
Keys every_key_of(const Row (&rows)[N], RowKeys keys_of) {
  Keys every;
  for (const Row& row : rows)
    for (std::string_view key : keys_of(row).keys())
      if (std::find(every.begin(), every.end(), key) == every.end()) every.push_back(key);
  return every;
}

const KeyList& parameters_of(const AttenuationRow& row) { return row.parameters; }
const KeyList& keys_of(const ObjectKindRow& row) { return row.keys; }

const Keys& model_names() {
  static const Keys names = names_of(kAttenuationModels);
  return names;
}
const Keys& every_parameter() {
  static const Keys every = every_key_of(kAttenuationModels, parameters_of);
  return every;
}
const Keys& kind_names() {
  static const Keys names = names_of(kObjectKinds);
  return names;
}
const Keys& every_own_key() {
  static const Keys every = every_key_of(kObjectKinds, keys_of);
  return every;
}
// The keys an object of a row's kind takes: kCommonObjectKeys, then the row's own; made once,
// not for each object.
const Keys& object_keys_of(const ObjectKindRow& row) {
  static const auto every = [] {
    std::array<Keys, std::size(kObjectKinds)> keys;
    for (std::size_t k = 0; k < keys.size(); ++k) {
      keys[k] = kCommonObjectKeys.keys();
      const Keys own = kObjectKinds[k].keys.keys();
      keys[k].insert(keys[k].end(), own.begin(), own.end());
    }
    return keys;
  }();
  return every[static_cast<std::size_t>(&row - kObjectKinds)];
}

// ---------------------------------------------------------------------------------------------
// The Loader's functions that read the tables

Attenuation Loader::attenuation(const Json& v, const At& at) {
  Attenuation a;
  if (!is_object(v, at, "an attenuation object")) return a;
  std::optional<std::string> model = NoAttenuation::kName;
  if (auto f = field(v, at, "model"))
    model = choice(*f->value, f->at, "attenuation model", model_names());
  if (!model) {
    Keys allowed{"model"};
    allowed.insert(allowed.end(), every_parameter().begin(), every_parameter().end());
    check_keys(v, at, allowed);
    return a;
  }
  const AttenuationRow& row = *std::find_if(std::begin(kAttenuationModels), std::end(kAttenuationModels),
                                            [&](const AttenuationRow& r) { return *model == r.name; });
  const Keys own = row.parameters.keys();
  Keys allowed{"model"};
  allowed.insert(allowed.end(), own.begin(), own.end());
  const std::string takes =
      own.empty() ? "which takes no parameters" : "which takes " + quoted_list(own, " and ");
  check_keys(v, at, allowed, every_parameter(), [&](std::string_view key) {
    return "key " + quote(key) + " does not belong to attenuation model " + quote(*model) + " (" +
           takes + ")";
  });
  return row.parse(*this, v, at);
}

void Loader::objects(const Json& v, const At& at) {
  if (!is_array(v, at, "an array of objects")) return;
  scene_.objects.reserve(scene_.objects.size() + v.size());  // no Object moved as the array grows
  for (std::size_t i = 0; i < v.size() && !out_.saturated(); ++i) object(v[i], at.element(i));
}

void Loader::object(const Json& v, const At& at) {
  static const std::string what = "an object (a " + plain_list(kind_names(), " or ") + ")";
  if (!is_object(v, at, what)) return;
  auto type_field = required(v, at, "type");
  if (!type_field) return;
  const auto kind = choice(*type_field->value, type_field->at, "object type", kind_names());
  if (!kind) return;

  const ObjectKindRow& row = *std::find_if(std::begin(kObjectKinds), std::end(kObjectKinds),
                                           [&](const ObjectKindRow& r) { return *kind == r.name; });
  check_keys(v, at, object_keys_of(row), every_own_key(), [&](std::string_view key) {
    return quote(key) + " does not apply to a " + *kind + " (a " + *kind + " takes " +
           quoted_list(row.keys.keys(), " and ") + ")";
  });

  Object object;
  if (auto f = field(v, at, "name")) assign(object.name, string_value(*f->value, f->at));
  if (auto f = required(v, at, "material"))
    assign(object.material, material_reference(*f->value, f->at));
  if (auto f = field(v, at, "transform")) assign(object.transform, transform(*f->value, f->at));
  row.parse(*this, v, at, object);
  scene_.objects.push_back(std::move(object));
}

template <class Row, std::size_t N, class RowKeys>
std::vector<FormatVariant> variants_of(const Row (&rows)[N], RowKeys keys_of) {
  std::vector<FormatVariant> out;
  for (const Row& row : rows) {
    FormatVariant variant{row.name, {}};
    for (std::string_view key : keys_of(row).keys()) variant.keys.emplace_back(key);
    out.push_back(std::move(variant));
  }
  return out;
}

}  // namespace

std::vector<FormatVariant> object_kinds() { return variants_of(kObjectKinds, keys_of); }

std::vector<std::string> common_object_keys() {
  const Keys keys = kCommonObjectKeys.keys();
  return {keys.begin(), keys.end()};
}

std::vector<FormatVariant> attenuation_models() {
  return variants_of(kAttenuationModels, parameters_of);
}

LoadResult load_scene_text(std::string_view text, const std::filesystem::path& path) {
  LoadResult result;
  result.scene.source = path;
  Reporter reporter(path.string());

  Json root;
  if (auto syntax_error = json::parse(text, path.string(), root, reporter)) {
    result.errors.push_back(std::move(*syntax_error));  // (alone: the document is unusable)
    return result;
  }
  Loader(reporter, result.scene).load(root);
  result.errors = reporter.finish();
  return result;
}

bool singular_matrix(const Mat4& m, double* determinant) {
  // a[row][col]; glm is column-major.
  const auto a = [&](int row, int col) { return m[col][row]; };
  const double det = a(0, 0) * (a(1, 1) * a(2, 2) - a(1, 2) * a(2, 1)) -
                     a(0, 1) * (a(1, 0) * a(2, 2) - a(1, 2) * a(2, 0)) +
                     a(0, 2) * (a(1, 0) * a(2, 1) - a(1, 1) * a(2, 0));
  double bound = 1;
  for (int row = 0; row < 3; ++row)
    bound *= std::sqrt(a(row, 0) * a(row, 0) + a(row, 1) * a(row, 1) + a(row, 2) * a(row, 2));
  if (determinant != nullptr) *determinant = det;
  return !(std::abs(det) > 1e-12 * bound);
}

std::string image_size_error(long long width, long long height) {
  if (width * height <= kMaxImagePixels) return {};
  // The colour layer alone is 3 floats per pixel.
  const long long mib = (width * height * 3 * static_cast<long long>(sizeof(float)) + (1 << 20) - 1) >> 20;
  return "image of " + std::to_string(width) + "×" + std::to_string(height) + " pixels is too large (limit " +
         std::to_string(kMaxImagePixels) + " pixels; its colour layer alone would need " + std::to_string(mib) +
         " MiB)";
}

Diagnostics image_size_problem(const std::filesystem::path& scene, const Output& output, const std::string& asked) {
  const std::string e = image_size_error(output.width, output.height);
  if (e.empty()) return {};
  if (asked.empty()) return {{scene.string() + "#/output", e}};
  return {{scene.string(), asked + ": " + e}};
}

LoadResult load_scene_file(const std::filesystem::path& path) {
  return load_text_file<LoadResult>(path, load_scene_text, [&](LoadResult& r) { r.scene.source = path; });
}

}  // namespace phong
