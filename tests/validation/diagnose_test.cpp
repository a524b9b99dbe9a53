// diagnose() on images made by deliberately wrong renderers. The wrong renderers are one small
// shader written here, independently of renderer/: the Phong equation of docs/model.md per pixel
// for scenes of spheres and planes (identity transforms, 1 sample), with at most one mistake
// switched on. With no mistake it must equal phong's render to float rounding (checked below,
// which validates the shader itself); with one, the diagnosis must name that mistake first.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/matrix.hpp>
#include <glm/trigonometric.hpp>
#include <gtest/gtest.h>

#include "renderer/render.h"
#include "renderer/render_plan.h"
#include "support/scene_builder.h"
#include "validation/diagnose.h"

namespace phong {
namespace {

using test::add_material;
using test::add_plane;
using test::add_directional_light;
using test::add_point_light;
using test::add_sphere;

// ---- the test shader -----------------------------------------------------------------------

enum class Falloff { scene, none, inverse, inverse_square, window };

struct Mistakes {
  bool encode_twice = false;          // the image is sRGB(linear): encoded once too often
  double blinn_exponent = 0;          // > 0: max(N·H, 0)^blinn_exponent for the specular term
  unsigned no_shadows = 0;            // bit i: light i casts no shadow
  bool acne = false;                  // shadow rays from exactly P, t > 0, not skipping P's object
  bool specular_without_light = false;  // specular also where L·N ≤ 0 (no shadow ray there)
  bool no_face_forward = false;       // the outward normal, never turned to the viewer
  bool pixel_corner = false;          // rays through (i, j) instead of (i + 0.5, j + 0.5)
  bool fov_horizontal = false;        // the fov spans the width instead of the height
  bool right_reversed = false;        // R = up × D, a left-handed frame: the image mirrored
  bool up_negated = false;            // the camera's up vector taken as −up: R and U turned round
  bool specular_tinted = false;       // Ip·Ks·O·max(V·R, 0)^n: the highlight in the object's colour
  bool diffuse_untinted = false;      // Ip·Kd·max(N·L, 0): the object's colour left out
  bool ambient_untinted = false;      // Ia·Ka: the object's colour left out
  bool reflect_reversed = false;      // R = L − 2(N·L)N: the mirror direction turned round
  bool directional_reversed = false;  // a directional light's L = direction, not −direction
  bool normals_by_transform = false;  // a transformed sphere's normal mapped by M, not M⁻ᵀ
  bool shadows_beyond = false;        // shadow rays to a point light not stopped at the light
  bool ambient_per_light = false;     // Ia·Ka·O added once for each light
  int falloff_light = -1;             // this light falls off by `falloff` instead of its model
  Falloff falloff = Falloff::scene;
  double window_radius = 1;           // Falloff::window: max(1 − (d/r)², 0)
  int gain_light = -1;                // this light's terms times `gain`
  double gain = 1;
};

struct TestHit {
  double t = std::numeric_limits<double>::infinity();
  int object = -1;
};

// The nearest hit with t in (t_min, t_max), ignoring object `skip`.
TestHit intersect(const Scene& s, const Vec3& o, const Vec3& d, double t_min, double t_max, int skip) {
  TestHit best;
  best.t = t_max;
  for (std::size_t k = 0; k < s.objects.size(); ++k) {
    if (static_cast<int>(k) == skip) continue;
    double t = std::numeric_limits<double>::infinity();
    const Mat4& M = s.objects[k].transform;
    if (const auto* sp = std::get_if<Sphere>(&s.objects[k].shape); sp != nullptr && M != Mat4(1.0)) {
      // In object space, where the ray's direction is no longer unit: a·t² + 2b·t + c = 0.
      const Mat4 inverse = glm::inverse(M);
      const Vec3 oc = Vec3(inverse * glm::dvec4(o, 1.0)) - sp->center, dd = Vec3(inverse * glm::dvec4(d, 0.0));
      const double a = glm::dot(dd, dd), b = glm::dot(oc, dd), c = glm::dot(oc, oc) - sp->radius * sp->radius;
      const double disc = b * b - a * c;
      if (disc < 0) continue;
      const double q = std::sqrt(disc);
      t = (-b - q) / a > t_min ? (-b - q) / a : (-b + q) / a;
    } else if (sp != nullptr) {
      const Vec3 oc = o - sp->center;
      const double b = glm::dot(oc, d), c = glm::dot(oc, oc) - sp->radius * sp->radius;
      const double disc = b * b - c;
      if (disc < 0) continue;
      const double q = std::sqrt(disc);
      t = -b - q > t_min ? -b - q : -b + q;
    } else if (const auto* pl = std::get_if<Plane>(&s.objects[k].shape)) {
      const double dn = glm::dot(d, pl->normal);
      if (dn == 0) continue;
      t = glm::dot(pl->point - o, pl->normal) / dn;
    } else {
      ADD_FAILURE() << "the test shader knows spheres and planes only";
    }
    if (t > t_min && t < best.t) best = {t, static_cast<int>(k)};
  }
  if (best.object < 0) best.t = std::numeric_limits<double>::infinity();
  return best;
}

double encode(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x <= 0.0031308 ? 12.92 * x : 1.055 * std::pow(x, 1 / 2.4) - 0.055;
}

std::vector<float> test_shader(const Scene& s, const Mistakes& m = {}) {
  const int W = s.output.width, H = s.output.height;
  // The camera: POV-Ray's direction/right/up (scene/camera.h), written out again here.
  const Camera& cam = s.camera;
  const double aspect = static_cast<double>(W) / H;
  const Vec3 forward = glm::normalize(cam.look_at - cam.position);
  const Vec3 given_up = m.up_negated ? -cam.up : cam.up;
  const Vec3 right = glm::normalize(glm::cross(forward, given_up));
  const Vec3 up = glm::cross(right, forward);
  const double half_tan = std::tan(glm::radians(cam.fov) * 0.5);
  const Vec3 D = forward * (0.5 / half_tan * (m.fov_horizontal ? aspect : 1.0));
  const Vec3 R = right * (m.right_reversed ? -aspect : aspect), U = up;
  const double eps = 1e-7;
  std::vector<float> out(static_cast<std::size_t>(W) * H * 3);
  for (int j = 0; j < H; ++j) {
    for (int i = 0; i < W; ++i) {
      const double off = m.pixel_corner ? 0.0 : 0.5;
      const double x0 = (i + off) / W - 0.5, y0 = 0.5 - (j + off) / H;
      const Vec3 dir = glm::normalize(D + x0 * R + y0 * U);
      const TestHit hit = intersect(s, cam.position, dir, eps, std::numeric_limits<double>::infinity(), -1);
      Color c = s.background;
      if (hit.object >= 0) {
        const Object& obj = s.objects[static_cast<std::size_t>(hit.object)];
        const Material& mat = s.materials[static_cast<std::size_t>(obj.material)];
        const Vec3 P = cam.position + hit.t * dir;
        Vec3 outward;
        if (const auto* sp = std::get_if<Sphere>(&obj.shape)) {
          // The object-space normal, mapped to the world by M⁻ᵀ (by M, the mistake).
          const glm::dmat3 linear(obj.transform);
          const Vec3 n = (Vec3(glm::inverse(obj.transform) * glm::dvec4(P, 1.0)) - sp->center) / sp->radius;
          outward = glm::normalize(m.normals_by_transform ? linear * n : glm::transpose(glm::inverse(linear)) * n);
        } else {
          outward = std::get<Plane>(obj.shape).normal;
        }
        Vec3 N = outward;
        if (!m.no_face_forward && glm::dot(N, dir) > 0) N = -N;  // face-forwarding
        const Vec3 V = -dir;
        c = m.ambient_untinted ? s.ambient * mat.ka : s.ambient * mat.ka * mat.color;
        if (m.ambient_per_light) c *= static_cast<double>(s.lights.size());
        for (std::size_t li = 0; li < s.lights.size(); ++li) {
          const Light& light = s.lights[li];
          Vec3 L;
          double d;
          if (light.type == LightType::point) {
            d = glm::length(light.position - P);
            if (d == 0) continue;
            L = (light.position - P) / d;
          } else {
            L = m.directional_reversed ? light.direction : -light.direction;
            d = std::numeric_limits<double>::infinity();
          }
          const double NdotL = std::min(glm::dot(N, L), 1.0);
          const bool active = NdotL > 0;
          if (!active && !m.specular_without_light) continue;  // L·N ≤ 0: nothing
          double f = 1;
          if (light.type == LightType::point) {
            const Falloff model = static_cast<int>(li) == m.falloff_light ? m.falloff : Falloff::scene;
            switch (model) {
              case Falloff::scene: f = attenuation_factor(light.attenuation, d); break;
              case Falloff::none: f = 1; break;
              case Falloff::inverse: f = 1 / d; break;
              case Falloff::inverse_square: f = 1 / (d * d); break;
              case Falloff::window: f = std::max(1 - (d / m.window_radius) * (d / m.window_radius), 0.0); break;
            }
          }
          if (f == 0) continue;
          if (active && light.shadows && !(m.no_shadows & (1u << li))) {
            // A plane, or a sphere left outwards, cannot shadow itself: skip it (docs/model.md).
            int skip = -1;
            if (!m.acne && (std::holds_alternative<Plane>(obj.shape) || glm::dot(outward, L) > 0)) skip = hit.object;
            const double t_min = m.acne ? 0.0 : eps;
            const double t_max = light.type == LightType::point && !m.shadows_beyond
                                     ? d - eps
                                     : std::numeric_limits<double>::infinity();
            if (intersect(s, P, L, t_min, t_max, skip).object >= 0) continue;
          }
          const double g = static_cast<int>(li) == m.gain_light ? m.gain : 1.0;
          const Color Ip = light.intensity * f * g;
          if (active) c += m.diffuse_untinted ? Ip * (mat.kd * NdotL) : Ip * (mat.kd * NdotL) * mat.color;
          if (mat.ks > 0) {
            double cosine, n = mat.n;
            if (m.blinn_exponent > 0) {
              cosine = glm::dot(N, glm::normalize(L + V));
              n = m.blinn_exponent;
            } else {
              cosine = glm::dot(V, m.reflect_reversed ? L - 2.0 * NdotL * N : 2.0 * NdotL * N - L);
            }
            const Color specular = Ip * (mat.ks * std::pow(std::clamp(cosine, 0.0, 1.0), n));
            c += m.specular_tinted ? specular * mat.color : specular;
          }
        }
      }
      for (int ch = 0; ch < 3; ++ch) {
        const double v = m.encode_twice ? encode(c[ch]) : c[ch];
        out[(static_cast<std::size_t>(j) * W + i) * 3 + ch] = static_cast<float>(v);
      }
    }
  }
  return out;
}

// ---- scenes and helpers --------------------------------------------------------------------

// Two spheres on a floor, two shadowing point lights (light 0 windowed).
Scene spheres_on_floor(int w = 160, int h = 120) {
  Scene s;
  s.output = {w, h, 1};
  s.camera.position = {0, 1.8, 6};
  s.camera.look_at = {0, 0.6, 0};
  s.camera.fov = 45;
  s.ambient = Color(1);
  s.background = Color(0.05, 0.05, 0.1);
  const int floor = add_material(s, Color(0.8, 0.8, 0.7), 0.1, 0.7, 0.0, 10);
  const int red = add_material(s, Color(0.9, 0.2, 0.2), 0.1, 0.6, 0.5, 40);
  const int blue = add_material(s, Color(0.2, 0.3, 0.9), 0.1, 0.6, 0.3, 40);
  add_plane(s, {0, 0, 0}, {0, 1, 0}, floor);
  add_sphere(s, {0, 1, 0}, 1, red);
  add_sphere(s, {-1.8, 0.6, 1.0}, 0.6, blue);
  add_point_light(s, {4, 6, 4}, Color(0.8)).attenuation = Windowed{20, 2};
  add_point_light(s, {-5, 4, 3}, Color(0.5));
  return s;
}

// A shiny sphere lit from behind on the left: past its terminator V·R is still positive.
Scene lit_from_behind() {
  Scene s;
  s.output = {160, 120, 1};
  s.camera.position = {0, 0, 6};
  s.camera.look_at = {0, 0, 0};
  s.ambient = Color(1);
  const int shiny = add_material(s, Color(0.3, 0.6, 0.3), 0.1, 0.5, 0.8, 8);
  add_sphere(s, {0, 0, 0}, 1.5, shiny);
  add_point_light(s, {-6, 2, -6}, Color(0.9));
  add_point_light(s, {3, 3, 6}, Color(0.4));
  return s;
}

// The floor's normal points down, away from the camera above it.
Scene floor_facing_down() {
  Scene s = spheres_on_floor();
  std::get<Plane>(s.objects[0].shape).normal = {0, -1, 0};
  return s;
}

ImageLayers phong_render(const Scene& s) {
  RenderSettings settings;
  settings.layers = true;
  settings.threads = 2;
  return render(compile(s, s.output), settings);
}

// Interior: the 3×3 neighbourhood sees one object (or background) in phong's id layer.
std::vector<std::uint8_t> interior_of(const ImageLayers& layers) {
  const int W = layers.width, H = layers.height;
  std::vector<std::uint8_t> mask(static_cast<std::size_t>(W) * H, 0);
  for (int y = 1; y + 1 < H; ++y)
    for (int x = 1; x + 1 < W; ++x) {
      const float id = layers.id[static_cast<std::size_t>(y) * W + x];
      bool same = true;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) same = same && layers.id[static_cast<std::size_t>(y + dy) * W + x + dx] == id;
      mask[static_cast<std::size_t>(y) * W + x] = same ? 1 : 0;
    }
  return mask;
}

ImageUnderTest under_test(const Scene& s, std::vector<float> rgb) {
  const ImageLayers layers = phong_render(s);
  return {s.output.width, s.output.height, std::move(rgb), interior_of(layers), {}};
}

std::string describe(const std::vector<DiagnosisFinding>& f) {
  std::string out;
  for (const auto& x : f) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "  %s light %d [%s] %.3g -> %.3g\n", x.code.c_str(), x.light, x.parameter.c_str(),
                  x.residual_before, x.residual_after);
    out += buf;
  }
  return out.empty() ? "  (none)\n" : out;
}

