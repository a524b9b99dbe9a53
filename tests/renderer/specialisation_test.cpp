// Every compile-time skip gives the identical image: each scene is rendered through the
// generic path (kGeneric, every switch of CompileOptions off: every light, every term, every
// shadow ray walks the tree, every BVH item is looked up by kind) and through the fast paths
// (the default options, and each switch on alone), and
// every layer, id included, must be equal bit for bit. Each scene is first checked to take the
// specialisation it is named for, so a test cannot pass by comparing the generic path with
// itself.
#include <algorithm>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "renderer/render.h"
#include "renderer/simd.h"
#include "renderer/trace.h"
#include "scene_builder.h"

namespace phong {
namespace {

constexpr CompileOptions kGeneric{
    .specialise = false, .cull_lights = false, .occluder_hints = false, .one_kind_items = false, .ray_pairs = false,
    .ray_packets = false, .light_buffers = false, .shadow_packets = false, .avx2 = false, .triangle_lanes = false,
    .shade_lanes = false};

// The generic options but the shading in lanes, which needs AVX2: on the generic path's every
// branch (specialise off), with each shadow ray traced alone and no hints.
constexpr CompileOptions kLanesAlone{
    .specialise = false, .cull_lights = false, .occluder_hints = false, .one_kind_items = false, .ray_pairs = false,
    .ray_packets = false, .light_buffers = false, .shadow_packets = false, .avx2 = true, .triangle_lanes = false,
    .shade_lanes = true};

// The default options but one switch off: the packet walks compiled for SSE2 (avx2 off, which
// takes no lanes), and for AVX2 without lanes (triangle_lanes off: a ray at a time; shade_lanes
// off: each sample shaded alone).
CompileOptions defaults_but(bool CompileOptions::*off) {
  CompileOptions o;
  o.*off = false;
  return o;
}

// With every layer unless `layers` is false (the colour alone, which takes paths of its own).
ImageLayers render_with(const Scene& s, const CompileOptions& options, int threads = 2, bool layers = true) {
  return render(compile(s, s.output, options), {.threads = threads, .layers = layers});
}

// Bit for bit (so −0 against +0 counts, and a NaN would not compare equal to itself), with the
// first differing value named.
void expect_bits_equal(const FloatBuffer& generic, const FloatBuffer& specialised, const char* layer,
                       const std::string& what) {
  ASSERT_FALSE(generic.empty()) << layer << " layer not rendered";
  ASSERT_EQ(generic.size(), specialised.size()) << layer << ", " << what;
  if (std::memcmp(generic.data(), specialised.data(), generic.size() * sizeof(float)) == 0) return;
  std::size_t k = 0;
  while (std::memcmp(&generic[k], &specialised[k], sizeof(float)) == 0) ++k;
  ADD_FAILURE() << layer << " layer differs, " << what << ": value " << k << " is " << specialised[k]
                << ", the generic path gives " << generic[k];
}

// Which specialisation a scene must take under the default options (checked, so that the
// comparison is between two different shading paths).
struct Expect {
  bool specular = true, attenuation = true, shadows = true, cull_lights = false, one_kind = false,
       shadow_packets = false;
};

void expect_identical_to_generic(const Scene& s, const Expect& expect) {
  const RenderPlan generic_plan = compile(s, s.output, kGeneric);
  ASSERT_TRUE(generic_plan.features.specular && generic_plan.features.attenuation && generic_plan.features.shadows);
  ASSERT_FALSE(generic_plan.cull_lights);
  const RenderPlan plan = compile(s, s.output);
  ASSERT_EQ(plan.features.specular, expect.specular) << "the scene does not take the path under test";
  ASSERT_EQ(plan.features.attenuation, expect.attenuation) << "the scene does not take the path under test";
  ASSERT_EQ(plan.features.shadows, expect.shadows) << "the scene does not take the path under test";
  ASSERT_EQ(plan.cull_lights, expect.cull_lights) << "the scene does not take the path under test";
  ASSERT_EQ(plan.bvh_kind.has_value(), expect.one_kind) << "the scene does not take the path under test";
  ASSERT_EQ(plan.shadow_packets, expect.shadow_packets) << "the scene does not take the path under test";
  ASSERT_FALSE(generic_plan.bvh_kind.has_value());

  const ImageLayers generic = render(generic_plan, {.threads = 2, .layers = true});
  // The scene must show something of every layer, or equal layers prove little.
  ASSERT_TRUE(std::any_of(generic.id.begin(), generic.id.end(), [](float id) { return id >= 0; }));
  ASSERT_TRUE(std::any_of(generic.diffuse.begin(), generic.diffuse.end(), [](float v) { return v > 0; }));
  if (expect.specular) {
    ASSERT_TRUE(std::any_of(generic.specular.begin(), generic.specular.end(), [](float v) { return v > 0; }));
  }
  // The default options, and each switch on alone where the scene can take it (without windowed
  // lights, culling on or off is the same path, and without shadows hints are; with every
  // feature present, specialising alone picks the generic path itself, so that pair is not
  // compared).
  const bool specialised_shading = !(expect.specular && expect.attenuation && expect.shadows);
  ASSERT_TRUE(specialised_shading || expect.cull_lights || expect.shadows || expect.one_kind)
      << "the default options would take the generic path";
  std::vector<CompileOptions> specialised{CompileOptions{}};
  auto alone = [](bool CompileOptions::*on) {
    CompileOptions o = kGeneric;
    o.*on = true;
    return o;
  };
  if (specialised_shading) specialised.push_back(alone(&CompileOptions::specialise));
  if (expect.cull_lights) specialised.push_back(alone(&CompileOptions::cull_lights));
  if (expect.shadows) specialised.push_back(alone(&CompileOptions::occluder_hints));
  if (expect.one_kind) specialised.push_back(alone(&CompileOptions::one_kind_items));
  // Ray pairs and packets: camera rays are traced two or kPacketRays at a time for up to 4
  // samples a side (render.cpp).
  ASSERT_LE(plan.samples, 4) << "the scene's camera rays would not be traced in pairs";
  specialised.push_back(alone(&CompileOptions::ray_pairs));
  specialised.push_back(alone(&CompileOptions::ray_packets));
  const bool light_buffers =
      std::any_of(plan.lights.begin(), plan.lights.end(), [](const LightPlan& l) { return !l.cells.empty(); });
  ASSERT_EQ(light_buffers, expect.shadows) << "the scene does not take the path under test";
  if (light_buffers) specialised.push_back(alone(&CompileOptions::light_buffers));
  if (expect.shadow_packets) {
    specialised.push_back(alone(&CompileOptions::shadow_packets));
    ASSERT_TRUE(compile(s, s.output, specialised.back()).shadow_packets);
  }
  specialised.push_back(defaults_but(&CompileOptions::avx2));
  specialised.push_back(defaults_but(&CompileOptions::triangle_lanes));
  specialised.push_back(defaults_but(&CompileOptions::shade_lanes));
  // The shading in lanes, where the CPU has AVX2, alone and under the default options (with
  // the lights culled where they are).
  ASSERT_EQ(compile(s, s.output, kLanesAlone).shade_lanes, cpu_has_avx2());
  ASSERT_EQ(plan.shade_lanes, cpu_has_avx2()) << "the scene does not take the path under test";
  specialised.push_back(kLanesAlone);
  for (const CompileOptions& options : specialised) {
    const ImageLayers im = render_with(s, options);
    const std::string what = std::string("specialise ") + (options.specialise ? "on" : "off") + ", cull " +
                             (options.cull_lights ? "on" : "off") + ", hints " + (options.occluder_hints ? "on" : "off") +
                             ", one kind " + (options.one_kind_items ? "on" : "off") + ", ray pairs " +
                             (options.ray_pairs ? "on" : "off") + ", ray packets " +
                             (options.ray_packets ? "on" : "off") + ", light buffers " +
                             (options.light_buffers ? "on" : "off") + ", shadow packets " +
                             (options.shadow_packets ? "on" : "off") + ", triangle lanes " +
                             (options.triangle_lanes ? "on" : "off") + ", shading lanes " +
                             (options.shade_lanes ? "on" : "off") + ", AVX2 " + (options.avx2 ? "on" : "off");
    expect_bits_equal(generic.color, im.color, "color", what);
    expect_bits_equal(generic.color, render_with(s, options, 2, false).color, "color without layers", what);
    expect_bits_equal(generic.ambient, im.ambient, "ambient", what);
    expect_bits_equal(generic.diffuse, im.diffuse, "diffuse", what);
    expect_bits_equal(generic.specular, im.specular, "specular", what);
    expect_bits_equal(generic.normal, im.normal, "normal", what);
    expect_bits_equal(generic.depth, im.depth, "depth", what);
    expect_bits_equal(generic.id, im.id, "id", what);
  }
}

// A field of spheres on a plane (so the BVH's items are all spheres: Expect::one_kind), seen
// from above at an angle; `offset` moves the whole scene
// (camera and lights too) to large coordinates, where rounding of |P − c| is coarsest. Every
// light has `model`'s attenuation; windowed ones get `radius` and a random exponent.
Scene field(int lights, const Attenuation& model, bool shadows, double ks, Vec3 offset = Vec3(0), double radius = 1.2) {
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> u(-4, 4), c(0.2, 1);
  Scene s;
  s.output = {48, 32, 2};
  s.camera.position = offset + Vec3(0, 5, 8);
  s.camera.look_at = offset + Vec3(0, -1, 0);
  s.ambient = Color(0.1);
  const int floor = test::add_material(s, Color(0.7), 0.2, 0.7, ks * 0.5, 5);
  const int shiny = test::add_material(s, Color(0.9, 0.3, 0.2), 0.1, 0.6, ks, 60);
  test::add_plane(s, offset + Vec3(0, -1, 0), {0, 1, 0}, floor);
  for (int i = 0; i < 30; ++i) test::add_sphere(s, offset + Vec3(u(rng), -0.6, u(rng)), 0.4, shiny);
  for (int i = 0; i < lights; ++i) {
    Light& l = test::add_point_light(s, offset + Vec3(u(rng), 0.2 + 0.2 * c(rng), u(rng)), Color(c(rng), c(rng), c(rng)));
    l.shadows = shadows && i % 3 != 2;
    l.attenuation = model;
    const double exponent = 1 + 2 * c(rng);
    if (Windowed* w = std::get_if<Windowed>(&l.attenuation)) *w = {.radius = radius, .exponent = exponent};
  }
  return s;
}

TEST(Specialisation, NoSpecularAnywhereGivesTheGenericImage) {
  // Every ks = 0: the specular code is dropped; attenuation none: so is the attenuation code.
  expect_identical_to_generic(field(3, NoAttenuation{}, true, 0.0),
                              {.specular = false, .attenuation = false, .shadows = true, .one_kind = true});
}

TEST(Specialisation, NoSpecularWithAttenuationGivesTheGenericImage) {
  // Only the specular code dropped (pov_fade keeps the attenuation code).
  expect_identical_to_generic(field(3, PovFade{}, true, 0.0),
                              {.specular = false, .attenuation = true, .shadows = true, .one_kind = true});
}

TEST(Specialisation, NoAttenuationGivesTheGenericImage) {
  expect_identical_to_generic(field(3, NoAttenuation{}, true, 0.5),
                              {.specular = true, .attenuation = false, .shadows = true, .one_kind = true});
}

TEST(Specialisation, NoShadowsGiveTheGenericImage) {
  // No light casts shadows: the shadow code is dropped; inverse-square keeps attenuation.
  expect_identical_to_generic(field(3, InverseSquare{}, false, 0.5),
                              {.specular = true, .attenuation = true, .shadows = false, .one_kind = true});
}

TEST(Specialisation, NoAttenuationAndNoShadowsGiveTheGenericImage) {
  expect_identical_to_generic(field(3, NoAttenuation{}, false, 0.5),
                              {.specular = true, .attenuation = false, .shadows = false, .one_kind = true});
}

TEST(Specialisation, NothingButDiffuseGivesTheGenericImage) {
  // Every skip at once: no specular, no attenuation, no shadows.
  expect_identical_to_generic(field(3, NoAttenuation{}, false, 0.0),
                              {.specular = false, .attenuation = false, .shadows = false, .one_kind = true});
}

TEST(Specialisation, EveryAttenuationModelGivesTheGenericImage) {
  // Each model through the path without specular code (with specular, a scene that uses every
  // feature takes the generic path itself); windowed lights are culled too.
  for (const Attenuation& m : {Attenuation{InverseSquare{}}, Attenuation{Windowed{}}, Attenuation{PovFade{}}})
    expect_identical_to_generic(field(4, m, true, 0.0),
                                {.specular = false, .cull_lights = std::holds_alternative<Windowed>(m), .one_kind = true});
}

TEST(Specialisation, CulledWindowedLightsGiveTheGenericImage) {
  // Many small windowed lights mixed with unbounded ones (a directional and an
  // inverse-square light): culling must keep the sum's order and drop only zeros.
  Scene s = field(200, Windowed{}, true, 0.3);
  test::add_directional_light(s, {-1, -2, -1}, Color(0.2));
  Light& l = test::add_point_light(s, {0, 6, 0}, Color(3));
  l.attenuation = InverseSquare{};
  std::swap(s.lights.front(), s.lights.back());  // an unbounded light first, one last
  expect_identical_to_generic(s, {.cull_lights = true, .one_kind = true});
}

TEST(Specialisation, CulledWindowedLightsWithoutSpecularOrShadowsGiveTheGenericImage) {
  // Culling together with the other skips.
  expect_identical_to_generic(field(150, Windowed{}, false, 0.0),
                              {.specular = false, .attenuation = true, .shadows = false, .cull_lights = true, .one_kind = true});
}

TEST(Specialisation, CulledWindowedLightsAtLargeCoordinatesGiveTheGenericImage) {
  // Far from the origin |P − c| rounds coarsest relative to a small radius: the culling box's
  // padding must cover it.
  expect_identical_to_generic(field(120, Windowed{}, true, 0.3, Vec3(3e4, -2e4, 5e4), 0.9),
                              {.cull_lights = true, .one_kind = true});
}

// Shadows cast by meshes (several triangles to a BVH leaf), spheres and boxes, from point and
// directional lights, everything on: the hints are the only difference from the generic path.
Scene occluder_scene(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-3, 3), c(0.3, 1);
  Scene s = field(3, NoAttenuation{}, true, 0.3);
  s.lights.back().shadows = true;
  test::add_directional_light(s, {u(rng), -2, u(rng)}, Color(0.3));
  const int grey = test::add_material(s, Color(0.6), 0.1, 0.7, 0.2, 20);
  for (int m = 0; m < 4; ++m) {  // a bumpy 6×6 sheet of 72 triangles, hovering over the floor
    std::vector<Vec3> p;
    std::vector<glm::ivec3> f;
    const Vec3 corner(u(rng), 0.2 + c(rng), u(rng));
    for (int j = 0; j < 7; ++j)
      for (int i = 0; i < 7; ++i) p.push_back(corner + Vec3(0.25 * i, 0.1 * c(rng), 0.25 * j));
    for (int j = 0; j < 6; ++j)
      for (int i = 0; i < 6; ++i) {
        const int a = j * 7 + i;
        f.push_back({a, a + 7, a + 1});
        f.push_back({a + 1, a + 7, a + 8});
      }
    test::add_mesh(s, p, {}, f, grey);
  }
  for (int b = 0; b < 5; ++b) {
    const Vec3 lo(u(rng), -0.9, u(rng));
    test::add_box(s, lo, lo + Vec3(c(rng), c(rng), c(rng)), grey);
  }
  return s;
}

TEST(Specialisation, ItemsOfOneKindGiveTheGenericImage) {
  // Meshes alone over the floor (the plane is outside the BVH): every item a triangle, whose
  // slot indexes the triangles without bvh_prims; and a lone triangle beside them (still one
  // kind). The spheres of field() take the same path in every test above.
  Scene s = occluder_scene(7);
  std::erase_if(s.objects, [](const Object& o) {
    return std::holds_alternative<Sphere>(o.shape) || std::holds_alternative<Box>(o.shape);
  });
  test::add_triangle(s, {-2, -0.5, -2}, {-1, -0.2, -2}, {-2, 0.1, -1}, 0);
  expect_identical_to_generic(s, {.attenuation = false, .one_kind = true, .shadow_packets = true});
}

// Ray packets (camera rays in blocks of 4 rows × 4 rays of a tile, the rest in pairs) and the
// shadow rays traced ahead (CompileOptions::shadow_packets, on where every item is a triangle)
// give the generic image at every size and sample count: up to kRowRaysSide (4) samples a side
// a tile's rays are made ahead (in blocks of 4 rows × 4 rays at 1 and 2 samples a side, of one
// row of 16 at 3 and 4), above it each pixel's samples are traced alone and the shading traces
// its own shadow rays (ShadeScratch::shadowed null); at 37 × 23 the tiles' rows and columns
// leave rays outside whole blocks. Windowed lights that cull nothing (culling off) and
// a light that casts no shadows are among the lights.
TEST(Specialisation, PacketsGiveTheGenericImageAtEverySizeAndSampleCount) {
  Scene s = occluder_scene(11);
  std::erase_if(s.objects, [](const Object& o) {
    return std::holds_alternative<Sphere>(o.shape) || std::holds_alternative<Box>(o.shape);
  });
  s.lights[0].attenuation = Windowed{.radius = 30, .exponent = 2};
  s.lights[1].shadows = false;
  for (const auto& [width, height] : {std::pair{48, 32}, std::pair{37, 23}}) {
    for (const int samples : {1, 2, 3, 4, 5}) {
      SCOPED_TRACE(std::to_string(width) + "x" + std::to_string(height) + ", samples " + std::to_string(samples));
      s.output = {width, height, samples};
      CompileOptions shadow_packets = kGeneric, ray_packets = kGeneric;
      shadow_packets.shadow_packets = true;
      ray_packets.ray_packets = true;
      ASSERT_TRUE(compile(s, s.output, shadow_packets).shadow_packets);
      const ImageLayers generic = render_with(s, kGeneric);
      ASSERT_TRUE(std::any_of(generic.diffuse.begin(), generic.diffuse.end(), [](float v) { return v > 0; }));
      ASSERT_EQ(compile(s, s.output).triangle_lanes, cpu_has_avx2());
      const RenderPlan plan = compile(s, s.output);
      ASSERT_EQ(plan.shade_lanes, cpu_has_avx2());
      ASSERT_EQ(compile(s, s.output, kLanesAlone).shade_lanes, cpu_has_avx2());
      for (const CompileOptions& options : {shadow_packets, ray_packets, CompileOptions{},
                                            defaults_but(&CompileOptions::avx2),
                                            defaults_but(&CompileOptions::triangle_lanes),
                                            defaults_but(&CompileOptions::shade_lanes), kLanesAlone}) {
        const ImageLayers im = render_with(s, options);
        expect_bits_equal(generic.color, im.color, "color", "packets");
        expect_bits_equal(generic.color, render_with(s, options, 2, false).color, "color without layers", "packets");
        expect_bits_equal(generic.diffuse, im.diffuse, "diffuse", "packets");
        expect_bits_equal(generic.specular, im.specular, "specular", "packets");
        expect_bits_equal(generic.depth, im.depth, "depth", "packets");
        expect_bits_equal(generic.id, im.id, "id", "packets");
      }
    }
  }
}

// A shadow ray's own primitive (ShadowOrigin) is skipped by index on both item paths: a ray
// leaving a sphere's surface into it, which would meet the sphere's far side, and a ray
// leaving a mesh triangle through the mesh, which would meet the far triangles. Skipping must
// drop that primitive alone: the others still occlude. Images rarely show a missed skip (the
// distance tolerance hides most self-hits), so this asks occluded() directly.
TEST(Specialisation, ItemsOfOneKindSkipTheShadowRaysOwnPrimitive) {
  Scene spheres;
  test::add_material(spheres, Color(1), 0.1, 0.7, 0, 1);
  test::add_sphere(spheres, {0, 0, 0}, 1, 0);
  test::add_sphere(spheres, {5, 0, 0}, 1, 0);
  Scene mesh;
  test::add_material(mesh, Color(1), 0.1, 0.7, 0, 1);
  // Two parallel squares at x = 0 and x = 2, two triangles each.
  test::add_mesh(mesh, {{0, -1, -1}, {0, 1, -1}, {0, 1, 1}, {0, -1, 1}, {2, -1, -1}, {2, 1, -1}, {2, 1, 1}, {2, -1, 1}},
                 {}, {{0, 1, 2}, {0, 2, 3}, {4, 5, 6}, {4, 6, 7}}, 0);
  for (const bool one_kind : {true, false}) {
    SCOPED_TRACE(one_kind ? "one kind" : "several kinds");
    CompileOptions options;
    options.one_kind_items = one_kind;
    for (const Scene* s : {&spheres, &mesh}) {
      const RenderPlan plan = compile(*s, s->output, options);
      ASSERT_EQ(plan.bvh_kind.has_value(), one_kind);
      // From a point on the first sphere, along +x into it; or from just behind the first
      // square (as a rounded hit point may lie), through it: either way the own primitive lies
      // ahead, at t = 2 or t = 1e-6, and the others beyond.
      const Ray ray{s == &spheres ? Vec3(-1, 0, 0) : Vec3(-1e-6, 0.2, -0.5), {1, 0, 0}};
      const Hit own = closest_hit(plan, {ray.origin - ray.direction, ray.direction}, 0);
      ASSERT_TRUE(own.found());
      const ShadowOrigin self{own.kind, own.prim, true};
      EXPECT_TRUE(occluded(plan, ray, 1e-9, s == &spheres ? 2.5 : 1.5, {})) << "unskipped, the own primitive occludes";
      if (s == &spheres) {
        EXPECT_FALSE(occluded(plan, ray, 1e-9, 2.5, self)) << "the own sphere must be skipped";
        EXPECT_TRUE(occluded(plan, ray, 1e-9, 10, self)) << "the other sphere still occludes";
      } else {
        EXPECT_TRUE(occluded(plan, ray, 1e-9, 2.5, self)) << "the far square still occludes";
        EXPECT_FALSE(occluded(plan, ray, 1e-9, 1.5, self)) << "the own triangle must be skipped";
      }
    }
  }
}

TEST(Specialisation, OccluderHintsGiveTheGenericImage) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    expect_identical_to_generic(occluder_scene(seed), {.attenuation = false});
  }
}

