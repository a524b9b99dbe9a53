// Diagnosis of an image that differs from phong's (diagnose.h). Method:
//
// 1. phong renders the scene (the reference) and this file traces its own per-sample geometry
//    with the renderer's ray queries: hit point, face-forwarded normal, whether face-forwarding
//    turned it, V, and for every light the shadow verdict (traced for every light at every hit,
//    also where L·N ≤ 0, so that variants which light the back of a surface have one).
// 2. From that geometry it recomputes phong's terms per light (ambient, and each light's diffuse
//    and specular) exactly as renderer/shading.cpp does, and any named variant of them (the
//    half vector, no shadows, another falloff, the raw normal, the object's colour added to or
//    left out of a term, …). A variant image is phong's render plus (variant − recomputed):
//    the recomputation's rounding cancels.
// 3. Camera hypotheses (pixel corners, the horizontal fov) are phong's own shading of the
//    variant camera's rays; the rows or columns in reverse order are the reference image
//    flipped, mirrored or both.
// 4. Each hypothesis gives an RMS residual over the interior pixels; it is accepted only when it
//    leaves less than kExplains of the residual before it. Findings are the best hypothesis of
//    each accepted code, best first, keeping only those close to the best one.
#include "validation/diagnose.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <map>
#include <stdexcept>
#include <thread>

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>
#include <glm/trigonometric.hpp>

#include "renderer/render.h"
#include "renderer/render_plan.h"
#include "renderer/shading.h"
#include "renderer/trace.h"
#include "renderer/worker_pool.h"
#include "scene/camera.h"
#include "scene/vector_math.h"
#include "validation/srgb.h"

