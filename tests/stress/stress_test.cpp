// The stress suite (docs/robustness.md): scale, self-intersection and leaks, the terminator and
// grazing angles, extreme exponents and coefficients, lights at and near surfaces, degenerate
// geometry. Each case compares the renderer with the closed form evaluated in long double
// (reference.h) or with a derived exact value, reports its worst error (printed as
// "[stress] case: worst …" and recorded as a test property), and checks every pixel of every
// image it renders for NaN and Inf. It does not test POV-Ray agreement (tests/povexport does).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include "reference.h"
#include "renderer/render.h"
#include "renderer/shading.h"
#include "renderer/trace.h"
#include "scene/loader.h"
#include "scene/obj_loader.h"
#include "scene/text.h"
#include "../renderer/scene_builder.h"

namespace phong {
namespace {

using stress::Real;
using stress::V3;

// One LSB of 16-bit output: the tolerance of the scale case (the issue's "within 1 LSB").
constexpr double kLsb16 = 1.0 / 65535.0;
// Closed-form checks of single values: the renderer evaluates the same formula in double, so
// its relative error is a few ULP times the condition of the formula; 1e-9 leaves room for
// pow with n = 10^6 (relative error ≈ n·ε_double ≈ 2·10^-10).
constexpr double kRelative = 1e-9;

// ---- figures: the worst error of every case, printed once at the end -------------------------

struct Figure {
  double worst = 0;
  long long checked = 0;
  std::string unit;
};
std::map<std::string, Figure>& figures() {
  static std::map<std::string, Figure> f;
  return f;
}
void record(const std::string& name, double error, const std::string& unit, long long checked = 1) {
  Figure& f = figures()[name];
  f.worst = std::max(f.worst, error);
  f.checked += checked;
  f.unit = unit;
}

class FiguresPrinter : public ::testing::Environment {
 public:
  void TearDown() override {
    for (const auto& [name, f] : figures())
      std::printf("[stress] %-34s worst %.3g %s over %lld checks\n", name.c_str(), f.worst, f.unit.c_str(),
                  f.checked);
  }
};
const auto* const printer = ::testing::AddGlobalTestEnvironment(new FiguresPrinter);

// ---- helpers ---------------------------------------------------------------------------------

// Every pixel of every layer is finite (the issue: "checked for NaN and Inf on every pixel").
void expect_finite(const ImageLayers& im, const std::string& what) {
  long long bad = 0;
  for (const FloatBuffer* layer : {&im.color, &im.ambient, &im.diffuse, &im.specular, &im.normal, &im.depth, &im.id})
    for (float v : *layer) bad += std::isfinite(v) ? 0 : 1;
  EXPECT_EQ(bad, 0) << what << ": " << bad << " non-finite values";
  record("every image: non-finite values", static_cast<double>(bad), "values", static_cast<long long>(im.color.size()));
}

std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3g", v);
  return b;
}

double rel_error(double actual, Real expected) {
  const Real e = std::abs(static_cast<Real>(actual) - expected);
  const Real scale = std::abs(expected);
  return static_cast<double>(scale > 0 ? e / scale : e);
}

const double kScales[] = {1e-4, 1e-3, 1e-2, 1e-1, 1, 1e1, 1e2, 1e3, 1e4, 1e5};

// ---- 1. scale --------------------------------------------------------------------------------

// An inverse-square, a windowed and a directional light for a scene of size s (inverse-square
// intensity × s²).
void add_scaled_lights(Scene& sc, double s) {
  Light& a = test::add_point_light(sc, Vec3(3, 5, 4) * s, Color(30 * s * s));
  a.attenuation = InverseSquare{.min_distance = 1e-6 * s};
  Light& b = test::add_point_light(sc, Vec3(-3, 3.5, 2) * s, Color(0.5, 0.5, 0.7));
  b.attenuation = Windowed{.radius = 9 * s};
  test::add_directional_light(sc, glm::normalize(Vec3(1, -0.3, -0.5)), Color(0.2));
}

// What both scaled scenes stand on: a 40×30 view of the plane y = 0, its camera × s, and
// three materials.
struct ScaledStage {
  Scene sc;
  int red = 0, blue = 0;
};
ScaledStage scaled_stage(double s) {
  ScaledStage st;
  Scene& sc = st.sc;
  sc.output = {40, 30, 1};
  sc.camera.position = Vec3(0.5, 2.5, 6) * s;
  sc.camera.look_at = Vec3(0, 0.6, 0) * s;
  sc.camera.fov = 50;
  sc.ambient = Color(0.2);
  st.red = test::add_material(sc, {0.9, 0.2, 0.1}, 0.2, 0.6, 0.4, 30);
  const int grey = test::add_material(sc, {0.6, 0.6, 0.6}, 0.3, 0.7, 0.0, 1);
  st.blue = test::add_material(sc, {0.1, 0.3, 0.9}, 0.1, 0.5, 0.8, 200);
  test::add_plane(sc, {0, 0, 0}, {0, 1, 0}, grey);
  return st;
}

// A sphere resting on a plane, a box touching the plane, a triangle; an inverse-square, a
// windowed and a directional light; all lengths × s, inverse-square intensities × s².
Scene scaled_scene(double s) {
  auto [sc, red, blue] = scaled_stage(s);
  test::add_sphere(sc, Vec3(0, 1, 0) * s, 1 * s, red);
  test::add_box(sc, Vec3(1.3, 0, -1.2) * s, Vec3(2.3, 0.8, -0.2) * s, blue);
  test::add_triangle(sc, Vec3(-2.5, 0, -1) * s, Vec3(-1.2, 0, 0.5) * s, Vec3(-1.8, 1.6, -0.4) * s, blue);
  add_scaled_lights(sc, s);
  return sc;
}

// Every pixel of make(s) for each s of kScales against the long-double reference at its own
// scale, and against the image at s = 1. Pixels whose reference value jumps within 10^-6 pixel
// of the centre (silhouettes and shadow edges, where the answer depends on the last bit) are
// left out of the comparison. `objects` objects must all be in view at s = 1.
void expect_scale_invariant(Scene (*make)(double), int objects, const std::string& name) {
  const ImageLayers base = test::render_layers(make(1));
  for (int id = 0; id < objects; ++id)
    EXPECT_NE(std::find(base.id.begin(), base.id.end(), static_cast<float>(id)), base.id.end()) << "object " << id << " not in view";
  double worst_ref = 0, worst_base = 0;
  long long edges = 0, compared = 0;
  for (const double s : kScales) {
    const Scene sc = make(s);
    const ImageLayers im = test::render_layers(sc);
    expect_finite(im, name + " scale " + std::to_string(s));
    stress::Reference ref(sc);
    ref.set_scale(s);
    for (int j = 0; j < sc.output.height; ++j) {
      for (int i = 0; i < sc.output.width; ++i) {
        const Real fx = (i + 0.5L) / sc.output.width, fy = (j + 0.5L) / sc.output.height;
        const V3 c = ref.pixel(fx, fy);
        const Real dl = 1e-6L / sc.output.width;
        bool edge = false;
        for (const auto& [dx, dy] : {std::pair{dl, Real(0)}, {-dl, Real(0)}, {Real(0), dl}, {Real(0), -dl}}) {
          const V3 e = ref.pixel(fx + dx, fy + dy);
          for (int k = 0; k < 3; ++k) edge |= std::abs(e[k] - c[k]) > 0.1L * kLsb16;
        }
        if (edge) {
          ++edges;
          continue;
        }
        ++compared;
        const std::size_t p = (static_cast<std::size_t>(j) * static_cast<std::size_t>(sc.output.width) + static_cast<std::size_t>(i)) * 3;
        for (int k = 0; k < 3; ++k) {
          const auto clip = [](Real v) { return std::clamp<Real>(v, 0, 1); };
          const double e_ref = static_cast<double>(std::abs(clip(im.color[p + static_cast<std::size_t>(k)]) - clip(c[k])) / kLsb16);
          const double e_base = std::abs(std::clamp(im.color[p + static_cast<std::size_t>(k)], 0.f, 1.f) -
                                         std::clamp(base.color[p + static_cast<std::size_t>(k)], 0.f, 1.f)) / kLsb16;
          EXPECT_LE(e_ref, 1.0) << "s=" << s << " pixel (" << i << "," << j << ") channel " << k << ": "
                                << im.color[p + static_cast<std::size_t>(k)] << " vs reference " << static_cast<double>(c[k]);
          EXPECT_LE(e_base, 1.0) << "s=" << s << " pixel (" << i << "," << j << ") vs s=1";
          worst_ref = std::max(worst_ref, e_ref);
          worst_base = std::max(worst_base, e_base);
        }
      }
    }
  }
  record(name + ": vs long-double reference", worst_ref, "LSB16", compared);
  record(name + ": vs the image at s=1", worst_base, "LSB16", compared);
  record(name + ": edge pixels left out", static_cast<double>(edges), "pixels", compared + edges);
  EXPECT_LT(edges, compared / 20) << "too many ambiguous pixels for the comparison to mean anything";
}

TEST(StressScale, SameImageFromTenToTheMinusFourToTenToTheFiveWithinOneLsb) {
  expect_scale_invariant(scaled_scene, 4, "scale");
}

// On a plane, a closed cylinder on a tilted axis, a frustum and a cone with its apex up, and a
// disc with a hole, tilted: the round kinds, all lengths × s.
Scene scaled_round_scene(double s) {
  auto [sc, red, blue] = scaled_stage(s);
  test::add_object(sc, Cylinder{Vec3(-0.4, 0, 0.2) * s, Vec3(0.3, 1.6, -0.3) * s, 0.6 * s, false}, red);
  test::add_object(sc, Cone{Vec3(1.8, 0, -0.6) * s, 0.7 * s, Vec3(1.7, 1.2, -0.7) * s, 0.25 * s, false}, blue);
  test::add_object(sc, Cone{Vec3(-2, 0, -0.5) * s, 0.6 * s, Vec3(-1.9, 1.5, -0.6) * s, 0, false}, blue);
  test::add_object(sc, Disc{Vec3(0.4, 0.3, 1.6) * s, glm::normalize(Vec3(0.2, 1, 0.6)), 0.6 * s, 0.2 * s}, red);
  add_scaled_lights(sc, s);
  return sc;
}

TEST(StressScale, RoundKindsGiveTheSameImageAtEveryScaleWithinOneLsb) {
  expect_scale_invariant(scaled_round_scene, 5, "scale (round kinds)");
}

// The loader's limits on a transform's scale factors (scene/loader.h, kMaxScale, kMinScale)
// hold where the renderer still draws right: the scene scaled as a whole, the camera and lights
// by s and every object by a transform of a rotation and a stretch s · [2, 1, 0.5], so that each
// kind takes its inverted path (ellipsoid, oriented box, the round kinds' frames, the plane's
// normal), gives the image at s = 1 at the limits themselves: stretched first, the
// columns are exactly 2s, s and 0.5s long, so s = 5e99 makes the largest factor kMaxScale;
// rotated first, the rows are, so s = 2e-100 makes the smallest (1 / the inverse's longest
// column) kMinScale. (Scaled uniformly, each of these kinds vanished at 1e103 and 1e-103, where
// the determinant s³ leaves a double's range.) Compared within 1 LSB of 16 bits
// where the pixel and its four neighbours see the same object at s = 1 (an edge pixel's answer
// depends on the last bit), the ids there too; the colour only is held finite, as the depth
// layer is float, which holds no distance beyond 3.4e38. Not triangles or meshes: they are
// placed in world space, where their own limits are narrower (a face normal's length squares a
// cross product of edges, a fourth power: a triangle 1e100 across shaded as if its normal were
// 0; one 1e-100 across cast no shadow), whatever the transform.
std::string transformed_scene(double s, bool stretch_first) {
  const auto num = [](double x) { return format_number(x); };
  const std::string rotate = R"({"rotate": {"axis": [1, 2, 3], "degrees": 30}})";
  const std::string stretch = R"({"scale": [)" + num(2 * s) + ", " + num(s) + ", " + num(0.5 * s) + "]}";
  const std::string steps = "[" + (stretch_first ? stretch + ", " + rotate : rotate + ", " + stretch) + "]";
  std::string objects;
  const char* const kinds[] = {
      R"("type": "sphere", "center": [-1.6, 0.6, 0], "radius": 0.5)",
      R"("type": "cylinder", "base": [-0.4, 0, 0], "cap": [-0.4, 0.9, 0.2], "radius": 0.3)",
      R"("type": "cone", "base": [0.6, 0, 0], "base_radius": 0.4, "cap": [0.6, 0.9, 0], "cap_radius": 0.1)",
      R"("type": "disc", "center": [1.6, 0.5, 0], "normal": [0, 0.3, 1], "radius": 0.4, "hole_radius": 0.1)",
      R"("type": "box", "min": [-1.2, -1.1, -0.3], "max": [-0.6, -0.5, 0.3])",
      R"("type": "plane", "point": [0, -2.5, 0], "normal": [0, 1, 0.1])",
  };
  for (const char* kind : kinds)
    objects += std::string(objects.empty() ? "" : ", ") + "{" + kind + R"(, "material": "m", "transform": )" + steps + "}";
  const auto point = [&](double x, double y, double z) { return "[" + num(x * s) + ", " + num(y * s) + ", " + num(z * s) + "]"; };
  return R"({"format": "phong-scene", "version": 1, "output": {"width": 96, "height": 72},
      "camera": {"position": )" + point(0.5, 1, 9) + R"(, "look_at": [0, 0, 0], "fov": 40},
      "materials": {"m": {"color": [0.9, 0.5, 0.2], "ka": 0.2, "kd": 0.6, "ks": 0.4, "n": 20}},
      "lights": [{"type": "point", "position": )" + point(4, 6, 8) + R"(}, {"type": "directional", "direction": [-1, -2, -1]}],
      "objects": [)" + objects + "]}";
}

