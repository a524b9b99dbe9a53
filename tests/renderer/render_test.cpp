// Whole-image properties of the renderer: pixel-centre mapping, row 0 at the top, sample
// grid averaging, determinism across thread counts, and the auxiliary layers.
#include <algorithm>
#include <atomic>
#include <bit>
#include <cstdint>
#include <cstring>
#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "renderer/render.h"
#include "scene_builder.h"

namespace phong {
namespace {

TEST(Camera, PixelCentreRayMatchesPovRayMapping) {
  // docs/model.md, "Camera rays and sampling" (POV-Ray's mapping, "POV-Ray 3.7 semantics",
  // Camera): pixel (i, j) of W×H goes through D + x0·R + y0·U with
  // x0 = (i+0.5)/W − 0.5, y0 = 0.5 − (j+0.5)/H. For a 4×2 image, pixel (0,0) has x0 = −0.375,
  // y0 = 0.25: a ray up and to the left.
  Camera cam;
  cam.position = {0, 0, 0};
  cam.look_at = {0, 0, -1};
  cam.fov = 90;  // |D| = 1/(2·tan 45°) = 0.5, |U| = 1, |R| = W/H = 2
  const CameraFrame f = make_camera_frame(cam, 4, 2);
  EXPECT_NEAR(glm::length(f.D), 0.5, 1e-15);
  EXPECT_NEAR(glm::length(f.R), 2.0, 1e-15);
  const Ray r = camera_ray(f, 0.5 / 4, 0.5 / 2);
  const Vec3 expected = glm::normalize(Vec3(-0.375 * 2, 0.25, -0.5));
  EXPECT_NEAR(r.direction.x, expected.x, 1e-15);
  EXPECT_NEAR(r.direction.y, expected.y, 1e-15);
  EXPECT_NEAR(r.direction.z, expected.z, 1e-15);
}

bool same_bits(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }
bool same_bits(const Vec3& a, const Vec3& b) {
  return same_bits(a.x, b.x) && same_bits(a.y, b.y) && same_bits(a.z, b.z);
}

// camera_ray() (render.h, camera_rays on one double) must be bit for bit glm's scalar form of
// docs/model.md's ray, o + normalize(D + x0·R + y0·U), and a row's rays made four at a time
// (AVX2) or two (primary_rays_of_row) each ray and slab constants made alone (PrimaryRay).
// Random cameras of both types, sizes, sample counts and row spans, some leaving spare lanes.
TEST(Camera, RaysMadeInLanesAreTheRaysMadeAlone) {
  std::mt19937 rng(20261224);
  std::uniform_real_distribution<double> coord(-50, 50), unit(0, 1);
  int rays = 0;
  for (int trial = 0; trial < 300; ++trial) {
    Scene s;
    s.camera.type = trial % 3 == 0 ? CameraType::orthographic : CameraType::perspective;
    s.camera.position = {coord(rng), coord(rng), coord(rng)};
    s.camera.look_at = s.camera.position + Vec3(coord(rng), coord(rng), coord(rng));
    s.camera.fov = 1 + 170 * unit(rng);
    s.camera.height = 0.01 + 100 * unit(rng);
    s.output = {1 + static_cast<int>(rng() % 97), 1 + static_cast<int>(rng() % 61), 1 + static_cast<int>(rng() % 4)};
    test::add_sphere(s, {0, 0, 0}, 1, test::add_material(s, Color(1), 1, 0, 0, 1));
    // Four at a time where the CPU has AVX2 (plan.avx2), two in every third trial and without.
    const RenderPlan plan = compile(s, s.output, {.avx2 = trial % 3 != 1});
    const int x0 = static_cast<int>(rng() % static_cast<unsigned>(plan.width));
    const int x1 = x0 + 1 + static_cast<int>(rng() % static_cast<unsigned>(plan.width - x0));
    const int j = static_cast<int>(rng() % static_cast<unsigned>(plan.height));
    std::vector<double> fx;
    column_fractions(plan, x0, x1, fx);
    std::vector<PrimaryRay> row{PrimaryRay(plan, 0, 0, 0, 0)};  // appended to: this one stays first
    primary_rays_of_row(plan, x0, x1, j, fx, row);
    row.erase(row.begin());
    const int n = plan.samples;
    ASSERT_EQ(row.size(), static_cast<std::size_t>((x1 - x0) * n * n));
    std::size_t e = 0;
    for (int i = x0; i < x1; ++i)
      for (int l = 0; l < n; ++l)
        for (int k = 0; k < n; ++k, ++e, ++rays) {
          const PrimaryRay alone(plan, i, j, k, l);
          const PrimaryRay& paired = row[e];
          ASSERT_TRUE(same_bits(paired.ray.origin, alone.ray.origin) &&
                      same_bits(paired.ray.direction, alone.ray.direction))
              << "trial " << trial << " sample " << i << "," << j << "," << k << "," << l;
          for (int lane = 0; lane < 2; ++lane) {
            ASSERT_TRUE(same_bits(paired.test.inv_xy[lane], alone.test.inv_xy[lane]));
            ASSERT_EQ(paired.test.neg_xy[lane], alone.test.neg_xy[lane]);
          }
          ASSERT_TRUE(same_bits(paired.test.inv_z, alone.test.inv_z));
          ASSERT_EQ(std::vector<int>(alone.test.dir_neg, alone.test.dir_neg + 3),
                    std::vector<int>(paired.test.dir_neg, paired.test.dir_neg + 3));
          // The scalar form, with glm's own vector operations.
          const SamplePosition p = sample_position(plan, i, j, k, l);
          const double sx = p.fx - 0.5, sy = 0.5 - p.fy;
          const CameraFrame& c = plan.camera;
          const Ray scalar = c.orthographic
                                 ? Ray{c.origin + sx * c.R + sy * c.U, glm::normalize(c.D)}
                                 : Ray{c.origin, glm::normalize(c.D + sx * c.R + sy * c.U)};
          ASSERT_TRUE(same_bits(alone.ray.origin, scalar.origin) && same_bits(alone.ray.direction, scalar.direction))
              << "trial " << trial;
          ASSERT_TRUE(same_bits(alone.test.inv_z, 1.0 / scalar.direction.z));
        }
  }
  EXPECT_GT(rays, 10000);
}

// primary_rays_of_row makes rows ahead for up to 4 samples a side, as render() does (its
// stack holds a row's sample fractions), and takes only the fractions of the pixels it is
// given: beyond, an error, never a write past its arrays.
TEST(Camera, RowsOfRaysRefuseMoreSamplesThanTheyHold) {
  Scene s;
  test::add_sphere(s, {0, 0, 0}, 1, test::add_material(s, Color(1), 1, 0, 0, 1));
  s.output = {8, 6, 5};
  const RenderPlan five = compile(s, s.output);
  std::vector<double> fx;
  column_fractions(five, 0, 8, fx);
  std::vector<PrimaryRay> row;
  EXPECT_THROW(primary_rays_of_row(five, 0, 8, 0, fx, row), std::invalid_argument);
  s.output = {8, 6, 4};
  const RenderPlan four = compile(s, s.output);
  column_fractions(four, 0, 8, fx);
  EXPECT_THROW(primary_rays_of_row(four, 0, 4, 0, fx, row), std::invalid_argument);  // fx of 8 pixels
  EXPECT_TRUE(row.empty());
  primary_rays_of_row(four, 0, 8, 0, fx, row);
  EXPECT_EQ(row.size(), 8u * 16u);
}

// A scene whose upper half-space is a bright plane seen from below... simpler: an
// orthographic view of a plane whose top half is covered by a box in front.
Scene two_band_scene(int w, int h, int samples) {
  Scene s;
  s.camera.type = CameraType::orthographic;
  s.camera.position = {0, 0, 5};
  s.camera.look_at = {0, 0, 0};
  s.camera.height = 2;
  s.output = {w, h, samples};
  s.ambient = Color(1);
  const int dark = test::add_material(s, Color(0.25), 1, 0, 0, 1);
  const int bright = test::add_material(s, Color(1), 1, 0, 0, 1);
  test::add_plane(s, {0, 0, 0}, {0, 0, 1}, dark);
  // Covers y ∈ [0.3, 10]: the top 0.35 of the view's height 2 (y ∈ [−1, 1]).
  test::add_box(s, {-10, 0.3, 0.5}, {10, 10, 1}, bright);
  return s;
}

TEST(Render, RowZeroIsTheTopOfTheImage) {
  const ImageLayers im = test::render_layers(two_band_scene(4, 4, 1));
  // Row 0 has centre y = 1 − 0.25 = 0.75 (inside the box): bright. Row 3: y = −0.75: dark.
  EXPECT_FLOAT_EQ(im.color[0], 1.0f);
  EXPECT_FLOAT_EQ(im.color[3 * 4 * 3], 0.25f);
}

TEST(Render, SamplesAverageAnNByNGrid) {
  // 1 pixel covering y ∈ [−1, 1]; with N = 4 the sample rows sit at y = 1 − (l+0.5)/2:
  // 0.75, 0.25, −0.25, −0.75. One of four rows (0.75) is inside the box (y ≥ 0.3):
  // mean = (1 + 3·0.25)/4 = 0.4375.
  const ImageLayers im = test::render_layers(two_band_scene(1, 1, 4));
  EXPECT_FLOAT_EQ(im.color[0], 0.4375f);
}

// The two bands at 61×37 (not a multiple of the 16-pixel tiles) lit by a point light, with a
// specular sphere: every term varies across the image.
Scene lit_two_band_scene(int samples) {
  Scene s = two_band_scene(61, 37, samples);
  test::add_point_light(s, {1, 2, 3});
  s.materials[0].kd = 0.5;
  s.materials[0].ks = 0.3;
  test::add_sphere(s, {0.2, -0.3, 1}, 0.4, 1);
  return s;
}

TEST(Render, BitIdenticalForAnyThreadCount) {
  const Scene s = lit_two_band_scene(3);
  const ImageLayers one = test::render_layers(s, 1);
  for (int threads : {2, 3, 8}) {
    const ImageLayers many = test::render_layers(s, threads);
    EXPECT_EQ(one.color, many.color) << threads << " threads";
    EXPECT_EQ(one.specular, many.specular) << threads << " threads";
  }
}

// A batch renders into the image it wrote last (render()'s `recycled`): whatever that image
// held (another scene, size, crop, layers or not, garbage in every buffer), the result is the
// fresh render's in every layer, and layers left off are empty.
TEST(Render, RecycledBuffersGiveTheFreshImage) {
  // A sphere against the background: misses too, whose normal and depth no ray writes.
  Scene s;
  s.camera.position = {0, 0, 5};
  s.camera.look_at = {0, 0, 0};
  s.output = {40, 30, 2};
  test::add_sphere(s, {0, 0, 0}, 1, test::add_material(s, Color(0.8), 0.2, 0.6, 0.4, 10));
  test::add_point_light(s, {2, 3, 4});
  const RenderPlan plan = compile(s, s.output);
  ASSERT_EQ(render(plan, {.threads = 1, .layers = true}).id[0], -1.0f) << "the corner must be a miss";
  for (const bool layers : {true, false}) {
    const ImageLayers fresh = render(plan, {.threads = 2, .layers = layers});
    for (const int old_side : {5, 61, 200}) {
      Scene other = lit_two_band_scene(1);
      other.output.width = other.output.height = old_side;
      ImageLayers old = render(compile(other, other.output), {.threads = 1, .layers = true,
                                                              .crop = PixelWindow{1, 1, old_side, old_side}});
      for (FloatBuffer* b : {&old.color, &old.ambient, &old.diffuse, &old.specular, &old.normal, &old.depth, &old.id})
        std::fill(b->begin(), b->end(), 7.5f);  // nothing of this may survive
      const ImageLayers again = render(plan, {.threads = 3, .layers = layers}, std::move(old));
      EXPECT_EQ(again.width, fresh.width);
      EXPECT_EQ(again.height, fresh.height);
      EXPECT_EQ(again.x, 0);
      EXPECT_EQ(again.y, 0);
      EXPECT_EQ(again.display_width(), fresh.display_width());
      EXPECT_EQ(again.color, fresh.color) << old_side;
      EXPECT_EQ(again.ambient, fresh.ambient) << old_side;
      EXPECT_EQ(again.diffuse, fresh.diffuse) << old_side;
      EXPECT_EQ(again.specular, fresh.specular) << old_side;
      EXPECT_EQ(again.normal, fresh.normal) << old_side;
      EXPECT_EQ(again.depth, fresh.depth) << old_side;
      EXPECT_EQ(again.id, fresh.id) << old_side;
      EXPECT_EQ(again.has_layers(), layers);
    }
  }
}

// A --crop is the whole render's pixels in that window, bit for bit, in every layer (no pixel
// depends on another), and knows its place: data window origin and the whole image's size.
TEST(Render, CropIsTheWholeRenderInItsWindowBitForBit) {
  const Scene s = lit_two_band_scene(2);
  const RenderPlan plan = compile(s, s.output);
  const ImageLayers whole = render(plan, {.threads = 2, .layers = true});
  // Windows not aligned to the 16-pixel tiles, one pixel, a full row, the whole image.
  for (const PixelWindow w : {PixelWindow{5, 3, 40, 30}, PixelWindow{60, 36, 61, 37}, PixelWindow{0, 17, 61, 18},
                              PixelWindow{0, 0, 61, 37}}) {
    const ImageLayers crop = render(plan, {.threads = 3, .layers = true, .crop = w});
    ASSERT_EQ(crop.width, w.width());
    ASSERT_EQ(crop.height, w.height());
    EXPECT_EQ(crop.x, w.x0);
    EXPECT_EQ(crop.y, w.y0);
    EXPECT_EQ(crop.display_width(), 61);
    EXPECT_EQ(crop.display_height(), 37);
    const auto same = [&](const FloatBuffer& a, const FloatBuffer& b, int n, const char* name) {
      for (int j = 0; j < crop.height; ++j)
        for (int i = 0; i < crop.width; ++i)
          for (int c = 0; c < n; ++c) {
            const auto from = (static_cast<std::size_t>(j + w.y0) * 61 + static_cast<std::size_t>(i + w.x0)) * n + c;
            const auto to = (static_cast<std::size_t>(j) * static_cast<std::size_t>(crop.width) + i) * n + c;
            ASSERT_EQ(a[from], b[to]) << name << " at (" << i + w.x0 << ", " << j + w.y0 << ")";
          }
    };
    same(whole.color, crop.color, 3, "color");
    same(whole.ambient, crop.ambient, 3, "ambient");
    same(whole.specular, crop.specular, 3, "specular");
    same(whole.normal, crop.normal, 3, "normal");
    same(whole.depth, crop.depth, 1, "depth");
    same(whole.id, crop.id, 1, "id");
  }
}

TEST(Render, CropOutsideTheImageOrEmptyIsRefused) {
  const Scene s = two_band_scene(20, 10, 1);
  const RenderPlan plan = compile(s, s.output);
  for (const PixelWindow w : {PixelWindow{0, 0, 21, 10}, PixelWindow{-1, 0, 5, 5}, PixelWindow{3, 3, 3, 5},
                              PixelWindow{0, 0, 20, 11}})
    EXPECT_THROW(render(plan, {.threads = 1, .crop = w}), std::invalid_argument);
}

// The progress callback sees every tile once, ending at the total: 16-pixel tiles of the
// window, so a 61×37 image has 4×3 and a 20×20 crop of it 2×2.
TEST(Render, TileProgressCountsEveryTileOfTheWindow) {
  const Scene s = two_band_scene(61, 37, 1);
  const RenderPlan plan = compile(s, s.output);
  for (const auto& [crop, expected] : {std::pair{std::optional<PixelWindow>{}, 12},
                                       std::pair{std::optional<PixelWindow>{PixelWindow{10, 10, 30, 30}}, 4}}) {
    std::atomic<int> calls{0}, last_total{0}, max_done{0};
    render(plan, {.threads = 3, .crop = crop, .tile_done = [&](int done, int total) {
                    ++calls;
                    last_total = total;
                    int m = max_done;
                    while (done > m && !max_done.compare_exchange_weak(m, done)) {
                    }
                  }});
    EXPECT_EQ(calls, expected);
    EXPECT_EQ(last_total, expected);
    EXPECT_EQ(max_done, expected);
  }
}

TEST(Render, IdNormalAndDepthLayersDescribeTheCentreRay) {
  Scene s = two_band_scene(1, 2, 1);
  s.background = {0.5, 0.5, 0.5};
  s.objects.erase(s.objects.begin());  // the plane: the box is object 0 now
  const ImageLayers im = test::render_layers(s);
  // Top pixel (centre y = 0.5): the box face z = 1, 4 units from the camera at z = 5.
  EXPECT_EQ(im.id[0], 0.0f);
  EXPECT_FLOAT_EQ(im.depth[0], 4.0f);
  EXPECT_FLOAT_EQ(im.normal[2], 1.0f);
  // Bottom pixel (y = −0.5): nothing there: background colour, id −1, depth 0.
  EXPECT_EQ(im.id[1], -1.0f);
  EXPECT_EQ(im.depth[1], 0.0f);
  EXPECT_FLOAT_EQ(im.color[3], 0.5f);
}

// With one sample a pixel the normal, depth and id layers reuse the sample's ray and hit
// (render.cpp); they must be what the pixel centre's own ray gives, traced alone: a field of
// spheres, boxes and triangles on a plane, an odd size (a row's last ray has no partner), a
// perspective and an orthographic camera, every pixel bit for bit.
TEST(Render, CentreLayersAtOneSampleAreThePixelCentresRays) {
  std::mt19937 rng(1224);
  std::uniform_real_distribution<double> u(-3, 3), r(0.2, 0.8);
  for (const CameraType type : {CameraType::perspective, CameraType::orthographic}) {
    Scene s;
    s.output = {37, 23, 1};
    s.camera.type = type;
    s.camera.position = {1, 4, 7};
    s.camera.look_at = {0, 0, 0};
    s.camera.height = 8;
    const int m = test::add_material(s, Color(0.8), 0.2, 0.7, 0.3, 20);
    test::add_plane(s, {0, -1, 0}, {0, 1, 0}, m);
    for (int k = 0; k < 12; ++k) {
      const Vec3 c(u(rng), r(rng) - 1, u(rng));
      if (k % 3 == 0) test::add_sphere(s, c, r(rng), m);
      else if (k % 3 == 1) test::add_box(s, c, c + Vec3(r(rng)), m);
      else test::add_triangle(s, c, c + Vec3(r(rng), 0, 0), c + Vec3(0, r(rng), r(rng)), m);
    }
    test::add_point_light(s, {2, 6, 3});
    const RenderPlan plan = compile(s, s.output);
    const ImageLayers im = render(plan, {.threads = 2, .layers = true});
    int hits = 0;
    for (int j = 0; j < plan.height; ++j)
      for (int i = 0; i < plan.width; ++i) {
        const std::size_t p = static_cast<std::size_t>(j) * static_cast<std::size_t>(plan.width) + static_cast<std::size_t>(i);
        const Ray centre = camera_ray(plan.camera, (i + 0.5) / plan.width, (j + 0.5) / plan.height);
        const Hit hit = closest_hit(plan, centre, plan.epsilon);
        float normal[3] = {0, 0, 0}, depth = 0, id = -1;
        if (hit.found()) {
          const Surface surface = surface_at(plan, centre, hit);
          const std::array<float, 3> n = as_stored(surface.normal);
          std::copy(n.begin(), n.end(), normal);
          depth = static_cast<float>(hit.t);
          id = static_cast<float>(surface.object);
          ++hits;
        }
        ASSERT_EQ(std::memcmp(&im.normal[3 * p], normal, sizeof normal), 0) << i << "," << j;
        ASSERT_EQ(std::memcmp(&im.depth[p], &depth, sizeof depth), 0) << i << "," << j;
        ASSERT_EQ(std::memcmp(&im.id[p], &id, sizeof id), 0) << i << "," << j;
      }
    EXPECT_GT(hits, plan.width * plan.height / 2);
  }
}

}  // namespace
}  // namespace phong
