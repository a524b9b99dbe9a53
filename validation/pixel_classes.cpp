// classify_samples: phong's decisions at every sample, replayed against POV-Ray's tolerances.
//
// For each sample of the grid, with phong's own queries (closest_hit, surface_at, occluded,
// shadow_origin: the very functions the renderer uses):
//   near_camera  the primary hit is closer than POV-Ray's 1e-4 or farther than its 1e7;
//   grazing      a primary ray moved sideways by a few float32 roundings of the largest
//                coordinate of the bounded objects (POV-Ray's mesh vertices and boxes are float32) sees another object, or
//                another primitive or face whose normal is turned by more than 1e-4 rad (a box
//                edge, a flat mesh's edge); or a
//                shadow ray so moved changes its verdict;
//   terminator   0 < N·L below POV-Ray's 1e-10 light skip (1e-6 on triangles: POV-Ray's mesh
//                normals and vertices are float32), so one renderer lights the sample and the
//                other does not;
//   shadow_band  phong's shadow verdict (occluders at ε < t < d − ε) differs from the one
//                POV-Ray certainly reaches: occluders at 1e-3 < t < d − 1e-3 POV units only (its
//                shadow cache may also accept nearer ones), and no occluder at all from a mesh
//                whose nearest hit on the ray is within 1e-3: POV-Ray's mesh reports its hits
//                only up to the nearest, which the shadow test then rejects (docs/model.md).
// A band edge is widened by kBandMargin, so a decision right at POV-Ray's threshold counts too.
#include "validation/pixel_classes.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <mutex>

#include <glm/geometric.hpp>

#include "renderer/render.h"
#include "renderer/shading.h"
#include "renderer/worker_pool.h"
#include "scene/vector_math.h"

namespace phong {

namespace {

constexpr double kFloat32Slack = 0x1p-22;    // 4 float32 roundings of the largest coordinate
constexpr double kMeshLightSkip = 1e-6;      // N·L error of POV-Ray's float32 mesh data
constexpr double kBandMargin = 1e-3;         // relative, on each band edge
constexpr double kNormalTurn = 1e-4;         // rad: a normal that jumps under a float32 nudge

double largest_channel(const Color& c) { return std::max({c.x, c.y, c.z}); }

struct Perpendiculars {
  Vec3 a, b;
};

Perpendiculars perpendiculars(const Vec3& d) {
  const Vec3 helper = std::abs(d.x) < 0.6 ? Vec3(1, 0, 0) : Vec3(0, 1, 0);
  const Vec3 a = glm::normalize(glm::cross(d, helper));
  return {a, glm::cross(d, a)};
}

struct LightClasses {
  std::int32_t light = 0;
  std::uint8_t classes = 0;
};

class Classifier {
 public:
  Classifier(const RenderPlan& plan, const PovTolerances& pov) : plan_(plan) {
    band_ = pov.shadow_band / pov.scale * (1 + kBandMargin);
    min_depth_ = pov.min_depth / pov.scale * (1 + kBandMargin);
    max_depth_ = pov.max_depth / pov.scale * (1 - kBandMargin);
    light_skip_ = pov.light_skip * (1 + kBandMargin);
    // POV-Ray's float32 mesh vertices and bounding boxes round each coordinate by up to 2^-24
    // of the largest one: its hit points and edges sit that far from ours.
    double largest = 0;
    if (!plan.bvh.empty()) {
      const Aabb& b = plan.bvh.bounds;
      for (int a = 0; a < 3; ++a) largest = std::max({largest, std::abs(b.lo[a]), std::abs(b.hi[a])});
    }
    nudge_ = (largest > 0 && std::isfinite(largest) ? largest : plan.scene_size) * kFloat32Slack;
  }

  struct Sample {
    int id = -1;
    double max_value = 0;
    std::uint8_t primary = 0;
  };