TEST(StressScale, TransformsAtTheLoadersScaleLimitsGiveTheImageAtScaleOne) {
  const auto rendered = [](double s, bool stretch_first) {
    const LoadResult r = load_scene_text(transformed_scene(s, stretch_first), "transformed.json");
    EXPECT_TRUE(r.ok()) << "s=" << s << ": " << format(r.errors);
    return r.ok() ? test::render_layers(r.scene) : ImageLayers{};
  };
  for (const auto& [s, stretch_first] : {std::pair{kMaxScale / 2, true}, std::pair{kMinScale / 0.5, false}}) {
    const ImageLayers base = rendered(1, stretch_first);
    ASSERT_FALSE(base.id.empty());
    for (int id = 0; id < 6; ++id)
      EXPECT_NE(std::find(base.id.begin(), base.id.end(), static_cast<float>(id)), base.id.end()) << "object " << id << " not in view";
    const int w = base.width, h = base.height;
    const auto id_at = [&](int i, int j) { return base.id[static_cast<std::size_t>(j) * static_cast<std::size_t>(w) + static_cast<std::size_t>(i)]; };
    const ImageLayers im = rendered(s, stretch_first);
    ASSERT_EQ(im.id.size(), base.id.size()) << "s=" << s;
    EXPECT_TRUE(std::all_of(im.color.begin(), im.color.end(), [](float v) { return std::isfinite(v); })) << "s=" << s;
    long long compared = 0, edges = 0;
    double worst = 0;
    for (int j = 1; j + 1 < h; ++j)
      for (int i = 1; i + 1 < w; ++i) {
        const float id = id_at(i, j);
        if (id != id_at(i - 1, j) || id != id_at(i + 1, j) || id != id_at(i, j - 1) || id != id_at(i, j + 1)) {
          ++edges;
          continue;
        }
        ++compared;
        const std::size_t p = static_cast<std::size_t>(j) * static_cast<std::size_t>(w) + static_cast<std::size_t>(i);
        EXPECT_EQ(im.id[p], id) << "s=" << s << " pixel (" << i << ", " << j << ")";
        for (std::size_t k = 0; k < 3; ++k) {
          const double e = std::abs(std::clamp(im.color[3 * p + k], 0.f, 1.f) - std::clamp(base.color[3 * p + k], 0.f, 1.f)) / kLsb16;
          EXPECT_LE(e, 1.0) << "s=" << s << " pixel (" << i << ", " << j << ") channel " << k;
          worst = std::max(worst, e);
        }
      }
    record("transform at the scale limit " + format_number(s) + ": vs the image at s=1", worst, "LSB16", compared);
    EXPECT_LT(edges, compared / 5) << "too many edge pixels for the comparison to mean anything";
  }
}