namespace phong {
namespace {

// Below this RMS difference (linear; ~1.3 LSB of 16-bit) there is nothing to explain: a correct
// image through 16-bit rounding differs by ~0.29 LSB RMS.
constexpr double kSignificant = 2e-5;
// A hypothesis explains the image when it leaves less than this fraction of the residual.
constexpr double kExplains = 0.25;
// A fit's trial evaluations use about this many interior pixels (Diagnoser::fit_stride).
constexpr std::size_t kFitPixels = 40000;
// The side of the blocks of pixels a diagnosis of more than max_samples samples keeps.
constexpr std::size_t kBlock = 16;

using Layer = std::vector<double>;  // 3 values per pixel of the interior list, linear

// Calls body(k) for k in [0, count), or with a stride for k = 0, stride, 2·stride, … below
// count (a fit's share of the pixels), shared out in chunks to the pool's threads.
void parallel_for(WorkerPool& pool, std::size_t count, const std::function<void(std::size_t)>& body,
                  std::size_t stride = 1) {
  constexpr std::size_t kChunk = 256;
  const std::size_t calls = (count + stride - 1) / stride;
  std::atomic<std::size_t> next{0};
  pool.run([&] {
    for (std::size_t start = next.fetch_add(kChunk); start < calls; start = next.fetch_add(kChunk))
      for (std::size_t j = start; j < std::min(calls, start + kChunk); ++j) body(j * stride);
  });
}

// Per-sample geometry of one set of camera rays, for the pixels of a list (the interior):
// sample s of list entry q is q·n² + s.
struct Geometry {
  int n = 1;
  std::size_t pixels = 0;
  std::vector<Vec3> P, N, V;
  std::vector<int> material;              // −1: the ray hit nothing
  std::vector<int> object;                // the scene's object hit (where material ≥ 0)
  std::vector<unsigned char> flipped;     // 1: face-forwarding turned the normal
  // [s·lights + i]: bit 0 set unless an occluder blocks light i (phong's verdict); bit 1 set if,
  // besides, nothing beyond a point light blocks the ray's line either (shadow rays not stopped
  // at the light; traced only where trace_geometry was asked for it, else clear for a shadowing
  // light).
  std::vector<unsigned char> lit;
  static constexpr unsigned char kLit = 1, kLitBeyond = 2;
  std::size_t lights = 0;
  std::size_t samples_per_pixel() const { return static_cast<std::size_t>(n) * static_cast<std::size_t>(n); }
};

// Sample (k, l) of pixel (i, j) at (i + (k + ox)/n, j + (l + oy)/n): ox = oy = 0.5 is phong's.
// beyond_lights: also trace each lit shadow ray on past its point light (Geometry::kLitBeyond),
// a second query per sample and light that only shadows_beyond_lights needs.
Geometry trace_geometry(const RenderPlan& plan, const CameraFrame& camera, double ox, double oy,
                        const std::vector<std::size_t>& pixels, WorkerPool& pool, bool beyond_lights) {
  Geometry g;
  g.n = plan.samples;
  g.pixels = pixels.size();
  g.lights = plan.lights.size();
  const std::size_t count = pixels.size() * g.samples_per_pixel();
  g.P.assign(count, Vec3(0));
  g.N.assign(count, Vec3(0));
  g.V.assign(count, Vec3(0));
  g.material.assign(count, -1);
  g.object.assign(count, -1);
  g.flipped.assign(count, 0);
  g.lit.assign(count * g.lights, 0);
  const int n = g.n;
  const std::size_t W = static_cast<std::size_t>(plan.width);
  const double nw = static_cast<double>(n) * plan.width, nh = static_cast<double>(n) * plan.height;
  parallel_for(pool, pixels.size(), [&](std::size_t q) {
    const double i = static_cast<double>(pixels[q] % W), j = static_cast<double>(pixels[q] / W);
    for (int l = 0; l < n; ++l) {
      for (int k = 0; k < n; ++k) {
        const std::size_t s = q * g.samples_per_pixel() + static_cast<std::size_t>(l * n + k);
        const Ray ray = camera_ray(camera, (n * i + k + ox) / nw, (n * j + l + oy) / nh);
        const Hit hit = closest_hit(plan, ray, plan.epsilon);
        if (!hit.found()) continue;
        const Surface surface = surface_at(plan, ray, hit);
        g.P[s] = surface.point;
        g.N[s] = surface.normal;
        g.V[s] = -ray.direction;
        g.material[s] = surface.material;
        g.object[s] = surface.object;
        g.flipped[s] = glm::dot(surface.normal, surface.outward) < 0 ? 1 : 0;
        for (std::size_t li = 0; li < g.lights; ++li) {
          const LightPlan& light = plan.lights[li];
          unsigned char lit = 0;
          if (light.shadows) {
            Vec3 L;
            double t_max;
            if (light.type == LightType::point) {
              const Vec3 to_light = light.position - surface.point;
              const double d = safe_length(to_light);
              if (d == 0) {
                g.lit[s * g.lights + li] = 0;
                continue;
              }
              L = to_light / d;
              t_max = d - plan.epsilon;
            } else {
              L = light.to_light;
              t_max = std::numeric_limits<double>::infinity();
            }
            const ShadowOrigin origin = shadow_origin(hit, surface, L);
            lit = occluded(plan, {surface.point, L}, plan.epsilon, t_max, origin) ? 0 : Geometry::kLit;
            if (lit && beyond_lights && light.type == LightType::point &&
                !occluded(plan, {surface.point, L}, t_max, std::numeric_limits<double>::infinity(), origin))
              lit |= Geometry::kLitBeyond;
          } else {
            lit = Geometry::kLit | Geometry::kLitBeyond;
          }
          g.lit[s * g.lights + li] = lit;
        }
      }
    }
  });
  return g;
}

enum class Falloff { scene, none, inverse, inverse_square, window };

// One light's terms, phong's (the defaults) or a variant.
struct LightOpts {
  bool diffuse = true, specular = true;
  Falloff falloff = Falloff::scene;
  double window_radius = 1;        // Falloff::window: max(1 − (d/r)², 0)
  bool shadows = true;             // false: S = 1 everywhere
  bool blinn = false;              // max(N·H, 0)^(n·blinn_mult) instead of max(V·R, 0)^n
  double blinn_mult = 1;
  bool spec_without_light = false;  // the specular term also where L·N ≤ 0
  bool shadow_unlit = true;         // … and then shadowed by the verdict there too
  bool shadows_beyond = false;      // occluders beyond a point light shadow it too (Geometry::kLitBeyond)
  bool no_ff = false;               // the normal as the surface gives it, never turned
  bool diffuse_by_color = true;     // false: Ip·Kd·max(N·L, 0), the object's colour left out
  bool specular_by_color = false;   // true: Ip·Ks·O·max(V·R, 0)^n, tinted by the object's colour
  // Per object, if set: the normal taken as normalize(map·N), turned to the viewer (see
  // Diagnoser::normal_transform).
  const std::vector<glm::dmat3>* normal_maps = nullptr;
};

// Light li's contribution at sample s, following renderer/shading.cpp's add_light.
Color light_sample(const RenderPlan& plan, const Geometry& g, std::size_t s, std::size_t li, const LightOpts& o) {
  const int mi = g.material[s];
  if (mi < 0) return Color(0);
  const LightPlan& light = plan.lights[li];
  const Material& m = plan.materials[static_cast<std::size_t>(mi)];
  Vec3 N = o.no_ff && g.flipped[s] ? -g.N[s] : g.N[s];
  const Vec3& P = g.P[s];
  const Vec3& V = g.V[s];
  if (o.normal_maps != nullptr) {
    N = glm::normalize((*o.normal_maps)[static_cast<std::size_t>(g.object[s])] * N);
    if (glm::dot(N, V) < 0) N = -N;
  }
  Vec3 L;
  double d;
  if (light.type == LightType::point) {
    const Vec3 to_light = light.position - P;
    d = safe_length(to_light);
    if (d == 0) return Color(0);
    L = to_light / d;
  } else {
    L = light.to_light;
    d = std::numeric_limits<double>::infinity();
  }
  const double NdotL = std::min(glm::dot(N, L), 1.0);
  const bool active = NdotL > 0;
  if (!active && !o.spec_without_light) return Color(0);
  double f = 1.0;
  bool attenuated = false;
  if (light.type == LightType::point) {
    switch (o.falloff) {
      case Falloff::scene:
        attenuated = attenuates(light.attenuation);
        if (attenuated) f = attenuation_factor(light.attenuation, d);
        break;
      case Falloff::none: break;
      case Falloff::inverse:
        attenuated = true;
        f = 1.0 / std::max(d, 1e-6);
        break;
      case Falloff::inverse_square:
        attenuated = true;
        f = 1.0 / (std::max(d, 1e-6) * std::max(d, 1e-6));
        break;
      case Falloff::window:
        attenuated = true;
        f = Windowed{o.window_radius, 2}.factor(d);
        break;
    }
  }
  if (f == 0) return Color(0);
  const unsigned char verdict = o.shadows_beyond ? Geometry::kLitBeyond : Geometry::kLit;
  if (o.shadows && (active || o.shadow_unlit) && !(g.lit[s * g.lights + li] & verdict)) return Color(0);
  const Color Ip = attenuated ? light.intensity * f : light.intensity;
  Color c(0);
  if (active && o.diffuse) c += o.diffuse_by_color ? Ip * (m.kd * NdotL) * m.color : Ip * (m.kd * NdotL);
  if (o.specular && m.ks > 0) {
    double cosine = 0, exponent = m.n;
    if (o.blinn) {
      if (const auto H = unit(L + V)) cosine = std::clamp(glm::dot(N, *H), 0.0, 1.0);
      exponent = m.n * o.blinn_mult;
    } else {
      const Vec3 R = 2.0 * NdotL * N - L;
      cosine = std::clamp(glm::dot(V, R), 0.0, 1.0);
    }
    const Color specular = Ip * (m.ks * highlight_power(cosine, exponent));
    c += o.specular_by_color ? specular * m.color : specular;
  }
  return c;
}

// Σ over `lights` of their contribution with `o`, averaged per pixel, into `out`: for every
// pixel of the list, or with a stride for every stride-th one (q = 0, stride, 2·stride, …; the
// others are left as they were), as a fit's trial values are.
void light_layer(const RenderPlan& plan, const Geometry& g, const std::vector<std::size_t>& lights, const LightOpts& o,
                 WorkerPool& pool, Layer& out, std::size_t stride = 1) {
  out.resize(g.pixels * 3);
  const std::size_t spp = g.samples_per_pixel();
  const double w = 1.0 / static_cast<double>(spp);
  const auto pixel = [&](std::size_t q) {
    Color sum(0);
    for (std::size_t s = q * spp; s < (q + 1) * spp; ++s)
      for (std::size_t li : lights) sum += light_sample(plan, g, s, li, o);
    for (int c = 0; c < 3; ++c) out[q * 3 + static_cast<std::size_t>(c)] = sum[c] * w;
  };
  parallel_for(pool, g.pixels, pixel, stride);
}
Layer light_layer(const RenderPlan& plan, const Geometry& g, const std::vector<std::size_t>& lights, const LightOpts& o,
                  WorkerPool& pool) {
  Layer out;
  light_layer(plan, g, lights, o, pool, out);
  return out;
}

// The ambient term where a sample hits (Ia·Ka·O, or Ia·Ka without by_color); 0 where it misses.
Layer ambient_layer(const RenderPlan& plan, const Geometry& g, bool by_color = true) {
  Layer out(g.pixels * 3, 0.0);
  const std::size_t spp = g.samples_per_pixel();
  for (std::size_t q = 0; q < g.pixels; ++q) {
    Color sum(0);
    for (std::size_t s = q * spp; s < (q + 1) * spp; ++s) {
      const int mi = g.material[s];
      if (mi < 0) continue;
      const Material& m = plan.materials[static_cast<std::size_t>(mi)];
      sum += by_color ? plan.ambient * m.ka * m.color : plan.ambient * m.ka;
    }
    for (int c = 0; c < 3; ++c) out[q * 3 + static_cast<std::size_t>(c)] = sum[c] / static_cast<double>(spp);
  }
  return out;
}

// Per list entry: 1 where every sample hits, has light li active (L·N > 0, f > 0) and
// unshadowed; 2 where some sample has it active but shadowed; else 0.
std::vector<unsigned char> light_state(const RenderPlan& plan, const Geometry& g, std::size_t li) {
  std::vector<unsigned char> out(g.pixels, 0);
  const std::size_t spp = g.samples_per_pixel();
  LightOpts unshadowed;
  unshadowed.shadows = false;
  for (std::size_t q = 0; q < g.pixels; ++q) {
    bool all = true, shadowed = false;
    for (std::size_t s = q * spp; s < (q + 1) * spp; ++s) {
      if (g.material[s] < 0) {
        all = false;
        continue;
      }
      const Color c = light_sample(plan, g, s, li, unshadowed);
      const bool active = c.x > 0 || c.y > 0 || c.z > 0;
      if (!active) all = false;
      if (active && !(g.lit[s * g.lights + li] & Geometry::kLit)) shadowed = true;
    }
    out[q] = shadowed ? 2 : all ? 1 : 0;
  }
  return out;
}

// The sRGB curve (validation/srgb.h) on values clipped to [0, 1], as an integer file holds them.
double clipped_srgb_encode(double x) { return srgb_encode(std::clamp(x, 0.0, 1.0)); }
double clipped_srgb_decode(double x) { return srgb_decode(std::clamp(x, 0.0, 1.0)); }

// Linear values through 8-bit sRGB and back, decode(round(encode(v)·255)/255) (clipped), by a
// search of the 255 code boundaries instead of two calls to pow a value: every hypothesis's
// residual quantises each of the image's values (1.7 M at 960×600), and the curve's pow was
// most of the diagnosis' time. The boundary of code k is the linear value whose encoding is
// (k − ½)/255, so the two differ only for values within rounding of a boundary.
class Srgb8Grid {
 public:
  Srgb8Grid() {
    for (int k = 0; k < 256; ++k) decoded_[static_cast<std::size_t>(k)] = clipped_srgb_decode(k / 255.0);
    for (int k = 1; k < 256; ++k) boundary_[static_cast<std::size_t>(k - 1)] = clipped_srgb_decode((k - 0.5) / 255.0);
  }
  double quantize(double v) const {
    const auto code = std::upper_bound(boundary_.begin(), boundary_.end(), v) - boundary_.begin();
    return decoded_[static_cast<std::size_t>(code)];
  }