std::vector<DiagnosisFinding> run(const Scene& s, const Mistakes& m) {
  const auto t0 = std::chrono::steady_clock::now();
  const auto findings = diagnose(s, under_test(s, test_shader(s, m)), 2);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  std::printf("%dx%d, %.0f ms:\n%s", s.output.width, s.output.height, ms, describe(findings).c_str());
  return findings;
}

// The top finding has `code`, and it explains most of the difference.
void expect_top(const std::vector<DiagnosisFinding>& f, const std::string& code) {
  ASSERT_FALSE(f.empty()) << "no finding; expected " << code;
  EXPECT_EQ(f.front().code, code) << describe(f);
  EXPECT_LT(f.front().residual_after, 0.25 * f.front().residual_before);
}

// The image with mistakes `m` is diagnosed as `code` first, and the scene's correct image gives
// no finding (so the code is the mistake's, not the scene's). Returns the findings.
std::vector<DiagnosisFinding> expect_named(const Scene& s, const Mistakes& m, const std::string& code) {
  const auto f = run(s, m);
  expect_top(f, code);
  const auto correct = run(s, Mistakes{});
  EXPECT_TRUE(correct.empty()) << describe(correct);
  return f;
}

// ---- the tests -----------------------------------------------------------------------------

TEST(Diagnose, CorrectImagesGiveNoFinding) {
  for (const Scene& s : {spheres_on_floor(), lit_from_behind(), floor_facing_down()}) {
    const int W = s.output.width, H = s.output.height;
    const ImageLayers phong = phong_render(s);
    const std::vector<float> mine = test_shader(s);
    const auto mask = interior_of(phong);
    // The test shader is phong's model: equal to float rounding on the interior pixels.
    double worst = 0;
    for (std::size_t p = 0; p < mask.size(); ++p)
      if (mask[p])
        for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(double(mine[p * 3 + c]) - phong.color[p * 3 + c]));
    EXPECT_LT(worst, 1e-6) << "the test shader does not match phong";

    const std::vector<float> ref(phong.color.begin(), phong.color.end());
    const auto f_ref = diagnose(s, {W, H, ref, mask, {}}, 2);
    EXPECT_TRUE(f_ref.empty()) << describe(f_ref);
    const auto f_mine = diagnose(s, {W, H, mine, mask, {}}, 2);
    EXPECT_TRUE(f_mine.empty()) << describe(f_mine);
    std::vector<float> q16 = ref, q8 = ref;
    for (float& v : q16) v = static_cast<float>(std::round(std::clamp(v, 0.0f, 1.0f) * 65535.0) / 65535.0);
    for (float& v : q8) {  // through an 8-bit sRGB PNG and back
      const double e = std::round(encode(v) * 255.0) / 255.0;
      v = static_cast<float>(e <= 0.04045 ? e / 12.92 : std::pow((e + 0.055) / 1.055, 2.4));
    }
    const auto f16 = diagnose(s, {W, H, q16, mask, {}}, 2);
    EXPECT_TRUE(f16.empty()) << describe(f16);
    const auto f8 = diagnose(s, {W, H, q8, mask, {}}, 2);
    EXPECT_TRUE(f8.empty()) << describe(f8);
  }
}