// ---- 2. self-intersection (acne) and leaks -----------------------------------------------------

// A flat-shaded UV sphere of 2·k·k triangles (convex: nothing of it can shadow a lit facet).
Mesh uv_sphere_mesh(Vec3 c, double r, int k) {
  Mesh m;
  for (int a = 0; a <= k; ++a)
    for (int b = 0; b < 2 * k; ++b) {
      const double th = M_PI * a / k, ph = M_PI * b / k;
      m.positions.push_back(c + r * Vec3(std::sin(th) * std::cos(ph), std::cos(th), std::sin(th) * std::sin(ph)));
    }
  auto at = [&](int a, int b) { return a * 2 * k + (b % (2 * k)); };
  for (int a = 0; a < k; ++a)
    for (int b = 0; b < 2 * k; ++b) {
      if (a > 0) m.indices.push_back({at(a, b), at(a + 1, b), at(a, b + 1)});
      if (a < k - 1) m.indices.push_back({at(a, b + 1), at(a + 1, b), at(a + 1, b + 1)});
    }
  return m;
}

// A flat grid of 2·k·k coplanar triangles in y = 0 over [-h, h]².
Mesh grid_mesh(double h, int k) {
  Mesh m;
  for (int a = 0; a <= k; ++a)
    for (int b = 0; b <= k; ++b) m.positions.push_back({-h + 2 * h * a / k, 0, -h + 2 * h * b / k});
  auto at = [&](int a, int b) { return a * (k + 1) + b; };
  for (int a = 0; a < k; ++a)
    for (int b = 0; b < k; ++b) {
      m.indices.push_back({at(a, b), at(a, b + 1), at(a + 1, b)});
      m.indices.push_back({at(a + 1, b), at(a, b + 1), at(a + 1, b + 1)});
    }
  return m;
}

enum class Shape { sphere, plane, box, mesh_sphere, mesh_grid, cylinder, cone, disc };
const char* name_of(Shape s) {
  switch (s) {
    case Shape::sphere: return "sphere";
    case Shape::plane: return "plane";
    case Shape::box: return "box";
    case Shape::mesh_sphere: return "dense mesh sphere";
    case Shape::mesh_grid: return "dense mesh grid";
    case Shape::cylinder: return "cylinder";
    case Shape::cone: return "cone";
    case Shape::disc: return "disc";
  }
  return "";
}

// One object alone, lit by a directional light `elevation_deg` above the horizon of its top
// (y) side and a point light as low; nothing can shadow a lit point, so every point with
// L·N > 0 must receive exactly Ip·Kd·O·(L·N): any shortfall is acne.
Scene single_object_scene(Shape shape, double s, double elevation_deg) {
  Scene sc;
  sc.output = {48, 48, 1};
  sc.camera.position = Vec3(0.3, 3, 4) * s;
  sc.camera.look_at = Vec3(0, 0, 0);
  sc.camera.fov = 40;
  sc.ambient = Color(0);
  const int m = test::add_material(sc, Color(1), 0, 1, 0.5, 20);
  switch (shape) {
    case Shape::sphere: test::add_sphere(sc, {0, 0, 0}, 1.2 * s, m); break;
    case Shape::plane: test::add_plane(sc, {0, 0, 0}, {0, 1, 0}, m); break;
    case Shape::box: test::add_box(sc, Vec3(-1, -2, -1) * s, Vec3(1, 0, 1) * s, m); break;
    case Shape::mesh_sphere: test::add_object(sc, uv_sphere_mesh({0, 0, 0}, 1.2 * s, 64), m); break;
    case Shape::mesh_grid: test::add_object(sc, grid_mesh(3 * s, 100), m); break;
    // The round kinds with their top end (or face) up, where the light grazes it.
    case Shape::cylinder: test::add_object(sc, Cylinder{Vec3(0, -2, 0) * s, Vec3(0, 0, 0), 1.2 * s, false}, m); break;
    case Shape::cone: test::add_object(sc, Cone{Vec3(0, -2, 0) * s, 1.2 * s, Vec3(0, 0, 0), 0.5 * s, false}, m); break;
    case Shape::disc: test::add_object(sc, Disc{Vec3(0, 0, 0), Vec3(0, 1, 0), 2 * s, 0.5 * s}, m); break;
  }
  const double e = elevation_deg * M_PI / 180;
  test::add_directional_light(sc, -Vec3(std::cos(e), std::sin(e), 0.2 * std::cos(e)), Color(0.5));
  test::add_point_light(sc, Vec3(-3 * std::cos(e), 3 * std::sin(e) + 1e-3, 1) * s, Color(0.5));
  return sc;
}

