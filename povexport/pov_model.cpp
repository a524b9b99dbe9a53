// Conversion of a Scene into the POV model of each render pass, and the list of what that
// conversion keeps exact and what it approximates. Pure: no files, no text formatting of SDL.
#include "povexport/pov_model.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <string>

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

#include "scene/camera.h"
#include "scene/vector_math.h"

namespace phong::pov {

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();

// POV-Ray's fixed tolerances (docs/model.md, "POV-Ray 3.7 semantics"), in POV units.
constexpr double pov_epsilon = 1e-10;         // N·L skip, |N·D| miss, fade_distance minimum
constexpr double pov_min_isect_depth = 1e-4;  // primary hits
constexpr double pov_shadow_tolerance = 1e-3; // shadow occluders, both ends
constexpr double pov_max_distance = 1e7;      // hits beyond are dropped
constexpr double float32_rel = 0x1p-24;       // float32 rounding, relative

std::string num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string object_origin(int k) { return "objects/" + std::to_string(k); }

bool is_identity(const Mat4& m) { return m == Mat4(1.0); }

bool is_affine(const Mat4& m) {
  return m[0][3] == 0.0 && m[1][3] == 0.0 && m[2][3] == 0.0 && m[3][3] == 1.0;
}

Vec3 transform_point(const Mat4& m, const Vec3& p) { return Vec3(m * glm::dvec4(p, 1.0)); }

// S·M·S⁻¹ for S = scale·I: the linear part is unchanged, the translation scales.
Mat4 scaled_matrix(const Mat4& m, double scale) {
  Mat4 r = m;
  r[3][0] *= scale;
  r[3][1] *= scale;
  r[3][2] *= scale;
  return r;
}

const ObjectCommon* common_of(const Scene& scene, const ObjectRef& ref) {
  const auto in = [&](const auto& v) { return ref.index >= 0 && static_cast<std::size_t>(ref.index) < v.size(); };
  switch (ref.kind) {
    case ObjectKind::sphere: return in(scene.spheres) ? &scene.spheres[static_cast<std::size_t>(ref.index)] : nullptr;
    case ObjectKind::plane: return in(scene.planes) ? &scene.planes[static_cast<std::size_t>(ref.index)] : nullptr;
    case ObjectKind::box: return in(scene.boxes) ? &scene.boxes[static_cast<std::size_t>(ref.index)] : nullptr;
    case ObjectKind::triangle: return in(scene.triangles) ? &scene.triangles[static_cast<std::size_t>(ref.index)] : nullptr;
    case ObjectKind::mesh: return in(scene.meshes) ? &scene.meshes[static_cast<std::size_t>(ref.index)] : nullptr;
  }
  return nullptr;
}

// Upper bound on the spectral norm of a 3×3 matrix: sqrt of the Gershgorin bound on the largest
// eigenvalue of AᵀA (exact for rotations and diagonal matrices).
double spectral_norm_upper_bound(const glm::dmat3& a) {
  const glm::dmat3 b = glm::transpose(a) * a;
  double worst = 0;
  for (int r = 0; r < 3; ++r) {
    double row = 0;
    for (int c = 0; c < 3; ++c) row += std::abs(b[c][r]);
    worst = std::max(worst, row);
  }
  return std::sqrt(worst) * (1 + 1e-12);
}

// Distance from p to triangle abc (Ericson, Real-Time Collision Detection §5.1.5).
double point_triangle_distance(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = glm::dot(ab, ap), d2 = glm::dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return glm::length(p - a);
  const Vec3 bp = p - b;
  const double d3 = glm::dot(ab, bp), d4 = glm::dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return glm::length(p - b);
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return glm::length(p - (a + ab * (d1 / (d1 - d3))));
  const Vec3 cp = p - c;
  const double d5 = glm::dot(ab, cp), d6 = glm::dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return glm::length(p - c);
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return glm::length(p - (a + ac * (d2 / (d2 - d6))));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return glm::length(p - (b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)))));
  const double denom = 1 / (va + vb + vc);
  return glm::length(p - (a + ab * (vb * denom) + ac * (vc * denom)));
}

// Distance from p to the surface of an axis-aligned box.
double point_box_surface_distance(const Vec3& p, const Vec3& lo, const Vec3& hi) {
  const Vec3 q = glm::clamp(p, glm::min(lo, hi), glm::max(lo, hi));
  if (q != p) return glm::length(p - q);
  const Vec3 a = p - glm::min(lo, hi), b = glm::max(lo, hi) - p;
  return std::min({a.x, a.y, a.z, b.x, b.y, b.z});
}