TEST(Diagnose, Encoding) {
  Mistakes m;
  m.encode_twice = true;
  expect_top(run(spheres_on_floor(), m), "encoding");
}

// An 8-bit file encoded with the power 1/2.2 instead of the sRGB curve: at most 4 LSB away, and
// named; phong's own 8-bit file beside it is not.
TEST(Diagnose, PowerEncodingForTheSrgbCurve) {
  const Scene s = spheres_on_floor();
  const auto through_8_bits = [](std::vector<float> rgb, bool power) {
    for (float& v : rgb) {  // stored as 8 bits, read back as sRGB (as compare reads a PNG)
      const double x = std::clamp(static_cast<double>(v), 0.0, 1.0);
      const double e = std::round((power ? std::pow(x, 1 / 2.2) : encode(x)) * 255.0) / 255.0;
      v = static_cast<float>(e <= 0.04045 ? e / 12.92 : std::pow((e + 0.055) / 1.055, 2.4));
    }
    return rgb;
  };
  const auto f = diagnose(s, under_test(s, through_8_bits(test_shader(s), true)), 2);
  std::printf("power 1/2.2:\n%s", describe(f).c_str());
  ASSERT_NO_FATAL_FAILURE(expect_top(f, "encoding"));
  EXPECT_EQ(f.front().parameter, "power 1/2.2 for the sRGB curve");
  const auto correct = diagnose(s, under_test(s, through_8_bits(test_shader(s), false)), 2);
  EXPECT_TRUE(correct.empty()) << describe(correct);
}