TEST(StressSelfIntersection, NoLitPointIsShadowedByItsOwnSurfaceAtAnyScaleOrGrazingAngle) {
  for (const Shape shape : {Shape::sphere, Shape::plane, Shape::box, Shape::mesh_sphere, Shape::mesh_grid, Shape::cylinder,
                            Shape::cone, Shape::disc}) {
    double worst = 0;
    long long lit = 0, acne = 0;
    for (const double s : kScales) {
      for (const double elevation : {45.0, 5.0, 0.5, 0.05, 0.005, 0.0005}) {
        const Scene sc = single_object_scene(shape, s, elevation);
        const RenderPlan plan = compile(sc, sc.output);
        const ImageLayers im = render(plan, {.threads = 1, .layers = true});
        expect_finite(im, name_of(shape));
        const Material& m = sc.materials[0];
        for (int j = 0; j < sc.output.height; ++j)
          for (int i = 0; i < sc.output.width; ++i) {
            const Ray ray = camera_ray(plan.camera, (i + 0.5) / sc.output.width, (j + 0.5) / sc.output.height);
            const Hit hit = closest_hit(plan, ray, plan.epsilon);
            if (!hit.found()) continue;
            const Surface surf = surface_at(plan, ray, hit);
            // The unshadowed diffuse term, from the renderer's own point and normal (so only the
            // shadow decision is under test).
            Real expected = 0;
            for (const LightPlan& l : plan.lights) {
              const V3 L = l.type == LightType::point ? stress::normalize(V3(l.position) - V3(surf.point)) : V3(l.to_light);
              const Real c = stress::dot(V3(surf.normal), L);
              if (c > 0) expected += static_cast<Real>(l.intensity.x) * m.kd * c;
            }
            if (expected <= 0) continue;
            const Terms t = shade(plan, ray, hit, surf);
            ++lit;
            const double err = rel_error(t.diffuse.x, expected);
            if (err > 1e-6) ++acne;
            worst = std::max(worst, err);
            EXPECT_LE(err, 1e-6) << name_of(shape) << " s=" << s << " elevation " << elevation << "° pixel (" << i
                                 << "," << j << "): diffuse " << t.diffuse.x << ", unshadowed "
                                 << static_cast<double>(expected);
          }
      }
    }
    record(std::string("acne: ") + name_of(shape), worst, "relative", lit);
    record(std::string("acne: ") + name_of(shape) + " (darkened pixels)", static_cast<double>(acne), "pixels", lit);
  }
}

// Points within δ·size of the top rim of a closed cylinder and of a closed frustum (on the top
// disc and on the side), and of an open cylinder (on the inner wall), each seen by a camera ray
// aimed at it and lit by a directional light: from outside at a grazing angle e (N·L = sin e),
// the point must receive the unshadowed Kd·(N·L), the edge casting nothing on it; inside the
// open one the light crosses the tube through the axis (L = cos e·(−radial) + sin e·up), so
// the point is lit exactly when that ray passes above the far rim, y + 2r·tan e > h (the closed
// form), and its own wall, which the shadow ray leaves inwards, must not shadow it.
TEST(StressSelfIntersection, NoAcneAtTheRimsOfCylindersAndCones) {
  constexpr double kDeg = M_PI / 180;
  double worst = 0;
  long long checked = 0, wrong = 0, shadowed = 0;
  std::string first;
  for (const double s : kScales)
    for (const double delta : {1e-3, 1e-6, 1e-9, 1e-12})
      for (const double elevation : {30.0, 1.0, 0.01, 0.0001})
        for (const double theta : {0.3, 2.0, 4.4}) {
          const double r = s, h = 2 * s, e = elevation * kDeg;
          const Vec3 radial(std::cos(theta), 0, std::sin(theta)), up(0, 1, 0);
          struct Case {
            const char* what;
            Shape shape;  // sphere: unused; the object is given below
            bool open;
            double top_radius;
            Vec3 point, camera;  // the aimed-at point and the camera ray's origin
            Vec3 L;
            bool lit;
          };
          const double k = (0.5 * r - r) / h;  // the frustum's slope: radius r → r/2 over h
          const Vec3 n_cone = glm::normalize(radial - k * up), g_cone = glm::normalize(up - glm::dot(up, n_cone) * n_cone);
          const Vec3 inner = radial * r + up * (h * (1 - delta));
          const double crossing = inner.y + 2 * r * std::tan(e);
          const std::vector<Case> cases = {
              {"cylinder top disc", Shape::cylinder, false, r, radial * (r * (1 - delta)) + up * h,
               radial * (r * (1 - delta)) + up * (h + 2 * s), std::cos(e) * radial + std::sin(e) * up, true},
              {"cylinder side", Shape::cylinder, false, r, radial * r + up * (h * (1 - delta)),
               radial * (3 * r) + up * (h * (1 - delta)), std::cos(e) * up + std::sin(e) * radial, true},
              {"frustum top disc", Shape::cone, false, 0.5 * r, radial * (0.5 * r * (1 - delta)) + up * h,
               radial * (0.5 * r * (1 - delta)) + up * (h + 2 * s), std::cos(e) * radial + std::sin(e) * up, true},
              {"frustum side", Shape::cone, false, 0.5 * r, radial * (r + k * h * (1 - delta)) + up * (h * (1 - delta)),
               radial * (3 * r) + up * (h * (1 - delta)), std::cos(e) * g_cone + std::sin(e) * n_cone, true},
              {"open cylinder inner wall", Shape::cylinder, true, r, inner, up * (h + s),
               std::cos(e) * -radial + std::sin(e) * up, crossing > h},
          };
          for (const Case& c : cases) {
            if (c.open && std::abs(crossing - h) < 1e-6 * s) continue;  // at the far rim: either answer
            Scene sc;
            sc.ambient = Color(0);
            test::add_material(sc, Color(1), 0, 1, 0, 1);
            if (c.shape == Shape::cylinder) test::add_object(sc, Cylinder{{0, 0, 0}, up * h, r, c.open}, 0);
            else test::add_object(sc, Cone{{0, 0, 0}, r, up * h, c.top_radius, c.open}, 0);
            test::add_directional_light(sc, -glm::normalize(c.L));
            const RenderPlan plan = compile(sc, sc.output);
            const Ray ray{c.camera, glm::normalize(c.point - c.camera)};
            const Hit hit = closest_hit(plan, ray, plan.epsilon);
            ASSERT_TRUE(hit.found()) << c.what;
            const Surface surf = surface_at(plan, ray, hit);
            ASSERT_LT(glm::distance(surf.point, c.point), 1e-9 * s) << c.what << ": the camera ray missed its point";
            const Real n_dot_l = stress::dot(V3(surf.normal), V3(plan.lights[0].to_light));
            const Real expected = c.lit && n_dot_l > 0 ? n_dot_l : 0;
            const Terms t = shade(plan, ray, hit, surf);
            const double err = expected > 0 ? rel_error(t.diffuse.x, expected) : std::abs(t.diffuse.x);
            ++checked;
            shadowed += c.lit ? 0 : 1;
            if (err > 1e-9) {
              ++wrong;
              if (first.empty())
                first = std::string(c.what) + " s=" + fmt(s) + " δ=" + fmt(delta) + " e=" + fmt(elevation) +
                        "°: diffuse " + fmt(t.diffuse.x) + ", closed form " + fmt(static_cast<double>(expected));
            }
            worst = std::max(worst, err);
          }
        }
  record("acne: round kinds' rims", worst, "relative", checked);
  record("acne: round kinds' rims (wrong points)", static_cast<double>(wrong), "points", checked);
  EXPECT_EQ(wrong, 0) << first;
  EXPECT_GT(shadowed, 0) << "no inner-wall point was in the far wall's shadow: the case tests nothing";
}