// The world plane of a (transformed) plane object: unit normal and a point.
void world_plane(const Plane& plane, Vec3& normal, Vec3& point) {
  const glm::dmat3 a(plane.transform);
  normal = glm::normalize(normal_matrix(a) * plane.normal);
  point = transform_point(plane.transform, plane.point);
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Bounds and scale.

void Bounds::add(const Vec3& p) {
  if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) return;
  lo = glm::min(lo, p);
  hi = glm::max(hi, p);
}

void Bounds::add(const Bounds& b) {
  if (b.empty()) return;
  add(b.lo);
  add(b.hi);
}

double Bounds::extent() const {
  if (empty()) return 0;
  const Vec3 d = hi - lo;
  return std::max({d.x, d.y, d.z});
}

Vec3 Bounds::center() const { return empty() ? Vec3(0) : (lo + hi) * 0.5; }

double Bounds::half_diagonal() const { return empty() ? 0 : 0.5 * glm::length(hi - lo); }

Bounds object_bounds(const Scene& scene, const ObjectRef& ref) {
  Bounds b;
  const ObjectCommon* common = common_of(scene, ref);
  if (common == nullptr) return b;
  const Mat4& m = common->transform;
  const auto add_box = [&](const Vec3& lo, const Vec3& hi) {
    for (int i = 0; i < 8; ++i)
      b.add(transform_point(m, Vec3((i & 1) ? hi.x : lo.x, (i & 2) ? hi.y : lo.y, (i & 4) ? hi.z : lo.z)));
  };
  const auto i = static_cast<std::size_t>(ref.index);
  switch (ref.kind) {
    case ObjectKind::sphere: {
      const Sphere& s = scene.spheres[i];
      add_box(s.center - Vec3(s.radius), s.center + Vec3(s.radius));
      break;
    }
    case ObjectKind::plane: break;
    case ObjectKind::box: add_box(scene.boxes[i].min, scene.boxes[i].max); break;
    case ObjectKind::triangle:
      for (const Vec3& v : scene.triangles[i].vertices) b.add(transform_point(m, v));
      break;
    case ObjectKind::mesh:
      for (const Vec3& v : scene.meshes[i].positions) b.add(transform_point(m, v));
      break;
  }
  return b;
}

Bounds scene_bounds(const Scene& scene) {
  Bounds b;
  for (const ObjectRef& ref : scene.objects) b.add(object_bounds(scene, ref));
  if (scene.output.width > 0 && scene.output.height > 0) {
    const CameraFrame frame = make_camera_frame(scene.camera, scene.output.width, scene.output.height);
    b.add(frame.origin);
    if (frame.orthographic)
      for (double x : {-0.5, 0.5})
        for (double y : {-0.5, 0.5}) b.add(frame.origin + x * frame.R + y * frame.U);
  } else {
    b.add(scene.camera.position);
  }
  for (const Light& light : scene.lights)
    if (light.type == LightType::point) b.add(light.position);
  return b;
}

double choose_scale(double extent) {
  if (!(extent > 0) || !std::isfinite(extent)) return 1;
  if (extent >= comfortable_extent_min && extent <= comfortable_extent_max) return 1;
  int k = 0;
  while (k < 1000 && std::ldexp(extent, k) < comfortable_extent_min) ++k;
  while (k > -1000 && std::ldexp(extent, k) > comfortable_extent_max) --k;
  return std::ldexp(1.0, k);
}

double distance_lower_bound(const Scene& scene, const ObjectRef& ref, const Vec3& point) {
  const ObjectCommon* common = common_of(scene, ref);
  if (common == nullptr) return inf;
  const auto i = static_cast<std::size_t>(ref.index);
  if (ref.kind == ObjectKind::plane) {
    Vec3 n, p;
    world_plane(scene.planes[i], n, p);
    return std::abs(glm::dot(n, point - p));
  }
  // World distances are at least object-space distances divided by ‖A⁻¹‖.
  Vec3 q = point;
  double factor = 1;
  if (!is_identity(common->transform)) {
    q = transform_point(glm::inverse(common->transform), point);
    factor = 1 / spectral_norm_upper_bound(glm::inverse(glm::dmat3(common->transform)));
  }
  double d = inf;
  switch (ref.kind) {
    case ObjectKind::sphere: {
      const Sphere& s = scene.spheres[i];
      d = std::abs(glm::length(q - s.center) - s.radius);
      break;
    }
    case ObjectKind::plane: break;
    case ObjectKind::box: d = point_box_surface_distance(q, scene.boxes[i].min, scene.boxes[i].max); break;
    case ObjectKind::triangle: {
      const Triangle& t = scene.triangles[i];
      d = point_triangle_distance(q, t.vertices[0], t.vertices[1], t.vertices[2]);
      break;
    }
    case ObjectKind::mesh: {
      const Mesh& mesh = scene.meshes[i];
      const auto n = static_cast<int>(mesh.positions.size());
      for (const glm::ivec3& f : mesh.indices) {
        if (f.x < 0 || f.y < 0 || f.z < 0 || f.x >= n || f.y >= n || f.z >= n) continue;
        d = std::min(d, point_triangle_distance(q, mesh.positions[static_cast<std::size_t>(f.x)],
                                                mesh.positions[static_cast<std::size_t>(f.y)],
                                                mesh.positions[static_cast<std::size_t>(f.z)]));
      }
      break;
    }
  }
  return d * factor;
}