TEST(Diagnose, BlinnPhongAndItsExponent) {
  Mistakes m;
  m.blinn_exponent = 160;  // 4 × n, the usual Blinn stand-in for Phong's n = 40
  const auto f = run(spheres_on_floor(), m);
  expect_top(f, "blinn_phong");
  EXPECT_NEAR(f.front().value, 160, 8);
}

TEST(Diagnose, MissingShadowsOfOneLight) {
  Mistakes m;
  m.no_shadows = 1u << 1;
  const auto f = run(spheres_on_floor(), m);
  expect_top(f, "missing_shadows");
  EXPECT_EQ(f.front().light, 1);
}

TEST(Diagnose, MissingShadowsOfEveryLight) {
  Mistakes m;
  m.no_shadows = 3;
  const auto f = run(spheres_on_floor(), m);
  expect_top(f, "missing_shadows");
  EXPECT_EQ(f.front().light, -1);
}

TEST(Diagnose, ShadowAcne) {
  Mistakes m;
  m.acne = true;
  const auto f = run(spheres_on_floor(), m);
  expect_top(f, "shadow_acne");
}

TEST(Diagnose, SpecularWithoutLight) {
  const Scene s = lit_from_behind();
  Mistakes m;
  m.specular_without_light = true;
  expect_top(run(s, m), "specular_without_light");
}