// One camera ray straight down onto the plane y = 0 at (x, 0, z), from height h above it.
void ray_down(Scene& sc, Vec3 onto, double h) {
  test::one_ray_camera(sc, onto + Vec3(0, h, 0), {0, -1, 0}, {0, 0, 1});
}

TEST(StressLeaks, OccludersAcrossThinGapsSeamsAndContactsCastTheirShadows) {
  // Each case: a plane y = 0, a point seen on it, a light straight above, and an occluder
  // between them that leaves only a gap g (relative to the scene). The point must be dark.
  long long cases = 0;
  for (const double s : kScales) {
    for (const double g : {1e-2, 1e-4, 1e-6, 1e-7}) {
      struct Case {
        const char* what;
        Scene scene;
      };
      std::vector<Case> cases_here;
      auto base = [&] {
        Scene sc;
        sc.ambient = Color(0);
        const int m = test::add_material(sc, Color(1), 0, 1, 0, 1);
        test::add_plane(sc, {0, 0, 0}, {0, 1, 0}, m);
        test::add_point_light(sc, Vec3(0, 10, 0) * s);
        return sc;
      };
      {  // a box hovering g above the plane
        Scene sc = base();
        test::add_box(sc, Vec3(-1, g, -1) * s, Vec3(1, 1, 1) * s, 0);
        ray_down(sc, {0, 0, 0}, g * s / 2);
        cases_here.push_back({"box over a gap", sc});
      }
      {  // two boxes side by side, the shadow ray runs exactly along their shared face x = 0
        Scene sc = base();
        test::add_box(sc, Vec3(-1, g, -1) * s, Vec3(0, 1, 1) * s, 0);
        test::add_box(sc, Vec3(0, g, -1) * s, Vec3(1, 1, 1) * s, 0);
        ray_down(sc, {0, 0, 0}, g * s / 2);
        cases_here.push_back({"seam of two boxes", sc});
      }
      {  // a two-triangle quad, the shadow ray through its diagonal edge
        Scene sc = base();
        test::add_mesh(sc, {Vec3(-1, g, -1) * s, Vec3(1, g, -1) * s, Vec3(1, g, 1) * s, Vec3(-1, g, 1) * s}, {},
                       {{0, 1, 2}, {0, 2, 3}}, 0);
        ray_down(sc, {0, 0, 0}, g * s / 2);
        cases_here.push_back({"diagonal seam of a mesh", sc});
      }
      {  // a sphere whose lowest point is g above the plane
        Scene sc = base();
        test::add_sphere(sc, Vec3(0, 1 + g, 0) * s, s, 0);
        ray_down(sc, {0, 0, 0}, g * s / 2);
        cases_here.push_back({"sphere over a gap", sc});
      }
      {  // a sphere resting on the plane; the point is off the contact by δ = sqrt(g), under the
         // sphere, whose surface is h = 1 − sqrt(1 − δ²) above it (≈ g/2)
        Scene sc = base();
        test::add_sphere(sc, Vec3(0, 1, 0) * s, s, 0);
        const double delta = std::sqrt(g);
        const Real h = 1 - std::sqrt(1 - static_cast<Real>(delta) * delta);
        ray_down(sc, Vec3(delta, 0, 0) * s, static_cast<double>(h) * s / 2);
        cases_here.push_back({"sphere touching the plane", sc});
      }
      {  // a box standing on the plane, a low light beyond it: the shadow ray leaves the plane
         // at δ = g from the box's foot and meets its side at height δ/2
        Scene sc = base();
        sc.lights.clear();
        test::add_directional_light(sc, glm::normalize(Vec3(1, -0.5, 0.1)));  // no zero component: see below
        test::add_box(sc, Vec3(-1, 0, -1) * s, Vec3(0, 1, 1) * s, 0);
        ray_down(sc, Vec3(g, 0, 0) * s, g * s / 8);
        cases_here.push_back({"box standing on the plane", sc});
      }
      for (const Case& c : cases_here) {
        const ImageLayers im = test::render_layers(c.scene);
        expect_finite(im, c.what);
        ++cases;
        EXPECT_EQ(im.diffuse[0], 0.0f) << c.what << ", s=" << s << ", gap " << g << ": light leaks";
        EXPECT_EQ(im.id[0], 0.0f) << c.what << ": the camera ray must see the plane";
        record("leaks: lit points that must be dark", im.diffuse[0] == 0 ? 0.0 : 1.0, "points");
      }
    }
  }
  EXPECT_GT(cases, 0);
}

// A directional light whose direction has a 0 component gives shadow rays with −0.0
// components (to_light = −direction): the BVH's slab test must take the sign bit, not `< 0`
// (a regression test of renderer/bvh.cpp RayBoxTest).
TEST(StressLeaks, DirectionalLightsAlongAnAxisCastShadows) {
  long long leaks = 0, cases = 0;
  std::string first;
  for (const double s : kScales) {
    for (const Vec3 direction : {Vec3(0, -1, 0), Vec3(1, -0.5, 0), Vec3(0, -1, 1)}) {
      Scene sc;
      sc.ambient = Color(0);
      test::add_material(sc, Color(1), 0, 1, 0, 1);
      test::add_plane(sc, {0, 0, 0}, {0, 1, 0}, 0);
      test::add_directional_light(sc, glm::normalize(direction));
      // A big sphere over the point, on the light's side: the point is in its shadow.
      const Vec3 towards_light = -glm::normalize(direction);
      test::add_sphere(sc, (Vec3(0.01, 0, 0) + 3.0 * towards_light) * s, s, 0);
      ray_down(sc, Vec3(0.01, 0, 0) * s, 0.5 * s);
      const ImageLayers im = test::render_layers(sc);
      expect_finite(im, "axis-aligned directional light");
      ++cases;
      if (im.diffuse[0] != 0) {
        ++leaks;
        if (first.empty())
          first = "s=" + fmt(s) + " direction (" + fmt(direction.x) + ", " + fmt(direction.y) + ", " +
                  fmt(direction.z) + "): diffuse " + fmt(im.diffuse[0]) + ", expected 0";
      }
    }
  }
  record("leaks: axis-aligned directional light", static_cast<double>(leaks), "points", cases);
  EXPECT_EQ(leaks, 0) << first;
}