double inverse_square_epsilon(double clearance_pov, double extent_pov) {
  double reference = 1;
  if (clearance_pov > 0 && std::isfinite(clearance_pov)) reference = clearance_pov;
  else if (extent_pov > 0 && std::isfinite(extent_pov)) reference = extent_pov;
  int e = 0;
  std::frexp(1e-5 * reference, &e);  // 1e-5·reference in [2^(e−1), 2^e)
  return std::ldexp(1.0, std::clamp(e - 1, -30, 20));
}

ScenePlan plan_scene(const Scene& scene) {
  ScenePlan plan;
  const std::string src = scene.source.empty() ? std::string("scene") : scene.source.string();
  const auto error = [&](const std::string& where, const std::string& message) {
    plan.errors.push_back({src + "#/" + where, message});
  };

  if (scene.output.width <= 0 || scene.output.height <= 0 || scene.output.samples <= 0)
    error("output", "expected width, height and samples > 0");
  for (std::size_t k = 0; k < scene.objects.size(); ++k) {
    const ObjectRef& ref = scene.objects[k];
    const std::string where = object_origin(static_cast<int>(k));
    const ObjectCommon* common = common_of(scene, ref);
    if (common == nullptr) {
      error(where, std::string("no ") + to_string(ref.kind) + " with index " + std::to_string(ref.index));
      continue;
    }
    if (common->material < 0 || static_cast<std::size_t>(common->material) >= scene.materials.size())
      error(where + "/material", "material index " + std::to_string(common->material) + " out of range");
    const Mat4& m = common->transform;
    bool finite = true;
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) finite = finite && std::isfinite(m[c][r]);
    const double det = glm::determinant(glm::dmat3(m));
    if (!finite) error(where + "/transform", "transform is not finite");
    else if (!is_affine(m)) error(where + "/transform", "transform is not affine: POV-Ray's matrix has no projective row");
    else if (!(std::abs(det) > 0) || !std::isfinite(det)) error(where + "/transform", "transform is singular");
    if (ref.kind == ObjectKind::mesh) {
      const Mesh& mesh = scene.meshes[static_cast<std::size_t>(ref.index)];
      const auto n = static_cast<int>(mesh.positions.size());
      if (!mesh.normals.empty() && mesh.normals.size() != mesh.positions.size())
        error(where + "/normals", "expected one normal per position");
      for (std::size_t t = 0; t < mesh.indices.size(); ++t) {
        const glm::ivec3& f = mesh.indices[t];
        if (f.x < 0 || f.y < 0 || f.z < 0 || f.x >= n || f.y >= n || f.z >= n) {
          error(where + "/indices/" + std::to_string(t), "vertex index out of range");
          break;
        }
      }
    }
  }

  // Equal meshes (the same OBJ file used by several objects) share one declaration.
  plan.mesh_declaration.assign(scene.objects.size(), -1);
  std::vector<int> distinct;
  for (std::size_t k = 0; k < scene.objects.size(); ++k) {
    const ObjectRef& ref = scene.objects[k];
    if (ref.kind != ObjectKind::mesh || common_of(scene, ref) == nullptr) continue;
    const Mesh& mesh = scene.meshes[static_cast<std::size_t>(ref.index)];
    if (mesh.indices.empty()) continue;
    int same = static_cast<int>(k);
    for (int d : distinct) {
      const Mesh& other = scene.meshes[static_cast<std::size_t>(scene.objects[static_cast<std::size_t>(d)].index)];
      if (other.indices == mesh.indices && other.positions == mesh.positions && other.normals == mesh.normals) {
        same = d;
        break;
      }
    }
    if (same == static_cast<int>(k)) distinct.push_back(same);
    plan.mesh_declaration[k] = same;
  }

  plan.bounds = scene_bounds(scene);
  plan.scale = choose_scale(plan.bounds.extent());
  // Directional lights sit this far behind the scene centre: beyond every bounded object by
  // more than POV-Ray's 1e7 ray limit plus the longest primary ray, so that POV-Ray's light
  // plane (objects behind it do not shadow) never cuts a shadow ray it could trace.
  const double needed = 2 * pov_max_distance + plan.scale * plan.bounds.half_diagonal() + 1;
  plan.parallel_distance = std::ldexp(1.0, static_cast<int>(std::ceil(std::log2(needed))));

  plan.light_clearance.assign(scene.lights.size(), inf);
  plan.fade_epsilon.assign(scene.lights.size(), 0);
  for (std::size_t i = 0; i < scene.lights.size(); ++i) {
    const Light& light = scene.lights[i];
    if (light.type != LightType::point) continue;
    double clearance = inf;
    for (const ObjectRef& ref : scene.objects) clearance = std::min(clearance, distance_lower_bound(scene, ref, light.position));
    plan.light_clearance[i] = clearance;
    if (light.attenuation.model == AttenuationModel::inverse_square)
      plan.fade_epsilon[i] = inverse_square_epsilon(plan.scale * clearance, plan.scale * plan.bounds.extent());
  }
  return plan;
}