  Sample classify(const Ray& ray, std::vector<LightClasses>& lights) const {
    Sample r;
    const Hit hit = closest_hit(plan_, ray, plan_.epsilon);
    if (!hit.found()) {
      r.max_value = largest_channel(plan_.background);
      return r;
    }
    const Surface s = surface_at(plan_, ray, hit);
    r.id = s.object;
    const Terms t = shade(plan_, ray, hit, s);
    r.max_value = largest_channel(t.ambient + t.diffuse + t.specular);
    if (hit.t < min_depth_ || hit.t > max_depth_) r.primary |= class_bit(PixelClass::near_camera);
    if (primary_grazes(ray, hit, s)) r.primary |= class_bit(PixelClass::grazing);

    const Vec3& P = s.point;
    const Vec3& N = s.normal;
    for (std::size_t i = 0; i < plan_.lights.size(); ++i) {
      const LightPlan& light = plan_.lights[i];
      const bool point = light.type == LightType::point;
      Vec3 L = light.to_light;
      double d = std::numeric_limits<double>::infinity();
      if (point) {
        const Vec3 to_light = light.position - P;
        d = safe_length(to_light);
        if (d == 0) continue;  // phong: no direction to the light; POV-Ray: N·L undefined too
        L = to_light / d;
      }
      const double NdotL = glm::dot(N, L);
      std::uint8_t bits = 0;
      const double skip = hit.kind == kind_of<TrianglePrim> ? kMeshLightSkip : light_skip_;
      if (NdotL > -skip && NdotL < skip) bits |= class_bit(PixelClass::terminator);
      if (NdotL > 0 && light.shadows && (!point || attenuation_factor(light.attenuation, d) != 0)) {
        const ShadowOrigin origin = shadow_origin(hit, s, L);
        const double end = point ? d - plan_.epsilon : d, core_end = point ? d - band_ : d;
        const ShadowVerdicts v = shadow_verdicts({P, L}, end, core_end, origin);
        if (v.phong != v.pov) bits |= class_bit(PixelClass::shadow_band);
        else if (shadow_grazes(P, L, end, core_end, origin, v.pov)) bits |= class_bit(PixelClass::grazing);
      }
      if (bits != 0) lights.push_back({static_cast<std::int32_t>(i), bits});
    }
    return r;
  }

 private:
  // Another object, or another primitive or box face with a normal turned by more than
  // kNormalTurn: a discontinuity POV-Ray may resolve the other way. On the same primitive and
  // face the normal is continuous, so a curved surface seen at a grazing angle does not count.
  bool primary_grazes(const Ray& ray, const Hit& hit, const Surface& s) const {
    const Perpendiculars p = perpendiculars(ray.direction);
    const double cos_turn = std::cos(kNormalTurn);
    for (const Vec3& offset : {p.a, -p.a, p.b, -p.b}) {
      const Ray moved{ray.origin + nudge_ * offset, ray.direction};
      const Hit h = closest_hit(plan_, moved, plan_.epsilon);
      if (!h.found()) return true;
      if (h.kind == hit.kind && h.prim == hit.prim && h.face == hit.face) continue;
      const Surface m = surface_at(plan_, moved, h);
      if (m.object != s.object || glm::dot(m.normal, s.normal) < cos_turn) return true;
    }
    return false;
  }

  // phong's verdict (any occluder at ε < t < end) and the one POV-Ray certainly reaches: an
  // occluder at band < t < core_end, except on a mesh whose nearest hit along the ray lies
  // within the band: POV-Ray's mesh intersection (Mesh::intersect_bbox_tree) reports only the
  // hits up to the nearest one, the shadow test then rejects that one, and the mesh casts no
  // shadow on this ray at all.
  struct ShadowVerdicts {
    bool phong = false, pov = false;
  };
  ShadowVerdicts shadow_verdicts(const Ray& ray, double end, double core_end, const ShadowOrigin& origin) const {
    constexpr int kMaxHits = 64;
    ShadowVerdicts v;
    std::vector<int>& hidden = hidden_meshes_;  // objects whose nearest hit is in the band
    std::vector<int>& seen = seen_meshes_;
    hidden.clear();
    seen.clear();
    double t_min = plan_.epsilon;
    for (int k = 0; k < kMaxHits; ++k) {
      const Hit h = closest_hit(plan_, ray, t_min);
      if (!h.found() || !(h.t < end)) break;
      t_min = h.t;
      if (origin.skip && h.kind == origin.kind && h.prim == origin.prim) continue;
      v.phong = true;
      const bool core = h.t > band_ && h.t < core_end;
      if (h.kind != kind_of<TrianglePrim>) {
        if (core) v.pov = true;
      } else {
        const int object = info_item(plan_.store<TrianglePrim>(), h.prim).object;
        if (std::find(seen.begin(), seen.end(), object) == seen.end()) {
          seen.push_back(object);
          if (!core && h.t <= band_) hidden.push_back(object);
        }
        if (core && std::find(hidden.begin(), hidden.end(), object) == hidden.end()) v.pov = true;
      }
      if (v.pov) break;  // certain for both: phong is shadowed too
    }
    return v;
  }