// ---- 3. terminator and grazing angles ---------------------------------------------------------

// A plane y = 0 seen straight down at the origin (V = N = +y), one directional light whose
// direction is given exactly: L·N = c for tiny c of either sign.
TEST(StressTerminator, NearZeroAndNearOneCosinesAreClampedAndSpecularVanishesWithDiffuse) {
  std::mt19937_64 rng(20240601);
  double worst_abs = 0, worst_rel_vr = 0;
  long long n_cases = 0;
  auto run = [&](Vec3 to_light, Vec3 view_from, double n) {
    Scene sc;
    sc.ambient = Color(0);
    test::add_material(sc, Color(1), 0, 0.7, 0.9, n);
    test::add_plane(sc, {0, 0, 0}, {0, 1, 0}, 0);
    test::add_directional_light(sc, -to_light);
    test::one_ray_camera(sc, view_from, -view_from, std::abs(view_from.z) < 0.5 ? Vec3(0, 0, 1) : Vec3(1, 0, 0));
    const RenderPlan plan = compile(sc, sc.output);
    const ImageLayers im = render(plan, {.threads = 1, .layers = true});
    expect_finite(im, "terminator");
    // Closed form with the renderer's own unit vectors (plan.lights[0].to_light, the ray).
    const Ray ray = camera_ray(plan.camera, 0.5, 0.5);
    const Hit hit = closest_hit(plan, ray, plan.epsilon);
    EXPECT_TRUE(hit.found());
    if (!hit.found()) return;
    const Surface surf = surface_at(plan, ray, hit);
    const V3 L(plan.lights[0].to_light), N(surf.normal), V = -V3(ray.direction);
    const Real c = std::min<Real>(stress::dot(N, L), 1);
    const Real diffuse = c > 0 ? 0.7L * c : 0;
    const Real vr = std::clamp<Real>(stress::dot(V, (2 * c) * N - L), 0, 1);
    const Real specular = c > 0 ? 0.9L * std::pow(vr, static_cast<Real>(n)) : 0;
    ++n_cases;
    const double e_d = static_cast<double>(std::abs(im.diffuse[0] - diffuse));
    const double e_s = static_cast<double>(std::abs(im.specular[0] - specular));
    // float storage: 2^-24 relative, plus the double evaluation (a few ULP of 1 in c).
    EXPECT_LE(e_d, 1e-7 * std::max(1.0, static_cast<double>(diffuse)) + 1e-15);
    EXPECT_LE(e_s, 1e-6 * std::max(1e-3, static_cast<double>(specular)) + 1e-15) << "n=" << n;
    worst_abs = std::max({worst_abs, e_d, e_s});
    if (specular > 1e-3) worst_rel_vr = std::max(worst_rel_vr, rel_error(im.specular[0], specular));
    if (im.diffuse[0] == 0) {
      EXPECT_EQ(im.specular[0], 0.0f) << "specular where diffuse vanishes, c=" << static_cast<double>(c);
    }
    EXPECT_TRUE(im.specular[0] <= 0.9f * (1 + 1e-7f)) << "V·R above 1 not clamped";
  };
  // L·N within a few ULP of 0, of both signs; viewers at grazing and mirror positions.
  for (int k = -8; k <= 8; ++k) {
    const double c = k * std::ldexp(1.0, -53);
    for (const double n : {0.0, 1.0, 1e3, 1e6}) {
      run(Vec3(std::sqrt(1 - c * c), c, 0), {0, 1, 0}, n);
      run(Vec3(std::sqrt(1 - c * c), c, 0), {-1, 1e-3, 0}, n);  // near the mirror direction
      run(Vec3(std::sqrt(1 - c * c), c, 0), {1, 1e-3, 0}, n);   // opposite: V·R ≈ −1
    }
  }
  // V·R within a few ULP of 1: the viewer at the mirror image of the light, at random angles.
  std::uniform_real_distribution<double> u(0, 1);
  for (int r = 0; r < 500; ++r) {
    const double th = u(rng) * M_PI / 2, ph = u(rng) * 2 * M_PI;
    const Vec3 L(std::sin(th) * std::cos(ph), std::cos(th), std::sin(th) * std::sin(ph));
    const Vec3 mirror(-L.x, L.y, -L.z);
    for (const double n : {0.0, 1.0, 1e3, 1e6}) run(L, mirror * 3.0, n);
  }
  record("terminator: |error| of the terms", worst_abs, "absolute", n_cases);
  record("terminator: V·R≈1 specular", worst_rel_vr, "relative", n_cases);
}

// ---- 4. exponents, coefficients, intensities ----------------------------------------------------

TEST(StressCoefficients, ExtremeExponentsCoefficientsAndLightsMatchTheClosedForm) {
  // The plane y = 0 seen straight down at P = (0.25, 0, −0.5); a point light at h = 2 above
  // it, 2·10^-3 off the vertical, so V·R = L·N = 1/sqrt(1 + 10^-6) and (V·R)^n spans 1 … e^-0.5.
  double worst = 0;
  long long n_cases = 0;
  const Vec3 P(0.25, 0, -0.5);
  for (const double n : {0.0, 1.0, 1e3, 1e6})
    for (const double ks : {0.0, 0.5, 3.0})
      for (const double kd : {0.0, 0.6, 4.0})
        for (const double ka : {0.0, 0.1, 2.0})
          for (const double ip : {0.0, 1.0, 1e6}) {
            Scene sc;
            sc.ambient = Color(0.5);
            test::add_material(sc, {1, 0.5, 0.25}, ka, kd, ks, n);
            test::add_plane(sc, {0, 0, 0}, {0, 1, 0}, 0);
            test::add_point_light(sc, P + Vec3(2e-3, 2, 0), Color(ip));
            ray_down(sc, P, 1);
            const ImageLayers im = test::render_layers(sc);
            expect_finite(im, "coefficients");
            const Material& m = sc.materials[0];
            const Real c = 2 / std::sqrt(4 + 4e-6L);
            const Real vr = c;  // V = N: V·R = 2c(N·V) − L·V = c
            for (int k = 0; k < 3; ++k) {
              const Real O = m.color[k];
              const Real a = 0.5L * ka * O, d = ip * kd * O * c, sp = ip * ks * std::pow(vr, static_cast<Real>(n));
              const Real total = a + d + sp;
              const double e = rel_error(im.color[static_cast<std::size_t>(k)], total);
              EXPECT_LE(e, 1e-6) << "n=" << n << " ks=" << ks << " kd=" << kd << " ka=" << ka << " Ip=" << ip;
              EXPECT_LE(rel_error(im.specular[static_cast<std::size_t>(k)], sp), 1e-6) << "specular, n=" << n;
              worst = std::max(worst, e);
            }
            ++n_cases;
          }
  record("coefficients: colour", worst, "relative (float output)", n_cases);
}

// ---- 5. lights at and near the surface --------------------------------------------------------