// ---------------------------------------------------------------------------------------------
// Camera, finishes, lights.

PovCamera convert_camera(const Camera& camera, const Output& output, double scale) {
  const CameraFrame frame = make_camera_frame(camera, output.width, output.height);
  PovCamera c;
  c.orthographic = frame.orthographic;
  c.location = frame.origin * scale;
  c.direction = frame.D;
  c.right = frame.orthographic ? frame.R * scale : frame.R;
  c.up = frame.orthographic ? frame.U * scale : frame.U;
  return c;
}

PovFinish convert_finish(const Material& material, bool ambient, bool lit, TermSelection terms) {
  PovFinish f;
  f.ambient = ambient ? material.ka : 0;
  f.phong_size = material.n > 0 ? std::min(material.n, static_cast<double>(FLT_MAX)) : 1;
  if (!lit) return f;
  if (terms != TermSelection::specular) f.diffuse = material.kd;
  if (terms != TermSelection::diffuse) {
    if (material.n > 0) {
      f.phong = material.ks;
    } else {
      f.specular = material.ks;
      f.roughness = zero_exponent_roughness;
    }
  }
  return f;
}

PovLight convert_light(const Scene& scene, const ScenePlan& plan, int index, double range) {
  const auto i = static_cast<std::size_t>(index);
  const Light& light = scene.lights[i];
  const double s = plan.scale;
  PovLight l;
  l.origin = "lights/" + std::to_string(index);
  l.color = light.intensity / range;
  if (light.type == LightType::directional) {
    const Vec3 dir = glm::normalize(light.direction);
    const Vec3 c = plan.bounds.center() * s;
    l.parallel = true;
    l.point_at = c;
    l.location = c - dir * plan.parallel_distance;
    l.comment = "light " + std::to_string(index) + ": directional";
    return l;
  }
  l.location = light.position * s;
  const Attenuation& a = light.attenuation;
  switch (a.model) {
    case AttenuationModel::none: l.comment = "light " + std::to_string(index) + ": point, no attenuation"; break;
    case AttenuationModel::inverse_square: {
      // 2/(1 + (d/ε)²) · s²/(2ε²) = s²/(ε² + d²) ≈ s²/d², and d is in POV units (× s).
      const double eps = plan.fade_epsilon[i];
      l.fade_distance = eps;
      l.fade_power = 2;
      l.color *= s * s / (2 * eps * eps);
      l.comment = "light " + std::to_string(index) + ": point, inverse_square via fade_distance epsilon";
      break;
    }
    case AttenuationModel::windowed:
      l.comment = "light " + std::to_string(index) + ": point, windowed (function pattern blend)";
      break;
    case AttenuationModel::pov_fade:
      if (a.power > 0) {
        l.fade_distance = a.distance * s;
        l.fade_power = a.power;
      }
      l.comment = "light " + std::to_string(index) + ": point, pov_fade";
      break;
  }
  return l;
}

PovWindow convert_window(const Light& light, double scale) {
  return PovWindow{light.position * scale, light.attenuation.radius * scale, light.attenuation.exponent};
}

// ---------------------------------------------------------------------------------------------
// Object ids.