TEST(Diagnose, NoFaceForward) {
  const Scene s = floor_facing_down();
  Mistakes m;
  m.no_face_forward = true;
  expect_top(run(s, m), "no_face_forward");
}

TEST(Diagnose, PixelCorners) {
  Mistakes m;
  m.pixel_corner = true;
  const auto f = run(spheres_on_floor(), m);
  expect_top(f, "pixel_offset");
  EXPECT_EQ(f.front().parameter, "rays through (i + 0, j + 0)");
}

TEST(Diagnose, FlippedRows) {
  const Scene s = spheres_on_floor();
  std::vector<float> img = test_shader(s), flipped(img.size());
  const std::size_t row = 160 * 3;
  for (std::size_t y = 0; y < 120; ++y)
    std::copy_n(img.begin() + static_cast<std::ptrdiff_t>((119 - y) * row), row,
                flipped.begin() + static_cast<std::ptrdiff_t>(y * row));
  const auto f = diagnose(s, under_test(s, flipped), 2);
  expect_top(f, "pixel_offset");
  EXPECT_EQ(f.front().parameter, "rows flipped");
}

// A renderer whose R points left mirrors the image, and one given −up turns it half a turn
// (R and U both reversed): each is named, not taken for rows flipped or a pixel offset.
TEST(Diagnose, MirroredAndTurnedImages) {
  const Scene s = spheres_on_floor();
  Mistakes mirror;
  mirror.right_reversed = true;
  auto f = run(s, mirror);
  ASSERT_NO_FATAL_FAILURE(expect_top(f, "mirrored"));
  EXPECT_EQ(f.front().parameter, "columns reversed");
  Mistakes turned;
  turned.up_negated = true;
  f = run(s, turned);
  ASSERT_NO_FATAL_FAILURE(expect_top(f, "mirrored"));
  EXPECT_EQ(f.front().parameter, "rows and columns reversed");
}

