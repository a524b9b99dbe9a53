// One pixel, explained by the code that renders it (explain.h).
#include "renderer/explain.h"

#include <stdexcept>
#include <string>
#include <type_traits>

#include <glm/geometric.hpp>

#include "renderer/render.h"
#include "renderer/trace.h"

namespace phong {

namespace {

int object_of(const RenderPlan& plan, const Hit& hit) {
  return visit_kind(hit.kind, [&]<class P>(std::type_identity<P>) {
    return info_item(plan.store<P>(), hit.prim).object;
  });
}

// The nearest object on a shadow ray in (ε, t_max), every hit on the origin primitive skipped
// where the shadow rule skips it (as occluded() does): the closest hit, stepped past the
// skipped primitive's own hits (at most two on any kind).
void find_occluder(const RenderPlan& plan, const Vec3& P, const LightRecord& r, LightExplanation& out) {
  const Ray ray{P, r.L};
  double t_min = plan.epsilon;
  for (int step = 0; step < 8; ++step) {
    const Hit h = closest_hit(plan, ray, t_min);
    if (!h.found() || !(h.t < r.shadow_t_max)) return;
    if (r.shadow_origin.skip && h.kind == r.shadow_origin.kind && h.prim == r.shadow_origin.prim) {
      t_min = h.t;
      continue;
    }
    out.occluder = object_of(plan, h);
    out.occluder_t = h.t;
    return;
  }
}

}  // namespace

PixelExplanation explain_pixel(const RenderPlan& plan, int x, int y) {
  if (x < 0 || x >= plan.width || y < 0 || y >= plan.height)
    throw std::out_of_range("pixel (" + std::to_string(x) + ", " + std::to_string(y) + ") is outside the " +
                            std::to_string(plan.width) + "x" + std::to_string(plan.height) + " image");
  PixelExplanation e;
  e.x = x;
  e.y = y;
  e.n = plan.samples;
  e.samples.reserve(static_cast<std::size_t>(plan.samples) * static_cast<std::size_t>(plan.samples));
  std::vector<LightRecord> records;
  const PixelSums sums = sum_samples(
      plan, x, y,
      [&](const TracedSample& sample, const Surface& s) {
        return shade_recorded(plan, sample.ray, sample.hit, s, records);
      },
      [&](int k, int l, const Ray& ray, const Hit& hit, const Surface* s, const Terms* t, const Color& value) {
        SampleExplanation se;
        se.k = k;
        se.l = l;
        const SamplePosition p = sample_position(plan, x, y, k, l);
        se.fx = p.fx;
        se.fy = p.fy;
        se.px = x + (k + 0.5) / plan.samples;
        se.py = y + (l + 0.5) / plan.samples;
        se.ray = ray;
        se.value = value;
        if (s != nullptr) {
          se.hit = true;
          se.object = s->object;
          se.prim = hit.prim;
          se.material = s->material;
          se.t = hit.t;
          se.point = s->point;
          se.normal = s->normal;
          se.outward = s->outward;
          // surface_at's shading normal before it turned it (the kind's own routine again).
          se.normal_before = visit_kind(hit.kind, [&]<class P>(std::type_identity<P>) {
            return normals_item(plan.store<P>(), hit.prim, s->point, hit).shading;
          });
          se.flipped = glm::dot(se.normal_before, ray.direction) > 0;
          se.terms = *t;
          for (const LightRecord& r : records) {
            LightExplanation le;
            le.record = r;
            if (r.shadow_traced) find_occluder(plan, s->point, r, le);
            se.lights.push_back(std::move(le));
          }
        }
        e.samples.push_back(std::move(se));
      });
  e.sum = sums.color;
  e.mean = pixel_mean(plan, sums.color);
  e.value = as_stored(e.mean);
  return e;
}

void add_names(PixelExplanation& e, const Scene& scene) {
  auto object_name = [&](int i) {
    return i >= 0 && static_cast<std::size_t>(i) < scene.objects.size() ? scene.objects[static_cast<std::size_t>(i)].name
                                                                         : std::string();
  };
  for (SampleExplanation& s : e.samples) {
    if (s.hit && static_cast<std::size_t>(s.object) < scene.objects.size()) {
      s.name = object_name(s.object);
      s.kind = kind_name(scene.objects[static_cast<std::size_t>(s.object)].shape);
    } else if (!s.hit) {
      s.kind = "background";
    }
    for (LightExplanation& l : s.lights) {
      const auto i = static_cast<std::size_t>(l.record.index);
      if (i < scene.lights.size()) l.name = scene.lights[i].name;
      l.occluder_name = object_name(l.occluder);
    }
  }
}

}  // namespace phong