TEST(StressDistance, InverseSquareLightsAtAndNearTheSurfaceUseTheGuard) {
  // Light straight above P at distance d: L·N = 1, f = 1/max(d, min_distance)²; d = 0: the
  // light has no direction and contributes nothing (README "What it computes").
  double worst = 0;
  const Vec3 P(0.5, 0, 0.5);
  for (const double d : {1e-3, 1e-6, 5e-7, 1e-7, 1e-9, 1e-12, 1e-150, 0.0}) {
    Scene sc;
    sc.ambient = Color(0);
    test::add_material(sc, Color(1), 0, 0.5, 0.5, 10);
    test::add_plane(sc, {0, 0, 0}, {0, 1, 0}, 0);
    Light& l = test::add_point_light(sc, P + Vec3(0, d, 0), Color(1));
    l.attenuation = InverseSquare{};  // min_distance: default 1e-6
    ray_down(sc, P, 1);
    const ImageLayers im = test::render_layers(sc);
    expect_finite(im, "inverse square");
    const Real dd = std::max<Real>(d, 1e-6L);
    const Real expected = d == 0 ? 0 : 0.5L / (dd * dd) * 2;  // diffuse + specular (V·R = 1)
    const double e = rel_error(im.color[0], expected);
    EXPECT_LE(e, 1e-6) << "d=" << d << ": " << im.color[0] << " vs " << static_cast<double>(expected);
    worst = std::max(worst, e);
  }
  record("distance: inverse square at 0 ≤ d ≤ 1e-3", worst, "relative", 8);
}

// Below ~1.5e-154 the squares of a distance's components underflow: the light distance must be
// computed without that (a regression test of renderer/shading.cpp), or such a light would seem
// to sit on the surface and contribute nothing where the guard gives 1/min_distance².
TEST(StressDistance, InverseSquareLightsCloserThanTheSquareRootOfTheSmallestDouble) {
  std::string failures;
  for (const double d : {1e-160, 1e-300, 4.9e-324}) {
    Scene sc;
    sc.ambient = Color(0);
    test::add_material(sc, Color(1), 0, 0.5, 0.5, 10);
    test::add_plane(sc, {0, 0, 0}, {0, 1, 0}, 0);
    Light& l = test::add_point_light(sc, Vec3(0.5, d, 0.5), Color(1));
    l.attenuation = InverseSquare{};
    ray_down(sc, {0.5, 0, 0.5}, 1);
    const ImageLayers im = test::render_layers(sc);
    expect_finite(im, "inverse square, subnormal distance");
    const double e = rel_error(im.color[0], 1e12L);  // 1/(1e-6)², L·N = V·R = 1, Kd + Ks = 1
    if (e > 1e-6) failures += " d=" + fmt(d) + ": " + fmt(im.color[0]) + " vs 1e12;";
    record("distance: inverse square at d < 1e-154", e, "relative", 1);
  }
  EXPECT_TRUE(failures.empty()) << failures;
}

TEST(StressDistance, WindowedLightsAtTheRadiusAndJustInsideIt) {
  double worst = 0;
  const Vec3 P(0, 0, 0);
  const double r0 = 2;
  for (const double exponent : {1.0, 2.0, 7.5})
    for (const double d : {r0, std::nextafter(r0, 0.0), r0 * (1 - 1e-12), r0 * (1 - 1e-6), r0 / 2, std::nextafter(r0, 3.0)}) {
      Scene sc;
      sc.ambient = Color(0);
      test::add_material(sc, Color(1), 0, 1, 0, 1);
      test::add_plane(sc, {0, 0, 0}, {0, 1, 0}, 0);
      Light& l = test::add_point_light(sc, P + Vec3(0, d, 0), Color(1));
      l.attenuation = Windowed{.radius = r0, .exponent = exponent};
      ray_down(sc, P, 1);
      const ImageLayers im = test::render_layers(sc);
      expect_finite(im, "windowed");
      const Real expected = d >= r0 ? 0 : 1 - std::pow(static_cast<Real>(d) / r0, static_cast<Real>(exponent));
      // Just inside r0, 1 − (d/r0)^n is a difference of two nearly equal numbers: the double
      // evaluation is exact to ≈ ε_double absolutely, not relatively.
      const double e = static_cast<double>(std::abs(im.color[0] - expected));
      EXPECT_LE(e, 1e-7 * static_cast<double>(expected) + 4e-16) << "d=" << d << " n=" << exponent;
      if (d >= r0) {
        EXPECT_EQ(im.color[0], 0.0f) << "at and beyond r0 the light is exactly 0";
      }
      worst = std::max(worst, e);
    }
  record("distance: windowed at and inside r0", worst, "absolute", 18);
}

// ---- 6. degenerate geometry through the loader -------------------------------------------------

struct Degenerate {
  const char* what;
  const char* objects;         // the "objects" array
  const char* extra;           // more top-level members (camera, lights), or ""
  const char* error_location;  // "" if the scene must load, else the pointer the error names
};