// The object's colour where the model has none (the highlight) or left out where it has it.
TEST(Diagnose, ObjectColor) {
  const Scene s = spheres_on_floor();
  Mistakes specular, diffuse, ambient;
  specular.specular_tinted = true;
  diffuse.diffuse_untinted = true;
  ambient.ambient_untinted = true;
  for (const auto& [m, parameter] : {std::pair{specular, "specular × O"}, std::pair{diffuse, "diffuse without O"},
                                     std::pair{ambient, "ambient without O"}}) {
    const auto f = run(s, m);
    ASSERT_NO_FATAL_FAILURE(expect_top(f, "object_color"));
    EXPECT_EQ(f.front().parameter, parameter);
  }
}

// A directional light taken the wrong way round lights the sides of the spheres it should leave
// dark: named for that light, the scene's point light left as it is. (Reversed into the floor,
// where it lights nothing the camera sees, it is as well explained by the light missing, and
// both are listed.)
TEST(Diagnose, DirectionalLightReversed) {
  Scene s = spheres_on_floor();
  s.lights.pop_back();
  add_directional_light(s, glm::normalize(Vec3(1, 0, 0.3)), Color(0.6));
  Mistakes m;
  m.directional_reversed = true;
  const auto f = expect_named(s, m, "light_direction");
  ASSERT_FALSE(f.empty());
  EXPECT_EQ(f.front().light, 1);
}

// A sphere stretched along x (an ellipsoid) whose normals are mapped by M instead of M⁻ᵀ: named.
// The correct image of the same scene gives no finding (the test shader's ellipsoid is phong's).
TEST(Diagnose, NormalsMappedByTheTransform) {
  Scene s = spheres_on_floor();
  s.objects[1].transform = glm::translate(Mat4(1.0), Vec3(0, 1, 0)) * glm::scale(Mat4(1.0), Vec3(1.6, 1, 0.7)) *
                           glm::translate(Mat4(1.0), Vec3(0, -1, 0));
  Mistakes m;
  m.normals_by_transform = true;
  expect_named(s, m, "normal_transform");
}