Color encode_object_id(int object_index) {
  const auto k = static_cast<std::uint32_t>(object_index + 1);
  return Color(static_cast<double>(k & 0xFFFFu) / 65535.0, static_cast<double>(k >> 16) / 65535.0, 0.0);
}

int decode_object_id(std::uint16_t r, std::uint16_t g) { return static_cast<int>(r) + 65536 * static_cast<int>(g) - 1; }

// ---------------------------------------------------------------------------------------------
// Passes.

namespace {

PovShape convert_shape(const Scene& scene, const ObjectRef& ref, double s) {
  const auto i = static_cast<std::size_t>(ref.index);
  switch (ref.kind) {
    case ObjectKind::sphere: return PovSphere{scene.spheres[i].center * s, scene.spheres[i].radius * s};
    case ObjectKind::plane: {
      // plane { N, d } is N·p = d with N normalised but d not divided by |N|: give both exactly.
      const Plane& p = scene.planes[i];
      const Vec3 n = glm::normalize(p.normal);
      return PovPlane{n, glm::dot(n, p.point) * s};
    }
    case ObjectKind::box: return PovBox{scene.boxes[i].min * s, scene.boxes[i].max * s};
    case ObjectKind::triangle: {
      const Triangle& t = scene.triangles[i];
      return PovTriangle{{t.vertices[0] * s, t.vertices[1] * s, t.vertices[2] * s}};
    }
    case ObjectKind::mesh: {
      const Mesh& m = scene.meshes[i];
      PovMesh2 mesh;
      mesh.vertices.reserve(m.positions.size());
      for (const Vec3& v : m.positions) mesh.vertices.push_back(v * s);
      mesh.normals = m.normals;
      mesh.faces = m.indices;
      return mesh;
    }
  }
  return PovSphere{};
}


}  // namespace

std::string mesh_identifier(int object_index) { return "Phong_Mesh_" + std::to_string(object_index); }

std::vector<PovMeshDeclaration> declare_meshes(const Scene& scene, const ScenePlan& plan) {
  std::vector<PovMeshDeclaration> out;
  std::vector<std::size_t> slot(plan.mesh_declaration.size(), 0);
  for (std::size_t k = 0; k < plan.mesh_declaration.size() && k < scene.objects.size(); ++k) {
    const int d = plan.mesh_declaration[k];
    if (d < 0) continue;
    if (d == static_cast<int>(k)) {
      const ObjectRef& ref = scene.objects[k];
      PovMeshDeclaration decl;
      decl.identifier = mesh_identifier(d);
      decl.mesh = std::get<PovMesh2>(convert_shape(scene, ref, plan.scale));
      decl.comment = "mesh of object " + std::to_string(k) + ", declared once for every pass of the export" +
                     (ref.name.empty() ? "" : "; object name:");
      decl.name = ref.name;
      decl.origin = object_origin(d);
      slot[k] = out.size();
      out.push_back(std::move(decl));
    }
    out[slot[static_cast<std::size_t>(d)]].objects.push_back(static_cast<int>(k));
  }
  return out;
}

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
      if (light.type == LightType::point && light.attenuation.model == AttenuationModel::windowed)
        pov.window = convert_window(light, s);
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
  if (s != 1) pov.comments.push_back("every length is multiplied by " + num(s) + " (a power of two); the image is unchanged");

  if (content.kind != Kind::id) {
    const bool ambient = content.kind == Kind::scene || content.kind == Kind::ambient;
    const bool lit = content.kind == Kind::scene || content.kind == Kind::light;
    for (std::size_t m = 0; m < scene.materials.size(); ++m) {
      const Material& mat = scene.materials[m];
      PovTexture t;
      t.pigment = mat.color;
      t.finish = convert_finish(mat, ambient, lit, content.terms);
      t.comment = "material " + std::to_string(m);
      t.name = mat.name;
      pov.textures.push_back(t);
    }
  }

  for (std::size_t k = 0; k < scene.objects.size(); ++k) {
    const ObjectRef& ref = scene.objects[k];
    const ObjectCommon* common = common_of(scene, ref);
    if (common == nullptr) continue;
    if (ref.kind == ObjectKind::mesh && scene.meshes[static_cast<std::size_t>(ref.index)].indices.empty()) continue;
    PovObject o;
    o.origin = object_origin(static_cast<int>(k));
    o.comment = "object " + std::to_string(k) + ": " + to_string(ref.kind);
    o.name = ref.name;
    const int declared = k < plan.mesh_declaration.size() ? plan.mesh_declaration[k] : -1;
    if (ref.kind == ObjectKind::mesh && declared >= 0)
      o.shape = PovDeclared{mesh_identifier(declared)};
    else
      o.shape = convert_shape(scene, ref, s);
    if (!is_identity(common->transform)) o.matrix = scaled_matrix(common->transform, s);
    o.no_shadow = no_shadow;
    if (content.kind == Kind::id) {
      PovTexture t;
      t.pigment = encode_object_id(common->object);
      t.finish.ambient = 1;
      t.comment = "id of object " + std::to_string(common->object);
      o.texture = static_cast<int>(pov.textures.size());
      pov.textures.push_back(t);
    } else {
      o.texture = common->material;
    }
    pov.objects.push_back(std::move(o));
  }
  return pov;
}