  bool shadow_grazes(const Vec3& P, const Vec3& L, double end, double core_end, const ShadowOrigin& origin,
                     bool verdict) const {
    if (!(core_end > band_)) return false;
    const Perpendiculars p = perpendiculars(L);
    for (const Vec3& offset : {p.a, -p.a, p.b, -p.b})
      if (shadow_verdicts({P + nudge_ * offset, L}, end, core_end, origin).pov != verdict) return true;
    return false;
  }

  const RenderPlan& plan_;
  mutable std::vector<int> hidden_meshes_, seen_meshes_;  // scratch of shadow_verdicts (one classifier per thread)
  double band_ = 0, min_depth_ = 0, max_depth_ = 0, light_skip_ = 0, nudge_ = 0;
};

}  // namespace

std::uint8_t SampleClasses::classes_for(std::size_t pixel, int light) const {
  if (light == -1) return primary[pixel];
  if (light == kAllLights) return static_cast<std::uint8_t>(primary[pixel] | lights[pixel]);
  const auto key = static_cast<std::uint32_t>(pixel);
  const auto it = std::lower_bound(per_light.begin(), per_light.end(), std::pair{key, light},
                                   [](const LightEntry& e, const std::pair<std::uint32_t, int>& k) {
                                     return e.pixel != k.first ? e.pixel < k.first : e.light < k.second;
                                   });
  const std::uint8_t own = it != per_light.end() && it->pixel == key && it->light == light ? it->classes : 0;
  return static_cast<std::uint8_t>(primary[pixel] | own);
}

SampleClasses classify_samples(const Scene& scene, const PovTolerances& pov, int threads) {
  const RenderPlan plan = compile(scene, scene.output);
  SampleClasses out;
  const int n = plan.samples, w = plan.width, h = plan.height;
  out.width = w;
  out.height = h;
  out.samples = n;
  const int gw = w * n, gh = h * n;
  const auto grid = static_cast<std::size_t>(gw) * static_cast<std::size_t>(gh);
  const auto pixels = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  out.ids.assign(grid, -1);
  std::vector<std::uint8_t> sample_primary(grid, 0);
  std::vector<SampleClasses::LightEntry> entries;
  std::mutex merge;
  std::atomic<int> next_row{0};
  const double nw = static_cast<double>(gw), nh = static_cast<double>(gh);

  WorkerPool pool(threads);
  pool.run([&] {
    const Classifier classifier(plan, pov);
    std::vector<SampleClasses::LightEntry> mine;
    std::vector<LightClasses> lights;
    double max_value = 0;
    for (int y = next_row++; y < gh; y = next_row++) {
      for (int x = 0; x < gw; ++x) {
        // The renderer's sample position (render.cpp): (n·i + k + 0.5) / (n·W).
        const Ray ray = camera_ray(plan.camera, (x + 0.5) / nw, (y + 0.5) / nh);
        lights.clear();
        const Classifier::Sample s = classifier.classify(ray, lights);
        const std::size_t at = static_cast<std::size_t>(y) * static_cast<std::size_t>(gw) + static_cast<std::size_t>(x);
        out.ids[at] = s.id;
        sample_primary[at] = s.primary;
        max_value = std::max(max_value, s.max_value);
        const auto pixel = static_cast<std::uint32_t>((y / n) * w + x / n);
        for (const LightClasses& l : lights) mine.push_back({pixel, l.light, l.classes});
      }
    }
    const std::lock_guard lock(merge);
    entries.insert(entries.end(), mine.begin(), mine.end());
    out.max_sample = std::max(out.max_sample, max_value);
  });

  out.primary.assign(pixels, 0);
  for (int y = 0; y < gh; ++y)
    for (int x = 0; x < gw; ++x)
      out.primary[static_cast<std::size_t>((y / n) * w + x / n)] |=
          sample_primary[static_cast<std::size_t>(y) * static_cast<std::size_t>(gw) + static_cast<std::size_t>(x)];

  // One entry per (pixel, light), in order, whichever thread found it.
  std::sort(entries.begin(), entries.end(), [](const auto& a, const auto& b) {
    return a.pixel != b.pixel ? a.pixel < b.pixel : a.light < b.light;
  });
  out.lights.assign(pixels, 0);
  for (const SampleClasses::LightEntry& e : entries) {
    if (!out.per_light.empty() && out.per_light.back().pixel == e.pixel && out.per_light.back().light == e.light)
      out.per_light.back().classes |= e.classes;
    else
      out.per_light.push_back(e);
    out.lights[e.pixel] |= e.classes;
  }
  return out;
}

}  // namespace phong
