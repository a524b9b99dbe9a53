// SDL formatting of the POV model. Identifiers are generated (M<i> textures, MB black, FW the
// window function, Phong_Mesh_<k> declared meshes); the layout is one statement per line so
// that diffs of exports read well.
#include "povexport/sdl_writer.h"

#include <cfloat>
#include <charconv>
#include <cmath>
#include <type_traits>

namespace phong::pov {

std::string sdl_number(double value) {
  if (value == 0) return "0";  // also −0
  char buf[64];
  const auto result = std::to_chars(buf, buf + sizeof buf, value, std::chars_format::general, 17);
  return std::string(buf, result.ptr);
}

std::string sanitize_comment(std::string_view text) {
  std::string out;
  for (char c : text.substr(0, 80)) {
    const bool keep = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == ' ' || c == '-';
    out += keep ? c : '_';
  }
  return out;
}

bool is_sdl_identifier(std::string_view text) {
  if (text.empty() || (text[0] >= '0' && text[0] <= '9')) return false;
  for (char c : text)
    if (!((c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_')) return false;
  return true;
}

bool is_include_name(std::string_view text) {
  if (text.empty() || text[0] == '.' || text[0] == '-') return false;
  for (char c : text)
    if (!((c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '-' || c == '.'))
      return false;
  return true;
}

namespace {

class Writer {
 public:
  explicit Writer(const PovScene& scene) : scene_(scene) {}

  SdlText declaration(const PovMeshDeclaration& d) {
    comment(d.comment, d.name);
    const bool valid = is_sdl_identifier(d.identifier);
    if (!valid) error(d.origin, "not a generated SDL identifier: " + sanitize_comment(d.identifier));
    out_ += "#declare " + (valid ? d.identifier : std::string("Invalid")) + " = ";
    shape(d.mesh, d.origin);
    out_ += "}\n";
    return SdlText{std::move(out_), std::move(errors_)};
  }

  SdlText run() {
    for (const std::string& c : scene_.comments) comment(c);
    out_ += "#version 3.7;\n";
    out_ += "global_settings { assumed_gamma 1.0 ambient_light rgb " + colour(scene_.ambient_light, "", "ambient_light") +
            " max_trace_level " + std::to_string(scene_.max_trace_level) + " }\n";
    for (const std::string& inc : scene_.includes) {
      if (!is_include_name(inc)) {
        error("", "not a generated include file name: " + sanitize_comment(inc));
        continue;
      }
      out_ += "#include \"" + inc + "\"\n";
    }
    camera();
    out_ += "background { color rgb " + colour(scene_.background, "", "background") + " }\n";
    for (const PovLight& l : scene_.lights) light(l);
    if (scene_.window) window(*scene_.window);
    for (std::size_t i = 0; i < scene_.textures.size(); ++i) texture(scene_.textures[i], i);
    for (const PovObject& o : scene_.objects) object(o);
    return SdlText{std::move(out_), std::move(errors_)};
  }

 private:
  // Generated text, kept on one line; a name from the scene is sanitised.
  void comment(const std::string& text, const std::string& name = "") {
    out_ += "// ";
    for (char c : text) out_ += (c == '\n' || c == '\r') ? ' ' : c;
    if (!name.empty()) {
      out_ += " ";
      out_ += sanitize_comment(name);
    }
    out_ += "\n";
  }

  void error(const std::string& origin, const std::string& message) {
    errors_.push_back({scene_.source + "#/" + origin, message});
  }

  std::string number(double v, const std::string& origin, const std::string& what) {
    if (!std::isfinite(v)) {
      error(origin, what + " is not finite (" + std::string(std::isnan(v) ? "nan" : "inf") + "), cannot be written as SDL");
      return "0";
    }
    return sdl_number(v);
  }

  std::string vector(const Vec3& v, const std::string& origin, const std::string& what) {
    std::string s(1, '<');  // appended piecewise: GCC 12 warns falsely (-Wrestrict) on "<" + std::string
    s += number(v.x, origin, what);
    s += ", ";
    s += number(v.y, origin, what);
    s += ", ";
    s += number(v.z, origin, what);
    s += '>';
    return s;
  }

  // Colours become float32 inside POV-Ray.
  std::string colour(const Color& c, const std::string& origin, const std::string& what) {
    for (int i = 0; i < 3; ++i)
      if (std::isfinite(c[i]) && std::abs(c[i]) > FLT_MAX) error(origin, what + " exceeds POV-Ray's float32 colour range");
    return vector(c, origin, what);
  }

  void camera() {
    const PovCamera& c = scene_.camera;
    out_ += "camera {\n";
    out_ += c.orthographic ? "  orthographic\n" : "  perspective\n";
    out_ += "  location " + vector(c.location, "camera", "camera location") + "\n";
    out_ += "  direction " + vector(c.direction, "camera", "camera direction") + "\n";
    out_ += "  right " + vector(c.right, "camera", "camera right") + "\n";
    out_ += "  up " + vector(c.up, "camera", "camera up") + "\n";
    out_ += "}\n";
  }

  void light(const PovLight& l) {
    if (!l.comment.empty()) comment(l.comment);
    out_ += "light_source {\n";
    out_ += "  " + vector(l.location, l.origin, "light location") + "\n";
    out_ += "  color rgb " + colour(l.color, l.origin, "light colour") + "\n";
    if (l.fade_power > 0)
      out_ += "  fade_distance " + number(l.fade_distance, l.origin, "fade distance") + " fade_power " +
              number(l.fade_power, l.origin, "fade power") + "\n";
    if (l.parallel) out_ += "  parallel point_at " + vector(l.point_at, l.origin, "light point_at") + "\n";
    out_ += "}\n";
  }

  void window(const PovWindow& w) {
    const std::string o = scene_.lights.empty() ? std::string("lights") : scene_.lights.front().origin;
    const auto diff = [&](const char* axis, double c) {
      const std::string d = std::string("(") + axis + " - (" + number(c, o, "light position") + "))";
      return d + "*" + d;
    };
    comment("windowed attenuation max(1 - (d/r0)^n, 0), d = distance from the light");
    out_ += "#declare FW = function { max(1 - pow(sqrt(" + diff("x", w.center.x) + " + " + diff("y", w.center.y) + " + " +
            diff("z", w.center.z) + ") / (" + number(w.radius, o, "windowed radius") + "), (" +
            number(w.exponent, o, "windowed exponent") + ")), 0) }\n";
    out_ += "#declare MB = texture { pigment { color rgb <0, 0, 0> } " + finish(PovFinish{}, "") + " }\n";
  }

  std::string finish(const PovFinish& f, const std::string& origin) {
    return "finish { ambient " + number(f.ambient, origin, "ambient") + " diffuse " + number(f.diffuse, origin, "diffuse") +
           " brilliance 1 phong " + number(f.phong, origin, "phong") + " phong_size " + number(f.phong_size, origin, "n") +
           " specular " + number(f.specular, origin, "specular") + " roughness " + number(f.roughness, origin, "roughness") +
           " metallic 0 emission 0 reflection 0 }";
  }

  void texture(const PovTexture& t, std::size_t i) {
    const std::string origin = "materials/" + std::to_string(i);
    if (!t.comment.empty() || !t.name.empty()) comment(t.comment, t.name);
    out_ += "#declare M" + std::to_string(i) + " = texture {\n";
    out_ += "  pigment { color rgb " + colour(t.pigment, origin, "colour") + " }\n";
    out_ += "  " + finish(t.finish, origin) + "\n";
    out_ += "}\n";
  }

  void shape(const PovSphere& s, const std::string& o) {
    out_ += "sphere {\n  " + vector(s.center, o, "centre") + ", " + number(s.radius, o, "radius") + "\n";
  }
  void shape(const PovPlane& p, const std::string& o) {
    out_ += "plane {\n  " + vector(p.normal, o, "normal") + ", " + number(p.distance, o, "plane distance") + "\n";
  }
  void shape(const PovBox& b, const std::string& o) {
    out_ += "box {\n  " + vector(b.corner1, o, "min") + ", " + vector(b.corner2, o, "max") + "\n";
  }
  void shape(const PovTriangle& t, const std::string& o) {
    out_ += "triangle {\n  " + vector(t.vertices[0], o, "vertex") + ", " + vector(t.vertices[1], o, "vertex") + ", " +
            vector(t.vertices[2], o, "vertex") + "\n";
  }
  void shape(const PovCylinder& c, const std::string& o) {
    out_ += "cylinder {\n  " + vector(c.base, o, "base") + ", " + vector(c.cap, o, "cap") + ", " + number(c.radius, o, "radius") + "\n";
    if (c.open) out_ += "  open\n";
  }
  void shape(const PovCone& c, const std::string& o) {
    out_ += "cone {\n  " + vector(c.base, o, "base") + ", " + number(c.base_radius, o, "base radius") + ", " +
            vector(c.cap, o, "cap") + ", " + number(c.cap_radius, o, "cap radius") + "\n";
    if (c.open) out_ += "  open\n";
  }
  // POV-Ray's disc takes an optional fourth number, the hole radius; 0 is its default.
  void shape(const PovDisc& d, const std::string& o) {
    out_ += "disc {\n  " + vector(d.center, o, "centre") + ", " + vector(d.normal, o, "normal") + ", " + number(d.radius, o, "radius");
    if (d.hole_radius != 0) out_ += ", " + number(d.hole_radius, o, "hole radius");
    out_ += "\n";
  }
  void shape(const PovMesh2& m, const std::string& o) {
    out_ += "mesh2 {\n  vertex_vectors {\n    " + std::to_string(m.vertices.size());
    for (const Vec3& v : m.vertices) out_ += ",\n    " + vector(v, o, "mesh position");
    out_ += "\n  }\n";
    if (!m.normals.empty()) {
      out_ += "  normal_vectors {\n    " + std::to_string(m.normals.size());
      for (const Vec3& n : m.normals) out_ += ",\n    " + vector(n, o, "mesh normal");
      out_ += "\n  }\n";
    }
    out_ += "  face_indices {\n    " + std::to_string(m.faces.size());
    for (const glm::ivec3& f : m.faces)
      out_ += ",\n    <" + std::to_string(f.x) + ", " + std::to_string(f.y) + ", " + std::to_string(f.z) + ">";
    out_ += "\n  }\n";
  }

  void shape(const PovDeclared& d, const std::string& o) {
    const bool valid = is_sdl_identifier(d.identifier);
    if (!valid) error(o, "not a generated SDL identifier: " + sanitize_comment(d.identifier));
    out_ += "object {\n  " + (valid ? d.identifier : std::string("Invalid")) + "\n";
  }

  void object(const PovObject& o) {
    if (!o.comment.empty() || !o.name.empty()) comment(o.comment, o.name);
    std::visit([&](const auto& s) { shape(s, o.origin); }, o.shape);
    if (o.matrix) {
      // POV-Ray transforms row vectors: p' = p·M with M 4×3, rows 0..2 the images of x, y, z and
      // row 3 the translation. Those are exactly the columns of our column-vector matrix.
      const Mat4& m = *o.matrix;
      out_ += "  matrix <";
      for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 3; ++r) out_ += (c || r ? ", " : "") + number(m[c][r], o.origin, "transform");
      out_ += ">\n";
    }
    // The texture follows the matrix, so it is not transformed: patterns see world coordinates.
    if (o.texture < 0 || static_cast<std::size_t>(o.texture) >= scene_.textures.size())
      error(o.origin, "material index " + std::to_string(o.texture) + " out of range");
    const std::string id = "M" + std::to_string(o.texture);
    if (scene_.window)
      out_ += "  texture { function { FW(x, y, z) } texture_map { [0 MB] [1 " + id + "] } }\n";
    else
      out_ += "  texture { " + id + " }\n";
    if (o.no_shadow) out_ += "  no_shadow\n";
    out_ += "}\n";
  }

  const PovScene& scene_;
  std::string out_;
  Diagnostics errors_;
};

}  // namespace

SdlText write_sdl(const PovScene& scene) { return Writer(scene).run(); }

SdlText write_declaration(const PovMeshDeclaration& declaration, const std::string& source) {
  PovScene context;
  context.source = source;
  return Writer(context).declaration(declaration);
}

}  // namespace phong::pov