 private:
  std::array<double, 256> decoded_;
  std::array<double, 255> boundary_;
};

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

struct Hypothesis {
  std::string code;
  std::string message;
  int light = -1;
  double after = std::numeric_limits<double>::infinity();
  std::string parameter;
  double value = 0;
};

// The x in [lo, hi] that minimises f: the best of `steps` + 1 equally spaced points, then
// golden-section search within one step of it. Returns {x, f(x)}.
template <class F>
std::pair<double, double> minimise(F&& f, double lo, double hi, int steps) {
  const double step = (hi - lo) / steps;
  double best_x = lo, best_r = std::numeric_limits<double>::infinity();
  for (int k = 0; k <= steps; ++k) {
    const double x = lo + k * step, r = f(x);
    if (r < best_r) best_x = x, best_r = r;
  }
  double a = best_x - step, b = best_x + step;
  const double phi = (std::sqrt(5.0) - 1) / 2;
  double x1 = b - phi * (b - a), x2 = a + phi * (b - a);
  double r1 = f(x1), r2 = f(x2);
  for (int it = 0; it < 14; ++it) {
    if (r1 < r2) {
      b = x2, x2 = x1, r2 = r1;
      x1 = b - phi * (b - a);
      r1 = f(x1);
    } else {
      a = x1, x1 = x2, r1 = r2;
      x2 = a + phi * (b - a);
      r2 = f(x2);
    }
  }
  if (r1 < best_r) best_x = x1, best_r = r1;
  if (r2 < best_r) best_x = x2, best_r = r2;
  return {best_x, best_r};
}

class Diagnoser {
 public:
  Diagnoser(const Scene& scene, const ImageUnderTest& image, int threads, std::function<void(int, int)> step_done,
            std::size_t max_samples)
      : scene_(scene), image_(image), pool_(threads), step_done_(std::move(step_done)), max_samples_(max_samples) {}

  std::vector<DiagnosisFinding> run();

 private:
  // RMS over the interior pixels of image − cand(k), k = 3·q + channel (cand clipped to
  // [0, 1] when the image is); with a stride, over every stride-th pixel of the list alone.
  template <class F>
  double rms_of(F&& cand, std::size_t stride = 1) const {
    double sum = 0;
    std::size_t count = 0;
    for (std::size_t q = 0; q < mask_.size(); q += stride)
      for (std::size_t k = 3 * q; k < 3 * q + 3; ++k, ++count) {
        double v = cand(k);
        if (clip_) v = std::clamp(v, 0.0, 1.0);
        v = quantize(v);
        const double e = img_[k] - v;
        sum += e * e;
      }
    return std::sqrt(sum / static_cast<double>(count));
  }
  // The candidate through the image's own integer format, when it has one: a hypothesis that
  // is right then matches the image to its rounding.
  double quantize(double v) const {
    switch (grid_) {
      case Grid::none: return v;
      case Grid::linear16: return std::round(v * 65535.0) / 65535.0;
      case Grid::linear8: return std::round(v * 255.0) / 255.0;
      case Grid::srgb8: return srgb8_.quantize(v);
    }
    return v;
  }
  double rms(const Layer& cand) const {
    return rms_of([&](std::size_t k) { return cand[k]; });
  }
  // phong's image with `original` replaced by `variant` (over every stride-th pixel: rms_of)
  double rms_shifted(const Layer& variant, const Layer& original, std::size_t stride = 1) const {
    return rms_of([&](std::size_t k) { return ref_[k] + (variant[k] - original[k]); }, stride);
  }
  // The stride of a fit's trial evaluations (blinn_phong, attenuation_model's window): about
  // kFitPixels of the interior pixels, spread over the whole image. The value it finds is then
  // measured on every pixel.
  std::size_t fit_stride() const { return std::max<std::size_t>(1, mask_.size() / kFitPixels); }
  void consider(Hypothesis h) {
    if (!(h.after < best_[h.code].after)) return;
    best_[h.code] = std::move(h);
  }
  std::vector<std::size_t> all_lights() const {
    std::vector<std::size_t> v(plan_.lights.size());
    for (std::size_t i = 0; i < v.size(); ++i) v[i] = i;
    return v;
  }
  std::string light_name(std::size_t i) const {
    const std::string& name = scene_.lights[i].name;
    return "light " + std::to_string(i) + (name.empty() ? "" : " (\"" + name + "\")");
  }

  // Progress (step_done_): the reference render, the geometry and the recomputed terms as one
  // step, then each hypothesis of run()'s list.
  using Step = void (Diagnoser::*)();
  static constexpr int kStepsTotal = 14;