// ---------------------------------------------------------------------------------------------
// Fidelity.

namespace {

// Largest distance along any camera ray at which it meets the plane (inf if the horizon is in
// view, 0 if no ray meets it), in scene units.
double plane_max_hit_distance(const Scene& scene, const Plane& plane) {
  const CameraFrame f = make_camera_frame(scene.camera, scene.output.width, scene.output.height);
  Vec3 n, p;
  world_plane(plane, n, p);
  double worst = 0;
  if (f.orthographic) {
    const double nd = glm::dot(n, glm::normalize(f.D));
    if (nd == 0) return 0;
    for (double x : {-0.5, 0.5})
      for (double y : {-0.5, 0.5}) worst = std::max(worst, glm::dot(n, p - (f.origin + x * f.R + y * f.U)) / nd);
    return worst;
  }
  const double h = glm::dot(n, p - f.origin);
  double min_nw = inf, max_w = 0;
  int positive = 0, negative = 0;
  for (double x : {-0.5, 0.5})
    for (double y : {-0.5, 0.5}) {
      const Vec3 w = f.D + x * f.R + y * f.U;
      const double nw = glm::dot(n, w);
      positive += nw > 0;
      negative += nw < 0;
      min_nw = std::min(min_nw, std::abs(nw));
      max_w = std::max(max_w, glm::length(w));
    }
  if (positive != 4 && negative != 4) return inf;       // the horizon is in view
  if ((positive == 4) != (h > 0)) return 0;             // the plane is behind every ray
  return std::abs(h) * max_w / min_nw;
}

}  // namespace