// The caller's reference render stands for diagnose()'s own: phong's gives the same findings;
// the image itself as the reference leaves nothing to explain.
TEST(Diagnose, UsesTheCallersReference) {
  const Scene s = spheres_on_floor();
  Mistakes m;
  m.right_reversed = true;
  ImageUnderTest image = under_test(s, test_shader(s, m));
  const auto own = diagnose(s, image, 2);
  const ImageLayers phong = phong_render(s);
  image.reference.assign(phong.color.begin(), phong.color.end());
  const auto given = diagnose(s, image, 2);
  ASSERT_NO_FATAL_FAILURE(expect_top(given, "mirrored"));
  ASSERT_EQ(given.size(), own.size());
  EXPECT_EQ(given.front().residual_after, own.front().residual_after);
  image.reference = image.rgb;
  EXPECT_TRUE(diagnose(s, image, 2).empty());
}

// Shadow rays not stopped at the light: a sphere beyond the scene's second light, as seen from the
// floor under the spheres, then shadows what that light lights there. Named; the correct image
// is not.
TEST(Diagnose, ShadowsBeyondTheLight) {
  Scene s = spheres_on_floor();
  const int grey = add_material(s, Color(0.5), 0.1, 0.6, 0.0, 10);
  add_sphere(s, {-7.5, 6, 4.5}, 2, grey);  // beyond light 1 at (−5, 4, 3) seen from the origin, out of view
  Mistakes m;
  m.shadows_beyond = true;
  expect_named(s, m, "shadows_beyond_light");
}

// The ambient term added in the loop over the lights (twice, with two): said so, not only as a
// factor of 2.
TEST(Diagnose, AmbientAddedOncePerLight) {
  Mistakes m;
  m.ambient_per_light = true;
  const auto f = run(spheres_on_floor(), m);
  ASSERT_NO_FATAL_FAILURE(expect_top(f, "term_gain"));
  EXPECT_NEAR(f.front().value, 2, 1e-3);
  EXPECT_NE(f.front().message.find("once for each of the 2 lights"), std::string::npos) << f.front().message;
}

// A specular term whose R is turned round lights almost nothing: it is named as missing, not as
// scaled by a factor of 1e-9.
TEST(Diagnose, AMissingTermIsSaidToBeMissing) {
  Mistakes m;
  m.reflect_reversed = true;
  const auto f = run(spheres_on_floor(), m);
  ASSERT_NO_FATAL_FAILURE(expect_top(f, "term_gain"));
  EXPECT_EQ(f.front().parameter, "the specular term (every light) missing");
  EXPECT_NE(f.front().message.find("is missing"), std::string::npos) << f.front().message;
}

TEST(Diagnose, FovAxis) {
  Mistakes m;
  m.fov_horizontal = true;
  expect_top(run(spheres_on_floor(), m), "fov_axis");
}

TEST(Diagnose, AttenuationModel) {
  // Light 0 is windowed; the wrong renderer ignores the window.
  Mistakes m;
  m.falloff_light = 0;
  m.falloff = Falloff::none;
  const auto f = run(spheres_on_floor(), m);
  expect_top(f, "attenuation_model");
  EXPECT_EQ(f.front().light, 0);
  EXPECT_EQ(f.front().parameter, "none");
  // Light 1 has none; the wrong renderer divides by d.
  Scene s = spheres_on_floor();
  s.lights[1].intensity = Color(4.0);
  s.lights[1].attenuation = NoAttenuation{};
  Mistakes m1;
  m1.falloff_light = 1;
  m1.falloff = Falloff::inverse;
  const auto f1 = run(s, m1);
  expect_top(f1, "attenuation_model");
  EXPECT_EQ(f1.front().light, 1);
  EXPECT_EQ(f1.front().parameter, "1/d");
  // Light 1 has none; the wrong renderer gives it a window of radius 9 (its distance to the
  // floor and spheres is about 5 to 9.5, so the window both dims and cuts off part of the floor).
  Mistakes m2;
  m2.falloff_light = 1;
  m2.falloff = Falloff::window;
  m2.window_radius = 9;
  const auto f2 = run(s, m2);
  expect_top(f2, "attenuation_model");
  EXPECT_EQ(f2.front().light, 1);
  EXPECT_NEAR(f2.front().value, 9, 0.05) << f2.front().parameter;
  EXPECT_LT(f2.front().residual_after, 0.05 * f2.front().residual_before);
}