// occluded() with a hint answers as the walk does, ray for ray: shadow rays from a grid of floor
// points toward each light (and random rays), with one hint per light carried from ray to ray,
// and hints left by another plan (stale places in this tree). The hints must answer some rays,
// or this would compare the walk with itself.
TEST(Specialisation, OccluderHintAnswersAsTheWalkDoes) {
  const Scene s = occluder_scene(4);
  const RenderPlan plan = compile(s, s.output);
  const RenderPlan other = compile(occluder_scene(5), s.output);
  std::mt19937_64 rng(6);
  std::uniform_real_distribution<double> u(-4, 4);
  std::uint64_t answered = 0, shadowed = 0, rays = 0;
  for (const Light& light : s.lights) {
    OccluderHint hint, stale, random_hint;
    // A stale hint: the place of an occluder in the other plan's tree.
    for (int k = 0; k < 200 && stale.at.node < 0; ++k) {
      const Vec3 q(u(rng), -1, u(rng));
      occluded(other, {q, glm::normalize(Vec3(0, 1, 0) + 0.3 * Vec3(u(rng), 0, u(rng)))}, 1e-9, 1e30, {}, &stale);
    }
    ASSERT_GE(stale.at.node, 0);
    for (int j = 0; j < 40; ++j)
      for (int i = 0; i < 40; ++i) {
        const Vec3 q(-4 + 0.2 * i, -1, -4 + 0.2 * j);
        const Vec3 to = light.type == LightType::point ? light.position - q : -light.direction;
        const double d = light.type == LightType::point ? glm::length(to) : 1e30;
        const Ray ray{q, glm::normalize(to)};
        const bool walk = occluded(plan, ray, 1e-9, d, {});
        OccluderHint from_stale = stale;
        ASSERT_EQ(occluded(plan, ray, 1e-9, d, {}, &hint), walk) << "(" << i << ", " << j << ")";
        ASSERT_EQ(occluded(plan, ray, 1e-9, d, {}, &from_stale), walk) << "stale hint, (" << i << ", " << j << ")";
        const Ray random{Vec3(u(rng), u(rng) / 4, u(rng)), glm::normalize(Vec3(u(rng), u(rng), u(rng)))};
        ASSERT_EQ(occluded(plan, random, 1e-9, 20, {}, &random_hint), occluded(plan, random, 1e-9, 20, {}));
        shadowed += walk;
        rays += 2;
      }
    answered += hint.answered;
  }
  EXPECT_GT(shadowed, 100u) << "too few shadow rays are occluded to test the hints";
  EXPECT_GT(answered, shadowed / 2) << "the hints answered " << answered << " of " << rays << " rays";
}

TEST(Specialisation, CullingRendersBitIdenticalForAnyThreadCount) {
  const Scene s = field(150, Windowed{}, true, 0.3);
  const ImageLayers one = render_with(s, {}, 1);
  EXPECT_EQ(one.color, render_with(s, {}, 3).color);
}

TEST(Specialisation, FeaturesReflectTheScene) {
  const RenderPlan a = compile(field(2, NoAttenuation{}, false, 0.0), {8, 8, 1});
  EXPECT_FALSE(a.features.specular);
  EXPECT_FALSE(a.features.attenuation);
  EXPECT_FALSE(a.features.shadows);
  EXPECT_FALSE(a.cull_lights);
  const RenderPlan b = compile(field(2, Windowed{}, true, 0.2), {8, 8, 1});
  EXPECT_TRUE(b.features.specular);
  EXPECT_TRUE(b.features.attenuation);
  EXPECT_TRUE(b.features.shadows);
  EXPECT_TRUE(b.cull_lights);
  EXPECT_TRUE(b.always_lit.empty());
  EXPECT_EQ(b.culled_lights.size(), 2u);
}

}  // namespace
}  // namespace phong
