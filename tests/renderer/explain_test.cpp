// `phong explain`'s core (renderer/explain.h) against the render itself: for every pixel
// explained, the value is render()'s colour-layer float bit for bit (render() goes through the
// scene's specialised shading path, explain through the generic one with its recorder on), each
// sample's value is its ambient term plus the sums of the lights' recorded diffuse and specular
// terms exactly as shade forms them, and each recorded decision is the one docs/model.md names.
#include <cmath>
#include <cstring>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "renderer/explain.h"
#include "renderer/render.h"
#include "renderer/shading.h"
#include "scene/loader.h"
#include "scene_builder.h"

namespace phong {
namespace {

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
bool same_bits(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }
bool same_bits(const Vec3& a, const Vec3& b) { return same_bits(a.x, b.x) && same_bits(a.y, b.y) && same_bits(a.z, b.z); }

// What outcomes the checked pixels showed (so a test cannot pass on a scene that lacks them).
struct Seen {
  int samples = 0, background = 0, flipped = 0;
  int outcomes[5] = {};
  int shadow_rays = 0;
  int outcome(LightOutcome o) const { return outcomes[static_cast<int>(o)]; }
};

// Every check of one explained pixel against the rendered colour layer.
void check_pixel(const RenderPlan& plan, const ImageLayers& image, int x, int y, Seen& seen) {
  SCOPED_TRACE("pixel (" + std::to_string(x) + ", " + std::to_string(y) + ")");
  const PixelExplanation e = explain_pixel(plan, x, y);
  ASSERT_EQ(e.n, plan.samples);
  ASSERT_EQ(e.samples.size(), static_cast<std::size_t>(plan.samples * plan.samples));

  // The value is the rendered pixel, to the last bit of its float.
  const std::size_t pixel = static_cast<std::size_t>(y) * static_cast<std::size_t>(plan.width) + static_cast<std::size_t>(x);
  for (int c = 0; c < 3; ++c)
    ASSERT_TRUE(same_bits(e.value[static_cast<std::size_t>(c)], image.color[pixel * 3 + static_cast<std::size_t>(c)]))
        << "channel " << c << ": explain " << e.value[static_cast<std::size_t>(c)] << ", render "
        << image.color[pixel * 3 + static_cast<std::size_t>(c)];

  // The pixel is the mean of the samples' values, summed in row-major order.
  Color sum{0};
  for (std::size_t k = 0; k < e.samples.size(); ++k) {
    const SampleExplanation& s = e.samples[k];
    ASSERT_EQ(static_cast<std::size_t>(s.l * e.n + s.k), k) << "samples not row-major";
    sum += s.value;
  }
  ASSERT_TRUE(same_bits(sum, e.sum));
  const double w = 1.0 / (static_cast<double>(e.n) * e.n);
  const Color mean = sum * w;
  for (int c = 0; c < 3; ++c)
    ASSERT_TRUE(same_bits(static_cast<float>(mean[c]), e.value[static_cast<std::size_t>(c)]));

  for (const SampleExplanation& s : e.samples) {
    SCOPED_TRACE("sample " + std::to_string(s.l * e.n + s.k));
    ++seen.samples;
    // The sample's position and ray are the pixel grid's.
    EXPECT_DOUBLE_EQ(s.px, x + (s.k + 0.5) / e.n);
    EXPECT_DOUBLE_EQ(s.py, y + (s.l + 0.5) / e.n);
    EXPECT_NEAR(s.fx * plan.width, s.px, 1e-9 * plan.width);
    EXPECT_NEAR(s.fy * plan.height, s.py, 1e-9 * plan.height);
    const Ray ray = camera_ray(plan.camera, s.fx, s.fy);
    ASSERT_TRUE(same_bits(ray.origin, s.ray.origin) && same_bits(ray.direction, s.ray.direction));
    const Hit hit = closest_hit(plan, ray, plan.epsilon);
    ASSERT_EQ(hit.found(), s.hit);
    if (!s.hit) {
      ++seen.background;
      EXPECT_EQ(s.object, -1);
      EXPECT_TRUE(s.lights.empty());
      ASSERT_TRUE(same_bits(s.value, plan.background));
      continue;
    }
    const Surface surface = surface_at(plan, ray, hit);
    EXPECT_EQ(s.object, surface.object);
    ASSERT_TRUE(same_bits(s.t, hit.t));
    ASSERT_TRUE(same_bits(s.point, surface.point));
    ASSERT_TRUE(same_bits(s.normal, surface.normal));
    ASSERT_TRUE(same_bits(s.flipped ? -s.normal_before : s.normal_before, s.normal));
    EXPECT_LE(glm::dot(s.normal, ray.direction), 0.0);
    if (s.flipped) ++seen.flipped;

    // The recorded terms are shade()'s (the generic path without the recorder), bit for bit.
    const Terms t = shade(plan, ray, hit, surface);
    ASSERT_TRUE(same_bits(t.ambient, s.terms.ambient));
    ASSERT_TRUE(same_bits(t.diffuse, s.terms.diffuse));
    ASSERT_TRUE(same_bits(t.specular, s.terms.specular));

    // ambient + Σ diffuse + Σ specular, as shade forms it: each Σ over the lights in index
    // order from 0, then (ambient + Σ diffuse) + Σ specular, as render() adds the terms.
    ASSERT_EQ(s.lights.size(), plan.lights.size());
    Color diffuse{0}, specular{0};
    for (std::size_t i = 0; i < s.lights.size(); ++i) {
      const LightExplanation& le = s.lights[i];
      const LightRecord& r = le.record;
      ASSERT_EQ(r.index, static_cast<int>(i));
      ++seen.outcomes[static_cast<int>(r.outcome)];
      diffuse += r.diffuse;
      specular += r.specular;
      if (r.outcome != LightOutcome::lit) {
        EXPECT_TRUE(same_bits(r.diffuse, Color(0)) && same_bits(r.specular, Color(0)));
      }
      // The reasons, as docs/model.md orders the tests.
      switch (r.outcome) {
        case LightOutcome::behind: EXPECT_LE(r.n_dot_l, 0); break;
        case LightOutcome::out_of_range: EXPECT_EQ(r.f_att, 0); break;
        default: break;
      }
      if (r.outcome == LightOutcome::behind || r.outcome == LightOutcome::on_surface ||
          r.outcome == LightOutcome::out_of_range) {
        EXPECT_FALSE(r.shadow_traced);
      }
      if (r.outcome == LightOutcome::lit || r.outcome == LightOutcome::shadowed) {
        EXPECT_GT(r.n_dot_l, 0);
        EXPECT_EQ(r.shadow_traced, plan.lights[i].shadows);
      }
      if (r.shadow_traced) {
        ++seen.shadow_rays;
        // The occluder named is there exactly when the render's shadow ray was blocked.
        EXPECT_EQ(le.occluder >= 0, r.outcome == LightOutcome::shadowed);
        if (le.occluder >= 0) {
          EXPECT_GT(le.occluder_t, plan.epsilon);
          EXPECT_LT(le.occluder_t, r.shadow_t_max);
        }
      } else {
        EXPECT_EQ(le.occluder, -1);
      }
      if (plan.lights[i].type == LightType::directional) {
        EXPECT_TRUE(std::isinf(r.d));
        if (r.f_att_known) {
          EXPECT_EQ(r.f_att, 1);
        }
      }
    }
    ASSERT_TRUE(same_bits(diffuse, s.terms.diffuse));
    ASSERT_TRUE(same_bits(specular, s.terms.specular));
    ASSERT_TRUE(same_bits(s.terms.ambient + diffuse + specular, s.value));
  }
}

struct Loaded {
  Scene scene;
  RenderPlan plan;
  ImageLayers image;
};

Loaded load(const std::string& name, int width = 0, int height = 0, int samples = 0) {
  LoadResult r = load_scene_file(std::filesystem::path(PHONG_SCENES_DIR) / name);
  EXPECT_TRUE(r.ok()) << format(r.errors);
  Loaded l;
  l.scene = std::move(r.scene);
  if (width > 0) {
    l.scene.output.width = width;
    l.scene.output.height = height;
  }
  if (samples > 0) l.scene.output.samples = samples;
  l.plan = compile(l.scene, l.scene.output);  // the default options: the specialised paths
  l.image = render(l.plan, {.threads = 2});
  return l;
}

// Every pixel of the scene (at a small size).
Seen check_every_pixel(const std::string& name, int width, int height, int samples = 0) {
  const Loaded l = load(name, width, height, samples);
  Seen seen;
  for (int y = 0; y < l.plan.height; ++y)
    for (int x = 0; x < l.plan.width; ++x) {
      check_pixel(l.plan, l.image, x, y, seen);
      if (testing::Test::HasFatalFailure()) return seen;
    }
  return seen;
}

// `count` pixels drawn at random (seeded) and the four corners, at the scene's own size.
Seen check_random_pixels(const std::string& name, int count, unsigned seed) {
  const Loaded l = load(name);
  Seen seen;
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> xs(0, l.plan.width - 1), ys(0, l.plan.height - 1);
  std::vector<std::pair<int, int>> pixels{
      {0, 0}, {l.plan.width - 1, 0}, {0, l.plan.height - 1}, {l.plan.width - 1, l.plan.height - 1}};
  for (int k = 0; k < count; ++k) pixels.emplace_back(xs(rng), ys(rng));
  for (const auto& [x, y] : pixels) {
    check_pixel(l.plan, l.image, x, y, seen);
    if (testing::Test::HasFatalFailure()) return seen;
  }
  return seen;
}

TEST(ExplainScenes, ShowcaseRandomPixelsAreTheRenderedOnes) {
  // Windowed lights (culled through the light BVH), pov_fade, a directional light without
  // shadows, 2×2 samples, meshes: the specialised path differs from explain's generic one.
  const Loaded l = load("showcase.json");
  ASSERT_TRUE(l.plan.cull_lights);
  ASSERT_EQ(l.plan.samples, 2);
  const Seen seen = check_random_pixels("showcase.json", 300, 12);
  EXPECT_GT(seen.outcome(LightOutcome::lit), 0);
  EXPECT_GT(seen.outcome(LightOutcome::shadowed), 0);
  EXPECT_GT(seen.outcome(LightOutcome::behind), 0);
  EXPECT_GT(seen.background, 0);
}

TEST(ExplainScenes, ShowcaseEveryPixelSmall) {
  const Seen seen = check_every_pixel("showcase.json", 80, 50);
  EXPECT_GT(seen.outcome(LightOutcome::shadowed), 0);
}

TEST(ExplainScenes, CylinderConeDiscRandomPixels) {
  const Seen seen = check_random_pixels("08-cylinder-cone-disc.json", 150, 8);  // 3×3 samples
  EXPECT_GT(seen.outcome(LightOutcome::lit), 0);
  EXPECT_GT(seen.shadow_rays, 0);
}

TEST(ExplainScenes, MultiSampleEveryPixel) {
  const Seen seen = check_every_pixel("validation/07-antialias-3x3.json", 40, 30);
  EXPECT_EQ(seen.samples, 40 * 30 * 9);
  EXPECT_GT(seen.background + seen.outcome(LightOutcome::lit), 0);
}

// render() makes a tile row's camera rays ahead of tracing them up to 4×4 samples, and each as
// it is traced beyond (render.cpp); explain always the latter: both give the rendered pixel.
TEST(ExplainScenes, ManySamplesEveryPixel) {
  for (const int n : {4, 5, 7}) {
    const Seen seen = check_every_pixel("showcase.json", 20, 14, n);
    EXPECT_EQ(seen.samples, 20 * 14 * n * n);
  }
}

TEST(ExplainScenes, AttenuatedAndWindowedLights) {
  // none, inverse_square, windowed and pov_fade in one scene; a windowed light out of range.
  const Seen a = check_every_pixel("validation/04-attenuation.json", 80, 60);
  EXPECT_GT(a.outcome(LightOutcome::out_of_range), 0);
  EXPECT_GT(a.outcome(LightOutcome::lit), 0);
  const Seen w = check_every_pixel("06-attenuation-windowed.json", 48, 36);
  EXPECT_GT(w.outcome(LightOutcome::lit), 0);
  check_every_pixel("06-attenuation-inverse-square.json", 48, 36);
  check_every_pixel("06-attenuation-pov-fade.json", 48, 36);
}

TEST(ExplainScenes, ShadowsMixedDirectionalAndBehind) {
  const Seen m = check_every_pixel("validation/05-shadows-mixed.json", 80, 60);
  EXPECT_GT(m.outcome(LightOutcome::shadowed), 0);
  const Seen d = check_every_pixel("validation/06-directional.json", 80, 60);
  EXPECT_GT(d.outcome(LightOutcome::lit), 0);
  const Seen b = check_every_pixel("validation/10-light-behind-surface.json", 80, 60);
  EXPECT_GT(b.outcome(LightOutcome::behind), 0);
  const Seen f = check_every_pixel("validation/11-normal-away-from-camera.json", 80, 60);
  EXPECT_GT(f.flipped, 0);
}

TEST(ExplainScenes, SpecialisedPathsWithoutSpecularOrShadows) {
  // 01–03 have no specular term (the kSpecular = false path); 07 mixes directional lights.
  check_every_pixel("01-ambient.json", 48, 36);
  check_every_pixel("02-diffuse.json", 48, 36);
  check_every_pixel("05-all-terms.json", 48, 36);
  check_every_pixel("07-several-lights.json", 48, 36);
  check_every_pixel("validation/09-orthographic.json", 48, 36);
  check_every_pixel("validation/03-meshes.json", 64, 48);
}

// ---- the worked example of docs/model.md, term by term ----------------------------------------

Scene worked_example() {
  Scene s;
  test::one_ray_camera(s, {0, 0, 5}, {0, 0, -1});
  s.ambient = Color(1);
  s.background = Color(0.25, 0.5, 0.75);
  const int m = test::add_material(s, Color(0.5), 0.1, 0.6, 0.5, 10);
  test::add_plane(s, {0, 0, 0}, {0, 0, 1}, m);
  test::last_object(s).name = "ground";
  test::add_point_light(s, {3, 0, 4}).name = "key";
  return s;
}

TEST(ExplainPixel, WorkedExampleTermByTerm) {
  const Scene s = worked_example();
  const RenderPlan plan = compile(s, s.output);
  PixelExplanation e = explain_pixel(plan, 0, 0);
  add_names(e, s);
  ASSERT_EQ(e.samples.size(), 1u);
  const SampleExplanation& x = e.samples[0];
  ASSERT_TRUE(x.hit);
  EXPECT_EQ(x.object, 0);
  EXPECT_EQ(x.name, "ground");
  EXPECT_EQ(x.kind, "plane");
  EXPECT_DOUBLE_EQ(x.t, 5);
  EXPECT_FALSE(x.flipped);
  ASSERT_EQ(x.lights.size(), 1u);
  const LightExplanation& l = x.lights[0];
  EXPECT_EQ(l.name, "key");
  EXPECT_EQ(l.record.outcome, LightOutcome::lit);
  EXPECT_DOUBLE_EQ(l.record.d, 5);
  EXPECT_NEAR(l.record.L.x, 0.6, 1e-15);
  EXPECT_NEAR(l.record.L.z, 0.8, 1e-15);
  EXPECT_NEAR(l.record.n_dot_l, 0.8, 1e-15);
  EXPECT_NEAR(l.record.v_dot_r, 0.8, 1e-15);
  EXPECT_EQ(l.record.f_att, 1);
  EXPECT_TRUE(l.record.shadow_traced);
  EXPECT_EQ(l.occluder, -1);
  EXPECT_NEAR(x.terms.ambient.x, 0.05, 1e-15);
  EXPECT_NEAR(l.record.diffuse.x, 0.24, 1e-15);
  EXPECT_NEAR(l.record.specular.x, 0.0536870912, 1e-15);
  EXPECT_NEAR(x.value.x, 0.3436870912, 1e-15);
  EXPECT_EQ(e.value[0], static_cast<float>(x.value.x));
}

TEST(ExplainPixel, ShadowedNamesTheNearestOccluder) {
  Scene s = worked_example();
  const int m = test::add_material(s, Color(1), 0.1, 0.6, 0, 1);
  test::add_sphere(s, {1.5, 0, 2}, 0.5, m);  // on the segment from (0,0,0) to the light (3,0,4)
  test::last_object(s).name = "far";
  test::add_sphere(s, {0.6, 0, 0.8}, 0.25, m);  // nearer the point, also on the segment
  test::last_object(s).name = "near";
  const RenderPlan plan = compile(s, s.output);
  PixelExplanation e = explain_pixel(plan, 0, 0);
  add_names(e, s);
  const LightExplanation& l = e.samples[0].lights[0];
  EXPECT_EQ(l.record.outcome, LightOutcome::shadowed);
  EXPECT_EQ(l.occluder, 2);
  EXPECT_EQ(l.occluder_name, "near");
  EXPECT_NEAR(l.occluder_t, 0.75, 1e-12);  // the sphere of radius 0.25 centred 1 along the ray
  EXPECT_TRUE(same_bits(e.samples[0].value, e.samples[0].terms.ambient));
}

TEST(ExplainPixel, BehindOutOfRangeAndFaceForwarded) {
  Scene s = worked_example();
  s.lights.clear();
  test::add_point_light(s, {0, 3, -1});  // below the plane: behind the surface
  Light& w = test::add_point_light(s, {3, 0, 4});
  w.attenuation = Windowed{.radius = 2, .exponent = 2};  // d = 5 > r0
  test::add_directional_light(s, {0, 0, 1}, Color(0.5), false);  // travels +z: lights z < 0 only
  const RenderPlan plan = compile(s, s.output);
  const PixelExplanation e = explain_pixel(plan, 0, 0);
  const auto& lights = e.samples[0].lights;
  ASSERT_EQ(lights.size(), 3u);
  EXPECT_EQ(lights[0].record.outcome, LightOutcome::behind);
  EXPECT_FALSE(lights[0].record.f_att_known);
  EXPECT_EQ(lights[1].record.outcome, LightOutcome::out_of_range);
  EXPECT_EQ(lights[1].record.f_att, 0);
  EXPECT_FALSE(lights[1].record.shadow_traced);
  EXPECT_EQ(lights[2].record.outcome, LightOutcome::behind);
  EXPECT_TRUE(std::isinf(lights[2].record.d));

  // From below the plane the normal is turned; the directional light then lights it.
  Scene below = s;
  test::one_ray_camera(below, {0, 0, -5}, {0, 0, 1});
  const RenderPlan p2 = compile(below, below.output);
  const PixelExplanation b = explain_pixel(p2, 0, 0);
  const SampleExplanation& x = b.samples[0];
  EXPECT_TRUE(x.flipped);
  EXPECT_EQ(x.normal_before, Vec3(0, 0, 1));
  EXPECT_EQ(x.normal, Vec3(0, 0, -1));
  EXPECT_EQ(x.lights[0].record.outcome, LightOutcome::lit);
  EXPECT_EQ(x.lights[2].record.outcome, LightOutcome::lit);
  EXPECT_FALSE(x.lights[2].record.shadow_traced);  // "shadows": false
  const ImageLayers image = render(p2, {.threads = 1});
  EXPECT_TRUE(same_bits(b.value[0], image.color[0]));
}

TEST(ExplainPixel, BackgroundAndBounds) {
  Scene s = worked_example();
  test::one_ray_camera(s, {0, 0, 5}, {0, 0, 1});  // looking away from the plane
  const RenderPlan plan = compile(s, s.output);
  PixelExplanation e = explain_pixel(plan, 0, 0);
  add_names(e, s);
  ASSERT_FALSE(e.samples[0].hit);
  EXPECT_EQ(e.samples[0].object, -1);
  EXPECT_EQ(e.samples[0].kind, "background");
  EXPECT_EQ(e.value[1], 0.5f);
  EXPECT_THROW(explain_pixel(plan, 1, 0), std::out_of_range);
  EXPECT_THROW(explain_pixel(plan, 0, -1), std::out_of_range);
}

}  // namespace
}  // namespace phong