TEST(Diagnose, TermGain) {
  Mistakes m;
  m.gain_light = 1;
  m.gain = 0.5;
  const auto f = run(spheres_on_floor(), m);
  expect_top(f, "term_gain");
  EXPECT_EQ(f.front().light, 1);
  EXPECT_NEAR(f.front().value, 0.5, 0.01);
}

// Through the rounding of the file formats a renderer writes: the hypotheses are compared
// through the same rounding, so a subtle mistake is still found in an 8-bit image.
TEST(Diagnose, FindingsSurviveIntegerFormats) {
  const Scene s = spheres_on_floor();
  Mistakes m;
  m.blinn_exponent = 160;
  std::vector<float> q8 = test_shader(s, m);
  for (float& v : q8) {  // through an 8-bit sRGB PNG and back
    const double e = std::round(encode(v) * 255.0) / 255.0;
    v = static_cast<float>(e <= 0.04045 ? e / 12.92 : std::pow((e + 0.055) / 1.055, 2.4));
  }
  const auto f8 = diagnose(s, under_test(s, q8), 2);
  std::printf("8-bit sRGB:\n%s", describe(f8).c_str());
  expect_top(f8, "blinn_phong");
  EXPECT_NEAR(f8.front().value, 160, 16);
  Mistakes g;
  g.gain_light = 0;
  g.gain = 1.25;
  std::vector<float> q16 = test_shader(s, g);
  for (float& v : q16) v = static_cast<float>(std::round(std::clamp(v, 0.0f, 1.0f) * 65535.0) / 65535.0);
  const auto f16 = diagnose(s, under_test(s, q16), 2);
  std::printf("16-bit linear:\n%s", describe(f16).c_str());
  expect_top(f16, "term_gain");
  EXPECT_EQ(f16.front().light, 0);
  EXPECT_NEAR(f16.front().value, 1.25, 0.01);
}

TEST(Diagnose, FindsBlinnPhongAt640x480) {
  // The full-size case: the fit holds at 307 200 samples too. Its run time is printed, never
  // asserted (the machines are shared).
  Mistakes m;
  m.blinn_exponent = 160;
  const Scene s = spheres_on_floor(640, 480);
  const ImageUnderTest image = under_test(s, test_shader(s, m));
  const auto t0 = std::chrono::steady_clock::now();
  const auto f = diagnose(s, image, 2);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("640x480 diagnosis: %.2f s\n", seconds);
  expect_top(f, "blinn_phong");
}

// Past max_samples the diagnosis keeps an even spread of 16×16 blocks (here about a tenth of
// the interior): the same mistakes are still named, shadow acne included
// (its test needs a pixel's neighbours), and a correct image still gives nothing.
TEST(Diagnose, ALargeImageIsDiagnosedOnBlocksOfItsPixels) {
  Scene s = spheres_on_floor(320, 240);
  const std::size_t limit = 320 * 240 / 10;
  const auto diagnosed = [&](const Mistakes& m) {
    const auto f = diagnose(s, under_test(s, test_shader(s, m)), 2, {}, limit);
    std::printf("%s", describe(f).c_str());
    return f;
  };
  Mistakes blinn, acne, mirror;
  blinn.blinn_exponent = 160;
  acne.acne = true;
  mirror.right_reversed = true;
  auto f = diagnosed(blinn);
  ASSERT_NO_FATAL_FAILURE(expect_top(f, "blinn_phong"));
  EXPECT_NEAR(f.front().value, 160, 16);
  // Measured on the blocks, not on every pixel (the whole image's RMS differs).
  const auto whole = diagnose(s, under_test(s, test_shader(s, blinn)), 2);
  ASSERT_FALSE(whole.empty());
  EXPECT_NE(f.front().residual_before, whole.front().residual_before);
  EXPECT_NO_FATAL_FAILURE(expect_top(diagnosed(acne), "shadow_acne"));
  EXPECT_NO_FATAL_FAILURE(expect_top(diagnosed(mirror), "mirrored"));
  const ImageLayers phong = phong_render(s);
  const std::vector<float> correct(phong.color.begin(), phong.color.end());
  EXPECT_TRUE(diagnose(s, {s.output.width, s.output.height, correct, interior_of(phong), {}}, 2, {}, limit).empty());
}

}  // namespace
}  // namespace phong