const Degenerate kDegenerate[] = {
    {"zero-area triangle", R"([{"type": "triangle", "material": "m", "vertices": [[0,0,0],[1,1,1],[2,2,2]]}])", "", "#/objects/0"},
    {"mesh with one zero-area face among good ones",
     R"([{"type": "mesh", "material": "m", "positions": [[0,0,0],[1,0,0],[0,1,0],[2,2,0]], "indices": [[0,1,2],[0,0,1],[1,1,1]]}])", "", ""},
    {"mesh whose faces are all zero-area",
     R"([{"type": "mesh", "material": "m", "positions": [[0,0,0],[1,1,1],[2,2,2]], "indices": [[0,1,2]]}])", "", ""},
    {"zero normal in a mesh",
     R"([{"type": "mesh", "material": "m", "positions": [[0,0,0],[1,0,0],[0,1,0]], "normals": [[0,0,1],[0,0,0],[0,0,1]], "indices": [[0,1,2]]}])", "", "#/objects/0/normals/1"},
    {"opposite normals that cancel inside a face",
     R"([{"type": "mesh", "material": "m", "positions": [[-1,-1,0],[1,-1,0],[0,1,0]], "normals": [[0,0,1],[0,0,-1],[0,0,1]], "indices": [[0,1,2]]}])", "", ""},
    {"NaN normal in an OBJ mesh", R"([{"type": "mesh", "material": "m", "file": "nan_normal.obj"}])", "", "#/objects/0/file"},
    {"zero normal in an OBJ mesh (repaired)", R"([{"type": "mesh", "material": "m", "file": "zero_normal.obj"}])", "", ""},
    {"coincident spheres",
     R"([{"type": "sphere", "material": "m", "radius": 1}, {"type": "sphere", "material": "m", "radius": 1}])", "", ""},
    {"nested spheres and boxes",
     R"([{"type": "sphere", "material": "m", "radius": 1}, {"type": "sphere", "material": "m", "radius": 0.5},
         {"type": "box", "material": "m", "min": [-0.2,-0.2,-0.2], "max": [0.2,0.2,0.2]}])", "", ""},
    {"coincident plane and box face",
     R"([{"type": "plane", "material": "m", "normal": [0,1,0]}, {"type": "box", "material": "m", "min": [-1,-1,-1], "max": [1,0,1]}])", "", ""},
    {"camera inside a sphere", R"([{"type": "sphere", "material": "m", "radius": 10}])", "", ""},
    {"camera inside a box", R"([{"type": "box", "material": "m", "min": [-9,-9,-9], "max": [9,9,9]}])", "", ""},
    {"camera on a sphere's surface", R"([{"type": "sphere", "material": "m", "radius": 5}])", "", ""},
    {"up parallel to the view", "[]", R"(, "camera": {"position": [0,5,0], "look_at": [0,0,0], "up": [0,1,0]})", "#/camera"},
    {"zero radius", R"([{"type": "sphere", "material": "m", "radius": 0}])", "", "#/objects/0/radius"},
    {"negative radius", R"([{"type": "sphere", "material": "m", "radius": -1}])", "", "#/objects/0/radius"},
    {"zero-size box", R"([{"type": "box", "material": "m", "min": [0,0,0], "max": [0,1,1]}])", "", "#/objects/0"},
    {"zero scale", R"([{"type": "sphere", "material": "m", "radius": 1, "transform": [{"scale": [1,0,1]}]}])", "", "#/objects/0/transform"},
    {"tiny but valid sphere", R"([{"type": "sphere", "material": "m", "radius": 1e-300}])", "", ""},
    {"huge sphere (its radius squared overflows)", R"([{"type": "sphere", "material": "m", "radius": 1e300}])", "", "#/objects/0/radius"},
    {"scales that overflow together",
     R"([{"type": "sphere", "material": "m", "radius": 1, "transform": [{"scale": [1e200,1,1]}, {"scale": [1e200,1,1]}]}])", "", "#/objects/0/transform"},
    {"translations that overflow together",
     R"([{"type": "box", "material": "m", "min": [0,0,0], "max": [1,1,1], "transform": [{"translate": [1e308,0,0]}, {"translate": [1e308,0,0]}]}])", "", "#/objects/0/transform"},
    {"scales that underflow together",
     R"([{"type": "sphere", "material": "m", "radius": 1, "transform": [{"scale": [1e-200,1e-200,1e-200]}, {"scale": [1e-200,1e-200,1e-200]}]}])", "", "#/objects/0/transform"},
    {"camera coordinates whose difference overflows", "[]", R"(, "camera": {"position": [1e308,0,0], "look_at": [-1e308,0,0]})", "#/camera/look_at"},
    {"mesh with huge coordinates",
     R"([{"type": "mesh", "material": "m", "positions": [[-1e308,0,0],[1e308,0,0],[0,1e308,0]], "indices": [[0,1,2]]}])", "", ""},
};

// Names the case in test listings (ctest shows the parameter).
void PrintTo(const Degenerate& d, std::ostream* os) { *os << d.what; }

class StressDegenerate : public ::testing::TestWithParam<Degenerate> {};

TEST_P(StressDegenerate, GivesADefinedImageOrAnErrorNamingTheObject) {
  const Degenerate& c = GetParam();
  // A folder of this process's own: ctest runs the cases as concurrent processes.
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("phong-stress-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  struct RemoveAtEnd {
    std::filesystem::path dir;
    ~RemoveAtEnd() {
      std::error_code ec;
      std::filesystem::remove_all(dir, ec);
    }
  } remove_at_end{dir};
  std::ofstream(dir / "nan_normal.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn nan nan nan\nf 1//1 2//1 3//1\n";
  std::ofstream(dir / "zero_normal.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 0\nf 1//1 2//1 3//1\n";
  const std::string camera_inside = std::string(c.what).find("camera inside") != std::string::npos ? R"(, "camera": {"position": [0,0.5,0.5], "look_at": [0,0,-1]})"
                                    : std::string(c.what).find("surface") != std::string::npos   ? R"(, "camera": {"position": [0,0,5], "look_at": [0,0,0]})"
                                                                                                 : "";
  const std::string text = std::string(R"({"format": "phong-scene", "version": 1, "output": {"width": 24, "height": 18},
      "materials": {"m": {"color": [1,0.5,0.2], "ka": 0.1, "kd": 0.6, "ks": 0.5, "n": 30}},
      "lights": [{"type": "point", "position": [0.3,0.2,0.1], "intensity": [1,1,1]}, {"type": "point", "position": [4,5,6]}, {"type": "directional", "direction": [0,-1,0]}],
      "objects": )") + c.objects + c.extra + camera_inside + "}";
  const LoadResult r = load_scene_text(text, dir / "degenerate.json");
  const std::string expected = c.error_location;
  if (!expected.empty()) {
    ASSERT_FALSE(r.ok()) << c.what << " must be refused";
    EXPECT_NE(r.errors[0].location.find(expected), std::string::npos)
        << c.what << ": the error must name " << expected << ", got " << format(r.errors);
    return;
  }
  ASSERT_TRUE(r.ok()) << c.what << ": " << format(r.errors);
  const ImageLayers im = test::render_layers(r.scene);
  expect_finite(im, c.what);
  long long bad = 0;
  for (const float v : im.color) bad += std::isfinite(v) ? 0 : 1;
  record("degenerate geometry: non-finite pixels", static_cast<double>(bad), "values", 1);
}

INSTANTIATE_TEST_SUITE_P(Cases, StressDegenerate, ::testing::ValuesIn(kDegenerate),
                         [](const ::testing::TestParamInfo<Degenerate>& p) {
                           std::string n;
                           for (const char ch : std::string(p.param.what)) n += std::isalnum(static_cast<unsigned char>(ch)) ? ch : '_';
                           return n;
                         });

TEST(StressDegenerateMesh, OnlyZeroAreaFacesLoadsAndRendersTheBackground) {
  // The mesh's one face has collinear corners: the loader keeps it (a mesh, unlike a lone
  // triangle, may hold such faces), compile drops it, and every pixel sees the background.
  const LoadResult r = load_scene_text(R"({"format": "phong-scene", "version": 1, "output": {"width": 8, "height": 6},
      "background": [0.25, 0.5, 0.75], "materials": {"m": {"ks": 0.5, "n": 30}},
      "lights": [{"type": "point", "position": [0.3,0.2,4]}],
      "objects": [{"type": "mesh", "material": "m", "positions": [[0,0,0],[1,1,1],[2,2,2]], "indices": [[0,1,2]]}]})",
                                       "zero-area-mesh.json");
  ASSERT_TRUE(r.ok()) << format(r.errors);
  EXPECT_TRUE(compile(r.scene, r.scene.output).of<TrianglePrim>().empty());
  const ImageLayers im = test::render_layers(r.scene);
  ASSERT_EQ(im.id.size(), 48u);
  for (std::size_t p = 0; p < im.id.size(); ++p) {
    EXPECT_EQ(im.id[p], -1.0f) << "pixel " << p;
    EXPECT_EQ(im.color[3 * p + 0], 0.25f) << "pixel " << p;
    EXPECT_EQ(im.color[3 * p + 1], 0.5f) << "pixel " << p;
    EXPECT_EQ(im.color[3 * p + 2], 0.75f) << "pixel " << p;
  }
}

}  // namespace
}  // namespace phong