  void encoding();
  void term_gain();
  void object_color();
  void missing_shadows();
  void shadows_beyond_lights();
  void shadow_acne();
  void blinn_phong();
  void specular_without_light();
  void no_face_forward();
  void attenuation_model();
  void light_direction();
  void normal_transform();
  void camera_hypotheses();

  const Scene& scene_;
  const ImageUnderTest& image_;
  WorkerPool pool_;
  std::function<void(int done, int total)> step_done_;  // diagnose()'s progress, may be empty
  std::size_t max_samples_;                             // diagnose()'s
  Output output_;  // the scene's output at the image's size
  RenderPlan plan_;
  std::vector<std::size_t> mask_;    // the interior pixels (max_samples_); every Layer is over this list
  Layer img_, ref_;
  std::vector<float> ref_full_;      // phong's whole image
  bool clip_ = false;
  enum class Grid { none, linear16, linear8, srgb8 } grid_ = Grid::none;  // the image's integer format
  Srgb8Grid srgb8_;
  double before_ = 0;
  Geometry g_;
  std::vector<Layer> light_;         // per light, recomputed
  std::vector<Layer> diffuse_;       // per light, diffuse only
  Layer lights_;                     // every light's terms, recomputed
  Layer ambient_;                    // the ambient term, recomputed
  std::map<std::string, Hypothesis> best_;
};

void Diagnoser::encoding() {
  // The sRGB curve once too often or once too few, and the power 1/2.2 for it (a common
  // stand-in, up to 4 LSB of 8-bit away from it, in the darks), stored in a file read as sRGB
  // (the image as compare decodes it) or in a linear one.
  Layer enc(ref_.size()), dec(ref_.size()), power(ref_.size()), power_as_srgb(ref_.size());
  for (std::size_t k = 0; k < ref_.size(); ++k) {
    enc[k] = clipped_srgb_encode(ref_[k]);
    dec[k] = clipped_srgb_decode(ref_[k]);
    power[k] = std::pow(std::clamp(ref_[k], 0.0, 1.0), 1.0 / 2.2);
    power_as_srgb[k] = clipped_srgb_decode(power[k]);
  }
  consider({"encoding",
            "the image is phong's with the sRGB curve applied once more: it was sRGB-encoded twice, or sRGB values "
            "were read as linear; encode exactly once, only when writing an 8-bit sRGB file, and decode when reading one",
            -1, rms(enc), "sRGB encoded once too often", 0});
  consider({"encoding",
            "the image is phong's with the inverse sRGB curve applied: linear values were stored or read as sRGB and "
            "decoded; write linear data to linear formats and encode before writing an sRGB file",
            -1, rms(dec), "sRGB decoded once too often", 0});
  consider({"encoding",
            "the image was encoded with the power 1/2.2 instead of the sRGB curve (linear up to 0.0031308, then "
            "1.055·v^(1/2.4) − 0.055): they differ by up to 4 LSB of 8-bit, most in the darks; use the sRGB curve",
            -1, rms(power_as_srgb), "power 1/2.2 for the sRGB curve", 0});
  consider({"encoding",
            "the image is phong's with the power 1/2.2 applied: a gamma encoding was stored in a linear format; "
            "write linear values to linear formats",
            -1, rms(power), "power 1/2.2 applied", 0});
}

void Diagnoser::term_gain() {
  struct Candidate {
    Layer term;
    std::string what;
    int light;
    bool is_ambient = false;
  };
  std::vector<Candidate> cands;
  const std::size_t nl = plan_.lights.size();
  for (std::size_t i = 0; i < nl; ++i) cands.push_back({light_[i], light_name(i), static_cast<int>(i)});
  cands.push_back({ambient_, "the ambient term", -1, true});
  Layer alld(ref_.size(), 0.0), alls(ref_.size(), 0.0);
  for (std::size_t i = 0; i < nl; ++i)
    for (std::size_t k = 0; k < alld.size(); ++k) {
      alld[k] += diffuse_[i][k];
      alls[k] += light_[i][k] - diffuse_[i][k];
    }
  if (nl > 1) cands.push_back({lights_, "every light", -1});
  cands.push_back({alld, "the diffuse term (every light)", -1});
  cands.push_back({alls, "the specular term (every light)", -1});
  if (nl > 1) {
    for (std::size_t i = 0; i < nl; ++i) {
      cands.push_back({diffuse_[i], "the diffuse term of " + light_name(i), static_cast<int>(i)});
      Layer spec(ref_.size());
      for (std::size_t k = 0; k < spec.size(); ++k) spec[k] = light_[i][k] - diffuse_[i][k];
      cands.push_back({spec, "the specular term of " + light_name(i), static_cast<int>(i)});
    }
  }
  Hypothesis best;
  for (const Candidate& c : cands) {
    // The least-squares factor k of image − phong ≈ (k − 1)·term.
    double rt = 0, tt = 0;
    for (std::size_t k = 0; k < img_.size(); ++k) {
      rt += (img_[k] - ref_[k]) * c.term[k];
      tt += c.term[k] * c.term[k];
    }
    if (!(tt > 0)) continue;
    const double gain = 1.0 + rt / tt;
    const double after = rms_of([&](std::size_t k) { return ref_[k] + (gain - 1.0) * c.term[k]; });
    // An earlier (simpler) candidate wins ties: a light before its terms.
    if (after < best.after * 0.99) {
      // A factor within 1 % of 0 is a term left out, not a coefficient (a specular term whose
      // R points away from the mirror direction fits as "× −4.5e-09").
      const bool missing = std::abs(gain) < 0.01;
      // The ambient term as many times as there are lights: added inside the loop over lights.
      const bool per_light = c.is_ambient && nl > 1 && std::abs(gain - static_cast<double>(nl)) < 0.01 * static_cast<double>(nl);
      const std::string message =
          per_light ? c.what + " is added once for each of the " + std::to_string(nl) + " lights (it fits as " +
                          fmt("%.4g", gain) +
                          " times phong's): Ia·Ka·O is added once per point, outside the loop over the lights"
          : missing ? c.what + " is missing from the image (it fits as " + fmt("%.2g", gain) +
                          " times phong's): check that the renderer adds it, and for a specular term that "
                          "R = 2(N·L)N − L points along the mirror direction"
                    : c.what + " is scaled by " + fmt("%.4g", gain) +
                          " relative to phong: check that term's coefficient, the light's intensity and any extra "
                          "factor (π, 2, a normalisation) applied to it";
      best = {"term_gain", message, c.light, after, c.what + (missing ? " missing" : " × " + fmt("%.4g", gain)), gain};
    }
  }
  if (best.after < std::numeric_limits<double>::infinity()) consider(best);
}

void Diagnoser::object_color() {
  // Each term with the object's colour O where the model has none, or without it where the
  // model has it: the specular term tinted, the diffuse or the ambient term untinted.
  const auto lights = all_lights();
  if (!lights.empty()) {
    LightOpts tinted;
    tinted.specular_by_color = true;
    consider({"object_color",
              "the specular term is tinted by the object's colour: in the Phong model it is "
              "Ip·Ks·max(V·R, 0)^n, the light's colour alone (a white light's highlight is white on any object)",
              -1, rms_shifted(light_layer(plan_, g_, lights, tinted, pool_), lights_), "specular × O", 0});
    LightOpts untinted;
    untinted.diffuse_by_color = false;
    consider({"object_color",
              "the diffuse term lacks the object's colour: it is Ip·Kd·O·max(N·L, 0), O the material's colour",
              -1, rms_shifted(light_layer(plan_, g_, lights, untinted, pool_), lights_), "diffuse without O",
              0});
  }
  consider({"object_color", "the ambient term lacks the object's colour: it is Ia·Ka·O, O the material's colour", -1,
            rms_shifted(ambient_layer(plan_, g_, false), ambient_), "ambient without O",
            0});
}

void Diagnoser::missing_shadows() {
  std::vector<std::size_t> shadowing;
  std::vector<Layer> unshadow(plan_.lights.size());
  LightOpts o;
  o.shadows = false;
  for (std::size_t i = 0; i < plan_.lights.size(); ++i) {
    if (!plan_.lights[i].shadows) continue;
    Layer u = light_layer(plan_, g_, {i}, o, pool_);
    double diff = 0;
    for (std::size_t k = 0; k < u.size(); ++k) {
      u[k] -= light_[i][k];
      diff += std::abs(u[k]);
    }
    if (diff > 0) {
      shadowing.push_back(i);
      unshadow[i] = std::move(u);
    }
  }
  if (shadowing.empty()) return;
  std::vector<std::vector<std::size_t>> subsets;
  if (shadowing.size() <= 4) {
    for (unsigned bits = 1; bits < (1u << shadowing.size()); ++bits) {
      std::vector<std::size_t> sub;
      for (std::size_t b = 0; b < shadowing.size(); ++b)
        if (bits & (1u << b)) sub.push_back(shadowing[b]);
      subsets.push_back(sub);
    }
  } else {
    for (std::size_t i : shadowing) subsets.push_back({i});
    subsets.push_back(shadowing);
  }
  for (const auto& sub : subsets) {
    const double after = rms_of([&](std::size_t k) {
      double v = ref_[k];
      for (std::size_t i : sub) v += unshadow[i][k];
      return v;
    });
    std::string which;
    for (std::size_t i : sub) which += (which.empty() ? "" : ", ") + light_name(i);
    const bool every = sub.size() == shadowing.size() && sub.size() > 1;
    consider({"missing_shadows",
              std::string("the image has no shadows from ") + (every ? "any light (" + which + ")" : which) +
                  ": check that a shadow ray is traced toward every light (L·N > 0) and that an occluder between the "
                  "point and the light zeroes its diffuse and specular terms",
              sub.size() == 1 ? static_cast<int>(sub[0]) : -1, after, "no shadows from " + which, 0});
  }
}

void Diagnoser::shadows_beyond_lights() {
  // Tried where some sample has an occluder beyond a point light (and none before it).
  bool any = false;
  for (unsigned char v : g_.lit) any = any || ((v & Geometry::kLit) && !(v & Geometry::kLitBeyond));
  if (!any) return;
  LightOpts o;
  o.shadows_beyond = true;
  consider({"shadows_beyond_light",
            "objects beyond a point light shadow it: the shadow ray toward a light at distance d must count "
            "occluders at t < d only (t_max = d, less the self-intersection tolerance), not along the whole line",
            -1, rms_shifted(light_layer(plan_, g_, all_lights(), o, pool_), lights_), "occluders beyond the light",
            0});
}

void Diagnoser::shadow_acne() {
  const std::size_t nl = plan_.lights.size();
  std::vector<std::size_t> shadowing;
  for (std::size_t i = 0; i < nl && shadowing.size() < 6; ++i)
    if (plan_.lights[i].shadows) shadowing.push_back(i);
  if (shadowing.empty()) return;
  const std::size_t W = static_cast<std::size_t>(image_.width), H = static_cast<std::size_t>(image_.height);
  // Interior list entry of each pixel, or −1: an edge pixel, or one a large image's list left
  // out (max_samples_), whose state is not known and is taken as not in shadow, as the image's
  // border is.
  std::vector<std::ptrdiff_t> entry(W * H, -1);
  for (std::size_t q = 0; q < mask_.size(); ++q) entry[mask_[q]] = static_cast<std::ptrdiff_t>(q);
  // Eligible: the pixel fully lit by the light in phong, and none of its 4 neighbours in phong's
  // shadow of it (away from shadow edges, where renderers may legitimately differ).
  std::vector<std::vector<unsigned char>> eligible;
  for (std::size_t i : shadowing) {
    const auto state = light_state(plan_, g_, i);
    std::vector<unsigned char> e(mask_.size(), 0);
    const auto shadowed_at = [&](std::size_t x, std::size_t y) {
      const std::ptrdiff_t k = entry[y * W + x];
      return k >= 0 && state[static_cast<std::size_t>(k)] == 2;
    };
    for (std::size_t q = 0; q < mask_.size(); ++q) {
      const std::size_t x = mask_[q] % W, y = mask_[q] / W;
      if (state[q] != 1 || x == 0 || y == 0 || x + 1 == W || y + 1 == H) continue;
      e[q] = !shadowed_at(x - 1, y) && !shadowed_at(x + 1, y) && !shadowed_at(x, y - 1) && !shadowed_at(x, y + 1);
    }
    eligible.push_back(std::move(e));
  }
  std::vector<std::size_t> flagged(shadowing.size(), 0), eligible_count(shadowing.size(), 0);
  Layer cand = ref_;
  for (std::size_t q = 0; q < mask_.size(); ++q) {
    const auto err = [&](unsigned drop) {
      double e = 0;
      for (std::size_t c = 0; c < 3; ++c) {
        double v = ref_[q * 3 + c];
        for (std::size_t b = 0; b < shadowing.size(); ++b)
          if (drop & (1u << b)) v -= light_[shadowing[b]][q * 3 + c];
        if (clip_) v = std::clamp(v, 0.0, 1.0);
        e = std::max(e, std::abs(img_[q * 3 + c] - v));
      }
      return e;
    };
    // The lights that may be dropped: any that lights the pixel, as long as one of those dropped
    // is eligible there.
    unsigned can = 0, elig = 0;
    double size = 0;
    for (std::size_t b = 0; b < shadowing.size(); ++b) {
      double c_max = 0;
      for (std::size_t c = 0; c < 3; ++c) c_max = std::max(c_max, light_[shadowing[b]][q * 3 + c]);
      if (eligible[b][q]) {
        elig |= 1u << b;
        ++eligible_count[b];
        size = std::max(size, c_max);
      }
      if (c_max > 0) can |= 1u << b;
    }
    if (elig == 0) continue;
    const double with = err(0);
    unsigned best = 0;
    double best_err = with;
    for (unsigned drop = can; drop > 0; drop = (drop - 1) & can) {
      if ((drop & elig) == 0) continue;
      const double e = err(drop);
      if (e < best_err) {
        best_err = e;
        best = drop;
      }
    }
    // The pixel looks exactly like phong's with those lights shadowed.
    if (best == 0 || !(best_err < 0.5 * with) || !(best_err < std::max(2e-3, 0.05 * size))) continue;
    for (std::size_t b = 0; b < shadowing.size(); ++b)
      if (best & (1u << b)) {
        ++flagged[b];
        for (std::size_t c = 0; c < 3; ++c) cand[q * 3 + c] -= light_[shadowing[b]][q * 3 + c];
      }
  }
  std::size_t top = 0;
  for (std::size_t b = 1; b < shadowing.size(); ++b)
    if (flagged[b] > flagged[top]) top = b;
  const std::size_t total = flagged[top];
  // Speckles: enough of them, and not the whole lit surface (that is a missing light).
  if (total < 10 || static_cast<double>(total) > 0.97 * static_cast<double>(eligible_count[top])) return;
  std::string which;
  int light = -1, lights = 0;
  for (std::size_t b = 0; b < shadowing.size(); ++b)
    if (flagged[b] * 10 >= total) {
      which += (which.empty() ? "" : ", ") + light_name(shadowing[b]);
      light = static_cast<int>(shadowing[b]);
      ++lights;
    }
  const double fraction = static_cast<double>(total) / static_cast<double>(std::max<std::size_t>(eligible_count[top], 1));
  consider({"shadow_acne",
            "lit surfaces are speckled with shadow from " + which + " (" + fmt("%.0f", 100 * fraction) +
                " % of the pixels it lights fully): the shadow ray hits the surface it leaves; skip that primitive (a "
                "plane, or a convex one left outwards) or start the ray at a distance relative to the scene's size",
            lights == 1 ? light : -1, rms(cand), "acne on " + fmt("%.0f", 100 * fraction) + " % of lit pixels", fraction});
}

void Diagnoser::blinn_phong() {
  bool any = false;
  double n_main = 0;
  for (const Material& m : plan_.materials)
    if (m.ks > 0 && m.n > 0) {
      if (!any) n_main = m.n;
      any = true;
    }
  if (!any) return;
  const auto lights = all_lights();
  LightOpts spec;
  spec.diffuse = false;
  const Layer phong_spec = light_layer(plan_, g_, lights, spec, pool_);
  Layer buffer;
  const auto eval = [&](double log2_mult, std::size_t stride) {
    LightOpts b = spec;
    b.blinn = true;
    b.blinn_mult = std::exp2(log2_mult);
    light_layer(plan_, g_, lights, b, pool_, buffer, stride);
    return rms_shifted(buffer, phong_spec, stride);
  };
  // log2 of the multiplier on a grid from 1/4 to 32 in half steps, then golden-section refinement.
  const double best_x = minimise([&](double x) { return eval(x, fit_stride()); }, -2, 5, 14).first;
  const double best_r = eval(best_x, 1);
  const double mult = std::exp2(best_x);
  const double exponent = n_main * mult;
  consider({"blinn_phong",
            "the highlights are Blinn–Phong's, max(N·H, 0)^" + fmt("%.3g", exponent) +
                " with H = normalize(L + V), not Phong's max(V·R, 0)^n with R = 2(L·N)N − L: compute the mirrored "
                "light vector R and use the material's exponent n",
            -1, best_r, "exponent " + fmt("%.3g", exponent) + " (" + fmt("%.3g", mult) + " × n)", exponent});
}

void Diagnoser::specular_without_light() {
  const auto lights = all_lights();
  LightOpts spec;
  spec.diffuse = false;
  const Layer phong_spec = light_layer(plan_, g_, lights, spec, pool_);
  for (const bool shadowed : {true, false}) {
    LightOpts o = spec;
    o.spec_without_light = true;
    o.shadow_unlit = shadowed;
    const Layer v = light_layer(plan_, g_, lights, o, pool_);
    consider({"specular_without_light",
              "highlights appear where the light is behind the surface (L·N ≤ 0): a light with L·N ≤ 0 must add no "
              "specular term (and no diffuse term, no shadow ray)",
              -1, rms_shifted(v, phong_spec), shadowed ? "shadow ray traced there" : "no shadow ray there", 0});
  }
}

void Diagnoser::no_face_forward() {
  bool any = false;
  for (unsigned char f : g_.flipped) any = any || f;
  if (!any) return;
  LightOpts o;
  o.no_ff = true;
  consider({"no_face_forward",
            "surfaces whose normal points away from the camera are shaded with that normal: turn N toward the viewer "
            "(N := −N where N·D > 0) before any lighting, for every primitive and interpolated normal",
            -1, rms_shifted(light_layer(plan_, g_, all_lights(), o, pool_), lights_), "", 0});
}

void Diagnoser::attenuation_model() {
  struct Model {
    Falloff f;
    const char* name;
  };
  const Model models[] = {{Falloff::none, "none"}, {Falloff::inverse, "1/d"}, {Falloff::inverse_square, "1/d²"}};
  for (std::size_t i = 0; i < plan_.lights.size(); ++i) {
    const LightPlan& light = plan_.lights[i];
    if (light.type != LightType::point) continue;
    const char* scene_model = kind_name(light.attenuation);
    for (const Model& m : models) {
      if (m.f == Falloff::none && !attenuates(light.attenuation)) continue;
      if (m.f == Falloff::inverse_square && std::holds_alternative<InverseSquare>(light.attenuation)) continue;
      LightOpts o;
      o.falloff = m.f;
      consider({"attenuation_model",
                light_name(i) + " falls off as " + m.name + " instead of by its " + scene_model +
                    " model: check which attenuation model the renderer applies to that light and its parameters",
                static_cast<int>(i), rms_shifted(light_layer(plan_, g_, {i}, o, pool_), light_[i]), m.name, 0});
    }
    // A window the scene does not have, max(1 − (d/r)², 0): r fitted on a log grid from the
    // nearest surface point's distance to four times the farthest's.
    if (std::holds_alternative<Windowed>(light.attenuation)) continue;
    double d_lo = std::numeric_limits<double>::infinity(), d_hi = 0;
    for (std::size_t k = 0; k < g_.P.size(); ++k) {
      if (g_.material[k] < 0) continue;
      const double d = safe_length(light.position - g_.P[k]);
      if (d > 0) d_lo = std::min(d_lo, d), d_hi = std::max(d_hi, d);
    }
    if (!(d_hi > 0)) continue;
    LightOpts o;
    o.falloff = Falloff::window;
    Layer buffer;
    const auto eval = [&](double log_r, std::size_t stride) {
      o.window_radius = std::exp(log_r);
      light_layer(plan_, g_, {i}, o, pool_, buffer, stride);
      return rms_shifted(buffer, light_[i], stride);
    };
    const double log_r =
        minimise([&](double x) { return eval(x, fit_stride()); }, std::log(d_lo), std::log(4 * d_hi), 16).first;
    const double residual = eval(log_r, 1);
    const double r = std::exp(log_r);
    consider({"attenuation_model",
              light_name(i) + " falls off as a window max(1 − (d/r)², 0) with r ≈ " + fmt("%.4g", r) + " instead of by its " +
                  scene_model + " model: check which attenuation model the renderer applies to that light",
              static_cast<int>(i), residual, "window radius " + fmt("%.4g", r), r});
  }
}

void Diagnoser::light_direction() {
  // A directional light taken the wrong way round (L = direction, where phong's L is
  // −direction): the scene with that light reversed, compiled and traced again, since its shadow
  // rays then go the other way too.
  for (std::size_t i = 0; i < scene_.lights.size(); ++i) {
    if (scene_.lights[i].type != LightType::directional) continue;
    Scene reversed = scene_;
    reversed.lights[i].direction = -reversed.lights[i].direction;
    const RenderPlan plan = compile(reversed, output_);
    const Geometry g = trace_geometry(plan, plan.camera, 0.5, 0.5, mask_, pool_, false);
    consider({"light_direction",
              light_name(i) + " shines the wrong way: a directional light's direction is the way its light "
                              "travels, from the light into the scene, so L = −direction at every point",
              static_cast<int>(i), rms_shifted(light_layer(plan, g, {i}, LightOpts{}, pool_), light_[i]),
              "direction reversed", 0});
  }
}

void Diagnoser::normal_transform() {
  // Normals mapped by the object's transform M instead of its inverse transpose. The object-space
  // normal n is proportional to Mᵀ·N (N = M⁻ᵀ·n normalised, phong's), so the wrong normal is
  // M·n ∝ M·Mᵀ·N: phong's normal through M·Mᵀ, which is a multiple of the identity unless M
  // scales unevenly or shears, where the two readings differ.
  std::vector<glm::dmat3> maps;
  bool uneven = false;
  for (const Object& object : scene_.objects) {
    const glm::dmat3 m(object.transform);
    const glm::dmat3 map = m * glm::transpose(m);
    const double scale = (map[0][0] + map[1][1] + map[2][2]) / 3;
    for (int c = 0; c < 3; ++c)
      for (int r = 0; r < 3; ++r)
        uneven = uneven || std::abs(map[c][r] - (c == r ? scale : 0.0)) > 1e-9 * scale;
    maps.push_back(map);
  }
  if (!uneven) return;
  LightOpts o;
  o.normal_maps = &maps;
  consider({"normal_transform",
            "normals were mapped by the object's transform M instead of its inverse transpose: an uneven scale or a "
            "shear then tilts them; N = normalize(M⁻ᵀ·n), n the object-space normal",
            -1, rms_shifted(light_layer(plan_, g_, all_lights(), o, pool_), lights_), "normals by M", 0});
}

void Diagnoser::camera_hypotheses() {
  // phong's own shading of the variant camera rays, summed over the samples as render() does.
  const std::size_t W = static_cast<std::size_t>(image_.width);
  Layer buffer(mask_.size() * 3);
  const auto rms_with = [&](const CameraFrame& frame, double ox, double oy, std::size_t stride) {
    const int n = plan_.samples;
    const double nw = static_cast<double>(n) * plan_.width, nh = static_cast<double>(n) * plan_.height;
    const auto pixel = [&](std::size_t q) {
      const double i = static_cast<double>(mask_[q] % W), j = static_cast<double>(mask_[q] / W);
      Color sum(0);
      for (int l = 0; l < n; ++l)
        for (int k = 0; k < n; ++k) {
          const Ray ray = camera_ray(frame, (n * i + k + ox) / nw, (n * j + l + oy) / nh);
          const Hit hit = closest_hit(plan_, ray, plan_.epsilon);
          if (!hit.found()) {
            sum += plan_.background;
            continue;
          }
          const Terms t = shade(plan_, ray, hit, surface_at(plan_, ray, hit));
          sum += t.ambient + t.diffuse + t.specular;
        }
      const Color c = sum * (1.0 / (static_cast<double>(n) * n));
      for (std::size_t ch = 0; ch < 3; ++ch) buffer[q * 3 + ch] = c[static_cast<int>(ch)];
    };
    parallel_for(pool_, mask_.size(), pixel, stride);
    return rms_of([&](std::size_t k) { return buffer[k]; }, stride);
  };
  // Pixel corners (the sample grid shifted by half a sample cell): each tried on a fit's share of
  // the pixels, the one that explains most of it then on all of them.
  const std::array<std::array<double, 2>, 4> corners{{{0, 0}, {1, 1}, {1, 0}, {0, 1}}};
  std::size_t best = 0;
  double best_trial = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < corners.size(); ++k)
    if (const double r = rms_with(plan_.camera, corners[k][0], corners[k][1], fit_stride()); r < best_trial)
      best = k, best_trial = r;
  const auto& c = corners[best];
  const std::string where = "(i + " + fmt("%g", c[0]) + ", j + " + fmt("%g", c[1]) + ")";
  consider({"pixel_offset",
            "the camera rays go through the pixel corner " + where +
                " instead of the centre (i + 0.5, j + 0.5): add half a pixel (half a sample cell with several "
                "samples) before mapping to the image plane",
            -1, rms_with(plan_.camera, c[0], c[1], 1), "rays through " + where, 0});
  // The reference image read with its rows, its columns or both in reverse order. Exact for
  // every sample count: the sample grid is symmetric about the pixel centres, so reversing the
  // pixels is what turning U, R or both round does to the camera rays.
  const std::size_t H = static_cast<std::size_t>(image_.height);
  const auto rms_reversed = [&](bool rows, bool columns) {
    return rms_of([&](std::size_t k) {
      const std::size_t p = mask_[k / 3], x = p % W, y = p / W;
      const std::size_t xr = columns ? W - 1 - x : x, yr = rows ? H - 1 - y : y;
      return static_cast<double>(ref_full_[(yr * W + xr) * 3 + k % 3]);
    });
  };
  consider({"pixel_offset", "the image is upside down: row 0 must be the top of the image (y0 = 0.5 − (j + 0.5)/H)",
            -1, rms_reversed(true, false), "rows flipped", 0});
  consider({"mirrored",
            "the image is mirrored left to right: R must point to the image's right, R = normalize(D × up); "
            "R = up × D (a left-handed frame) mirrors it",
            -1, rms_reversed(false, true), "columns reversed", 0});
  consider({"mirrored",
            "the image is turned half a turn (mirrored both ways): R and U both point the wrong way, as when the "
            "camera's up vector is negated; R = normalize(D × up), U = R × D, row 0 at the top",
            -1, rms_reversed(true, true), "rows and columns reversed", 0});
  if (image_.width != image_.height) {
    Camera cam = scene_.camera;
    const double ratio = static_cast<double>(image_.height) / static_cast<double>(image_.width);
    if (cam.type == CameraType::perspective) {
      cam.fov = glm::degrees(2.0 * std::atan(std::tan(glm::radians(cam.fov) * 0.5) * ratio));
    } else {
      cam.height *= ratio;
    }
    const CameraFrame frame = make_camera_frame(cam, image_.width, image_.height);
    consider({"fov_axis",
              std::string("the ") + (cam.type == CameraType::perspective ? "field of view" : "orthographic height") +
                  " was taken across the image's width instead of its height: in phong it spans the vertical "
                  "direction (|U| = 1, |D| = 1/(2·tan(fov/2)), |R| = W/H)",
              -1, rms_with(frame, 0.5, 0.5, 1), "horizontal", 0});
  }
}

std::vector<DiagnosisFinding> Diagnoser::run() {
  output_ = scene_.output;
  output_.width = image_.width;
  output_.height = image_.height;
  const std::size_t pixels = static_cast<std::size_t>(image_.width) * static_cast<std::size_t>(image_.height);
  if (image_.width <= 0 || image_.height <= 0 || image_.rgb.size() != pixels * 3 || image_.interior.size() != pixels ||
      !(image_.reference.empty() || image_.reference.size() == pixels * 3))
    throw std::invalid_argument("diagnose: the image's size, rgb, interior and reference arrays do not agree");
  // The interior pixels; past max_samples samples, those of an even spread of 16×16 blocks (block b
  // kept when the fractional part of b·(√5 − 1)/2 is below 1/k, for a k-th of them), so that
  // memory and time stay bounded (~280 bytes a sample: 2.6 GB for 1920×1200 at 2×2 samples)
  // and most kept pixels keep their neighbours.
  const std::size_t W = static_cast<std::size_t>(image_.width);
  const std::size_t spp = static_cast<std::size_t>(output_.samples) * static_cast<std::size_t>(output_.samples);
  std::size_t interior = 0;
  for (std::size_t p = 0; p < pixels; ++p) interior += image_.interior[p] ? 1 : 0;
  const std::size_t every = (interior * spp + max_samples_ - 1) / std::max<std::size_t>(max_samples_, 1);
  const std::size_t blocks_across = (W + kBlock - 1) / kBlock;
  for (std::size_t p = 0; p < pixels; ++p) {
    if (!image_.interior[p]) continue;
    const std::size_t block = (p / W / kBlock) * blocks_across + (p % W) / kBlock;
    if (every <= 1 || std::fmod(static_cast<double>(block) * 0.6180339887498949, 1.0) < 1.0 / static_cast<double>(every))
      mask_.push_back(p);
  }
  if (mask_.empty()) return {};
  if (step_done_) step_done_(0, kStepsTotal);
  plan_ = compile(scene_, output_);
  if (image_.reference.size() == pixels * 3) {
    ref_full_ = image_.reference;
  } else {
    RenderSettings settings;
    settings.pool = &pool_;
    const ImageLayers reference = render(plan_, settings);
    ref_full_.assign(reference.color.begin(), reference.color.end());
  }
  img_.resize(mask_.size() * 3);
  ref_.resize(mask_.size() * 3);
  double top = 0;
  for (std::size_t q = 0; q < mask_.size(); ++q)
    for (std::size_t c = 0; c < 3; ++c) {
      img_[q * 3 + c] = image_.rgb[mask_[q] * 3 + c];
      ref_[q * 3 + c] = ref_full_[mask_[q] * 3 + c];
      top = std::max(top, img_[q * 3 + c]);
    }
  clip_ = top <= 1.0 + 1e-6;
  if (clip_) {
    // Every interior value on one integer format's grid: 8-bit sRGB, 8-bit or 16-bit linear.
    const auto on_grid = [&](auto&& steps) {
      for (double v : img_) {
        const double x = steps(v);
        if (std::abs(x - std::round(x)) > 1e-2) return false;
      }
      return true;
    };
    if (on_grid([](double v) { return v * 255.0; })) {
      grid_ = Grid::linear8;
    } else if (on_grid([](double v) { return clipped_srgb_encode(v) * 255.0; })) {
      grid_ = Grid::srgb8;
    } else if (on_grid([](double v) { return v * 65535.0; })) {
      grid_ = Grid::linear16;
    }
  }
  before_ = rms(ref_);
  if (!(before_ > kSignificant)) return {};

  g_ = trace_geometry(plan_, plan_.camera, 0.5, 0.5, mask_, pool_, true);
  LightOpts diffuse_only;
  diffuse_only.specular = false;
  ambient_ = ambient_layer(plan_, g_);
  lights_.assign(ref_.size(), 0.0);
  for (std::size_t i = 0; i < plan_.lights.size(); ++i) {
    light_.push_back(light_layer(plan_, g_, {i}, LightOpts{}, pool_));
    diffuse_.push_back(light_layer(plan_, g_, {i}, diffuse_only, pool_));
    for (std::size_t k = 0; k < lights_.size(); ++k) lights_[k] += light_.back()[k];
  }

  static constexpr Step kSteps[] = {
      &Diagnoser::encoding,          &Diagnoser::term_gain,           &Diagnoser::object_color,
      &Diagnoser::missing_shadows,   &Diagnoser::shadows_beyond_lights, &Diagnoser::shadow_acne,
      &Diagnoser::blinn_phong,       &Diagnoser::specular_without_light, &Diagnoser::no_face_forward,
      &Diagnoser::attenuation_model, &Diagnoser::light_direction,     &Diagnoser::normal_transform,
      &Diagnoser::camera_hypotheses};
  static_assert(kStepsTotal == 1 + std::size(kSteps));
  int done = 1;
  if (step_done_) step_done_(done, kStepsTotal);
  for (const Step step : kSteps) {
    (this->*step)();
    if (step_done_) step_done_(++done, kStepsTotal);
  }

  std::vector<Hypothesis> accepted;
  for (auto& [code, h] : best_)
    if (h.after < kExplains * before_) accepted.push_back(h);
  std::sort(accepted.begin(), accepted.end(), [](const Hypothesis& a, const Hypothesis& b) { return a.after < b.after; });
  std::vector<DiagnosisFinding> out;
  for (const Hypothesis& h : accepted) {
    // Only the hypotheses about as good as the best one: the others explain less of it.
    if (!out.empty() && h.after > std::max(4 * accepted.front().after, 2 * kSignificant)) break;
    out.push_back({h.code, h.message, h.light, before_, h.after, h.parameter, h.value});
  }
  return out;
}

}  // namespace

std::vector<DiagnosisFinding> diagnose(const Scene& scene, const ImageUnderTest& image, int threads,
                                       const std::function<void(int done, int total)>& step_done,
                                       std::size_t max_samples) {
  return Diagnoser(scene, image, threads, step_done, max_samples).run();
}

}  // namespace phong