Fidelity describe_fidelity(const Scene& scene, const ScenePlan& plan, double range) {
  Fidelity fid;
  const double s = plan.scale;
  auto& exact = fid.exact;
  auto& approx = fid.approximations;

  exact.push_back("camera: make_camera_frame's D, R, U written as direction/right/up with no look_at, angle or sky: "
                  "POV-Ray shoots the same rays through the same pixel centres");
  exact.push_back("output: #version 3.7, assumed_gamma 1.0, +FN16 File_Gamma=1.0: linear 16-bit PNG, round to nearest");
  exact.push_back("sampling: " + std::to_string(scene.output.samples) + "x" + std::to_string(scene.output.samples) +
                  " samples per pixel are the pixel centres of a render " + std::to_string(scene.output.samples) +
                  "x larger with -A; the harness box-averages");
  exact.push_back("scale: every length x " + num(s) + " (a power of two, exact in binary floating point), "
                  "inverse-square intensities x scale^2: the image is unchanged");
  if (range != 1) exact.push_back("range: light colours, ambient_light and background divided by " + num(range) + "; the harness multiplies back");
  exact.push_back("ambient term Ia*Ka*O: global ambient_light Ia, finish ambient Ka, pigment O");
  exact.push_back("background: background { color rgb } in the pass that carries the ambient term, black elsewhere");
  exact.push_back("diffuse term Kd*O*max(L.N,0): finish diffuse Kd, brilliance 1; normals face-forwarded against the ray in both");

  bool any_positive_n = false, any_zero_n = false;
  for (const Material& m : scene.materials) (m.n > 0 ? any_positive_n : any_zero_n) = true;
  if (any_positive_n)
    exact.push_back("specular Ks*max(V.R,0)^n, n > 0: phong Ks phong_size n (POV-Ray's (R.L)^n with R the mirrored eye ray "
                    "equals (V.R)^n; both take the light's colour and vanish where L.N <= 0)");
  if (any_zero_n)
    exact.push_back("specular with n = 0 (Ks wherever L.N > 0): specular Ks roughness 1e30, i.e. Blinn exponent 1e-30, "
                    "pow(N.H, 1e-30) = 1 exactly and N.H > 0 wherever N.L > 0 (phong would need R.L > 0)");

  for (std::size_t m = 0; m < scene.materials.size(); ++m) {
    const Material& mat = scene.materials[m];
    if (mat.kd < 0 || mat.ks < 0)
      approx.push_back({"material " + std::to_string(m) + ": negative Kd or Ks", "POV-Ray ignores a negative diffuse, phong or "
                                                                                 "specular coefficient: that term is 0 there"});
    if (!(mat.n > 0) || mat.ks == 0) continue;
    const double stored = static_cast<double>(static_cast<float>(std::min(mat.n, static_cast<double>(FLT_MAX))));
    if (mat.n > FLT_MAX)
      approx.push_back({"material " + std::to_string(m) + ": n = " + num(mat.n) + " exceeds float32, written as " + num(FLT_MAX),
                        "differs only where V.R = 1 exactly"});
    else if (stored != mat.n)
      approx.push_back({"material " + std::to_string(m) + ": POV-Ray stores phong_size n = " + num(mat.n) + " in float32",
                        "absolute <= Ks*Ip*|dn/n|/e = Ks*Ip*" + num(std::abs(stored - mat.n) / mat.n / std::exp(1.0))});
    if (stored >= 60)
      approx.push_back({"material " + std::to_string(m) + ": POV-Ray drops phong where R.L <= 8e-4 (phong_size >= 60)",
                        "dropped value <= Ks*Ip*8e-4^n = Ks*Ip*" + num(std::pow(8e-4, stored))});
  }

  bool any_shadows = false;
  for (std::size_t i = 0; i < scene.lights.size(); ++i) {
    const Light& light = scene.lights[i];
    const std::string name = "light " + std::to_string(i);
    any_shadows = any_shadows || light.shadows;
    exact.push_back(name + (light.shadows ? ": shadows on (shadow rays as ours)"
                                          : ": shadows off via no_shadow on every object of its pass (never shadowless, which drops highlights)"));
    if (light.type == LightType::directional) {
      exact.push_back(name + ": directional, parallel point_at; location " + num(plan.parallel_distance) +
                      " POV units behind the scene centre, so no occluder POV-Ray can trace lies behind its light plane; never attenuated");
      continue;
    }
    const Attenuation& a = light.attenuation;
    switch (a.model) {
      case AttenuationModel::none: exact.push_back(name + ": point, no attenuation"); break;
      case AttenuationModel::pov_fade:
        exact.push_back(name + ": pov_fade as fade_distance D*scale fade_power p (2/(1+(d/D)^p))");
        break;
      case AttenuationModel::windowed:
        exact.push_back(name + ": windowed max(1-(d/r0)^n,0) in its own pass: every texture blended with black by a function "
                               "pattern evaluating the attenuation at the hit point");
        break;
      case AttenuationModel::inverse_square: {
        const double eps = plan.fade_epsilon[i];
        const double clearance = plan.light_clearance[i] * s;  // POV units
        std::string bound;
        if (clearance > 0 && std::isfinite(clearance))
          bound = "relative error <= (eps/d_min)^2 = " + num((eps / clearance) * (eps / clearance)) + " (d_min >= " +
                  num(plan.light_clearance[i]) + " scene units from the light to any surface)";
        else
          bound = "relative error (eps/d)^2 at distance d (POV units); a surface may touch the light, where it is unbounded";
        approx.push_back({name + ": inverse_square via fade_distance " + num(eps) + " fade_power 2, colour x scale^2/(2 eps^2)", bound});
        if (!(plan.light_clearance[i] >= a.min_distance))
          approx.push_back({name + ": surfaces may come closer than min_distance " + num(a.min_distance),
                            "there ours is 1/min_distance^2, POV-Ray's 1/(eps^2+d^2) is larger"});
        break;
      }
    }
  }

  for (std::size_t k = 0; k < scene.objects.size(); ++k) {
    const ObjectRef& ref = scene.objects[k];
    const ObjectCommon* common = common_of(scene, ref);
    if (common == nullptr) continue;
    const std::string name = "object " + std::to_string(k) + " (" + to_string(ref.kind) + ")";
    if (ref.kind == ObjectKind::plane) {
      const double t = plane_max_hit_distance(scene, scene.planes[static_cast<std::size_t>(ref.index)]);
      if (t * s >= pov_max_distance)
        approx.push_back({name + ": POV-Ray drops hits beyond 1e7 POV units (" + num(pov_max_distance / s) + " scene units)",
                          std::isinf(t) ? std::string("the horizon is in view: pixels near it may show the background instead of the plane")
                                        : "camera rays meet it up to " + num(t) + " scene units away"});
    }
    if (ref.kind != ObjectKind::mesh) continue;
    const Mesh& mesh = scene.meshes[static_cast<std::size_t>(ref.index)];
    if (mesh.indices.empty()) {
      exact.push_back(name + ": no triangles, not exported (it is invisible in both)");
      continue;
    }
    double max_coord = 0;
    for (const Vec3& v : mesh.positions) max_coord = std::max({max_coord, std::abs(v.x), std::abs(v.y), std::abs(v.z)});
    approx.push_back({name + ": mesh2 stores vertices" + std::string(mesh.normals.empty() ? "" : " and normals") + " in float32",
                      "vertex error <= 2^-24 * " + num(max_coord) + " = " + num(max_coord * float32_rel) +
                          " scene units (object space); normals relative 6e-8"});
    if (mesh.normals.empty()) continue;
    exact.push_back(name + ": mesh2 normal_vectors, normalised barycentric interpolation of the unit vertex normals");
    // POV-Ray flat-shades a triangle whose three normals differ by squared distance <= 1e-10.
    // Ours interpolates them; the interpolated normal lies in the cone of the three, so its angle
    // to the face normal is at most the largest vertex normal's.
    int flat = 0;
    double worst = 0;
    for (const glm::ivec3& f : mesh.indices) {
      const auto at = [&](int v) { return static_cast<std::size_t>(v); };
      if (f.x < 0 || f.y < 0 || f.z < 0 || at(f.x) >= mesh.normals.size() || at(f.y) >= mesh.normals.size() ||
          at(f.z) >= mesh.normals.size())
        continue;
      const Vec3 n1 = mesh.normals[at(f.x)], n2 = mesh.normals[at(f.y)], n3 = mesh.normals[at(f.z)];
      const Vec3 d1 = n1 - n2, d2 = n1 - n3;
      if (glm::dot(d1, d1) > pov_epsilon || glm::dot(d2, d2) > pov_epsilon) continue;
      const Vec3 g = glm::cross(mesh.positions[at(f.z)] - mesh.positions[at(f.x)], mesh.positions[at(f.y)] - mesh.positions[at(f.x)]);
      if (glm::length(g) == 0) continue;
      ++flat;
      for (const Vec3& n : {n1, n2, n3}) {
        const double angle = std::atan2(glm::length(glm::cross(g, n)), std::abs(glm::dot(g, n)));
        worst = std::max(worst, angle);
      }
    }
    if (flat > 0 && worst > 1e-7)
      approx.push_back({name + ": " + std::to_string(flat) + " triangles have three vertex normals within 1e-5 of each other; "
                                                             "POV-Ray shades them with the face normal",
                        "shading normal differs by <= " + num(worst) + " rad"});
  }

  if (!scene.lights.empty() && !scene.objects.empty()) {
    approx.push_back({"POV-Ray colour arithmetic (pigments, finish coefficients, light colours, image) is float32",
                      "relative 2^-24 = 6e-8 per operation: at most 1 LSB16 at a rounding tie"});
    approx.push_back({"POV-Ray skips a light entirely where 0 < N.L < 1e-10",
                      "only samples within 1e-10 rad of a light's terminator; there ours adds at most Ip*f*(Kd*1e-10 + Ks)"});
    approx.push_back({"POV-Ray skips a light whose colour x attenuation (/range) is below 1e-10 in every channel",
                      "the skipped value is below 1e-10*(Kd+Ks) in image units (1e-5 LSB16)"});
    if (any_shadows)
      approx.push_back({"POV-Ray counts shadow occluders only at 1e-3 < t < d - 1e-3 POV units (its shadow cache may accept 1e-4 < t)",
                        "only occluders within " + num(pov_shadow_tolerance / s) + " scene units of the shaded point or the light (contact points)"});
  } else if (!scene.objects.empty()) {
    approx.push_back({"POV-Ray colour arithmetic is float32", "relative 6e-8: at most 1 LSB16 at a rounding tie"});
  }
  if (!scene.objects.empty()) {
    approx.push_back({"POV-Ray ignores primary hits closer than 1e-4 POV units", "only surfaces within " +
                                                                                  num(pov_min_isect_depth / s) + " scene units of the camera"});
    approx.push_back({"grazing rays: POV-Ray needs sphere half-chord^2 > 1e-10 and abs(N.D) >= 1e-10 for planes and triangles; "
                      "its bounding boxes are float32",
                      "only rays within about 1e-5 (relative) of a silhouette or of a surface's plane"});
  }
  approx.push_back({"PNG16 clips every pass at 1, i.e. at range = " + num(range) + " in scene units",
                    "exact while every pass stays <= range; the harness treats 65535 as clipped"});
  return fid;
}

}  // namespace phong::pov
