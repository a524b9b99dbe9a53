// The pixel loop: tiles, threads, the N×N sample grid and the layer buffers.
#include "renderer/render.h"

#include <algorithm>
#include <atomic>
#include <functional>
#include <new>
#include <stdexcept>
#include <string>
#include <utility>

#include <glm/geometric.hpp>

#include "renderer/shading.h"
#include "renderer/worker_pool.h"

namespace phong {

namespace {

constexpr int kTileSize = 16;
// Up to this many samples a side (N), a block's rows of a tile's camera rays (RayBlock) are
// made before any is traced (at most 256 of them); beyond, each as it is traced.
constexpr int kRowRaysSide = 4;
// Camera and shadow rays are traced kPacketRays at a time, in blocks of a few rows of rays
// (RayBlock): 4 rows × 4 rays at one and at two samples a pixel (4 × 4 pixels, or 4 × 1 pixels'
// 2 × 2 samples, whose rays stay together through more of the tree than a row's 16: the meshes
// traced 6–13 % faster at N = 1), else one row of 16 rays (a pixel's samples are made
// together, so these are one pixel's 16 at N = 4; 4 rows × 4 rays there spanned 4 pixels'
// height and one sample row of each, and mesh-327k traced 16 % slower).
struct RayBlock {
  std::size_t row_rays;  // the rays of one row of pixels
  int rows;              // the block's rows, 1 or 4
  int column_bits;       // its rays a row are 2^column_bits (kPacketRays / rows: shifts, not divisions)
  int rows_made;         // the rows of a tile made at once (≤ 256 rays)

  std::size_t columns() const { return std::size_t{1} << column_bits; }
  // The index of ray r (0 … kPacketRays − 1, row by row) of the block whose first ray is `first`.
  std::size_t at(std::size_t first, int r) const {
    return first + static_cast<std::size_t>(r >> column_bits) * row_rays +
           (static_cast<std::size_t>(r) & (columns() - 1));
  }
  // Rows of `count` rays: block(first) for each whole block, and run(begin, end) for the
  // consecutive rays left over (the ends of a block's rows, and rows that make no block).
  template <class Block, class Run>
  void split(std::size_t count, Block&& block, Run&& run) const {
    const std::size_t all_rows = count / row_rays, height = static_cast<std::size_t>(rows);
    std::size_t row = 0;
    for (; row + height <= all_rows; row += height) {
      std::size_t c = 0;
      for (; c + columns() <= row_rays; c += columns()) block(row * row_rays + c);
      if (c < row_rays)
        for (std::size_t b = row; b < row + height; ++b) run(b * row_rays + c, (b + 1) * row_rays);
    }
    if (row * row_rays < count) run(row * row_rays, count);
  }
};

// The block for a tile x0 … x1−1 at N samples a side.
RayBlock ray_block(int x0, int x1, int n) {
  static_assert(kPacketRays == 16);
  const auto row_rays = static_cast<std::size_t>((x1 - x0) * n * n);
  if (n == 1) return {row_rays, 4, 2, kTileSize};
  if (n == 2) return {row_rays, 4, 2, 4};
  return {row_rays, 1, 4, 1};
}

// Replaces `hits` with the closest hit of each of `rays` (a few rows of a tile's), in order:
// block by block in one walk where plan.ray_packets and the block's signs agree
// (closest_hits_of_packet), else consecutive rays two at a time where plan.ray_pairs
// (closest_hits), else each alone; the same hits every way.
[[gnu::noinline]] void closest_hits_of_rows(const RenderPlan& plan, const std::vector<PrimaryRay>& rays,
                                            const RayBlock& block, std::vector<Hit>& hits) {
  hits.resize(rays.size());
  // Rays e … end−1 in pairs where plan.ray_pairs, else each alone.
  const auto pairs_or_single = [&](std::size_t e, std::size_t end) {
    if (plan.ray_pairs)
      for (; e + 1 < end; e += 2)
        closest_hits(plan, rays[e].ray, rays[e].test, rays[e + 1].ray, rays[e + 1].test, plan.epsilon, hits[e],
                     hits[e + 1]);
    for (; e < end; ++e) hits[e] = closest_hit(plan, rays[e].ray, rays[e].test, plan.epsilon);
  };
  if (!plan.ray_packets) {
    pairs_or_single(0, rays.size());
    return;
  }
  // Block by block, in one walk where the block's signs agree; the rest in pairs.
  block.split(
      rays.size(),
      [&](std::size_t first) {
        const Ray* packet_rays[kPacketRays];
        const RayBoxTest* tests[kPacketRays];
        Hit* packet_hits[kPacketRays];
        for (int r = 0; r < kPacketRays; ++r) {
          const std::size_t e = block.at(first, r);
          packet_rays[r] = &rays[e].ray;
          tests[r] = &rays[e].test;
          packet_hits[r] = &hits[e];
        }
        if (RayPacketBoxTest::same_signs(tests, kPacketRays)) {
          closest_hits_of_packet(plan, kPacketRays, packet_rays, tests, plan.epsilon, packet_hits);
          return;
        }
        for (int b = 0; b < block.rows; ++b) {
          const std::size_t begin = first + static_cast<std::size_t>(b) * block.row_rays;
          pairs_or_single(begin, begin + block.columns());
        }
      },
      pairs_or_single);
}

void store(FloatBuffer& buffer, std::size_t pixel, const Vec3& v) {
  const std::array<float, 3> f = as_stored(v);
  buffer[pixel * 3 + 0] = f[0];
  buffer[pixel * 3 + 1] = f[1];
  buffer[pixel * 3 + 2] = f[2];
}

class Renderer {
 public:
  Renderer(const RenderPlan& plan, const RenderSettings& settings, const PixelWindow& window, ImageLayers& out)
      : plan_(plan), settings_(settings), window_(window), out_(out), shade_(shade_function(plan)) {}

  int tiles() const {
    return ((window_.width() + kTileSize - 1) / kTileSize) * ((window_.height() + kTileSize - 1) / kTileSize);
  }

  // A render thread's own state: its shading's, and a few rows of a tile's camera rays.
  struct ThreadState {
    ShadeScratch shade;
    std::vector<double> fx;  // the tile's column_fractions
    std::vector<PrimaryRay> rays;
    std::vector<Hit> hits;  // of `rays`
    // Where plan.shadow_packets or plan.shade_lanes: the surface at each of `hits` found.
    std::vector<Surface> surfaces;
    // Where plan.shadow_packets: each light's shadow answer for each of `hits` (kNoShadowRay
    // where none was asked), ray by ray; one light's rays at a time.
    std::vector<std::uint8_t> shadowed;
    std::vector<ShadowRay> shadow_rays;
    std::vector<std::uint32_t> shadow_owners;  // the index in `rays` of each of shadow_rays
    std::vector<std::uint8_t> answers;         // of shadow_rays
    // Where plan.shade_lanes: a row's samples that hit, and their Terms, shaded ahead.
    std::vector<SampleToShade> to_shade;
    std::vector<std::uint32_t> shaded_at;  // of each of `hits` found: its place in `shaded`
    ShadedTerms shaded;
    explicit ThreadState(const RenderPlan& plan) : shade(plan) {
      if (plan.samples > kRowRaysSide) return;
      const RayBlock most = ray_block(0, kTileSize, plan.samples);  // a whole tile's width
      rays.reserve(most.row_rays * static_cast<std::size_t>(most.rows_made));
      hits.reserve(rays.capacity());
    }
  };

  // Tiles are kTileSize squares of the window, row by row from its top left.
  void render_tile(int tile, ThreadState& scratch) {
    const int tiles_x = (window_.width() + kTileSize - 1) / kTileSize;
    const int x0 = window_.x0 + (tile % tiles_x) * kTileSize, y0 = window_.y0 + (tile / tiles_x) * kTileSize;
    const int x1 = std::min(x0 + kTileSize, window_.x1), y1 = std::min(y0 + kTileSize, window_.y1);
    const int n = plan_.samples;
    if (n > kRowRaysSide) {  // a pixel's own samples are many enough to overlap
      for (int j = y0; j < y1; ++j)
        for (int i = x0; i < x1; ++i) {
          if (settings_.layers)
            render_pixel<true>(i, j, SampleTracer(plan_, i, j), scratch.shade);
          else
            render_pixel<false>(i, j, SampleTracer(plan_, i, j), scratch.shade);
        }
      return;
    }
    // The tile's rows, RayBlock::rows_made at a time: their camera rays first (PrimaryRay),
    // row by row, then their closest hits (and on meshes their shadow rays), then each pixel's
    // samples shaded; where plan.shade_lanes, a row's samples in lanes before its pixels.
    const RayBlock block = ray_block(x0, x1, n);
    const std::size_t lights = plan_.lights.size();
    column_fractions(plan_, x0, x1, scratch.fx);
    for (int j0 = y0; j0 < y1; j0 += block.rows_made) {
      const int j1 = std::min(j0 + block.rows_made, y1);
      scratch.rays.clear();
      for (int j = j0; j < j1; ++j) primary_rays_of_row(plan_, x0, x1, j, scratch.fx, scratch.rays);
      closest_hits_of_rows(plan_, scratch.rays, block, scratch.hits);
      if (plan_.shadow_packets) {
        surfaces_of_rays(scratch, 0, scratch.rays.size());
        shadows_of_rows(scratch, block);
      }
      if (plan_.shade_lanes) scratch.shaded_at.resize(scratch.rays.size());
      for (int j = j0; j < j1; ++j) {
        const std::size_t begin = static_cast<std::size_t>(j - j0) * block.row_rays;
        if (plan_.shade_lanes) {  // a row at a time, while its rays are in the nearest cache
          if (!plan_.shadow_packets) surfaces_of_rays(scratch, begin, begin + block.row_rays);
          shade_rays(scratch, begin, begin + block.row_rays);
          if (n == 1 && !settings_.layers) {
            colours_of_row(x0, x1, j, begin, scratch);
            continue;
          }
          pixels_of_row(x0, x1, j, begin, scratch, [&](std::size_t e) {
            return TracedSample{scratch.rays[e].ray, scratch.hits[e], &scratch.surfaces[e], nullptr, &scratch.shaded,
                                scratch.shaded_at[e]};
          });
        } else if (plan_.shadow_packets) {
          pixels_of_row(x0, x1, j, begin, scratch, [&](std::size_t e) {
            return TracedSample{scratch.rays[e].ray, scratch.hits[e], &scratch.surfaces[e],
                                &scratch.shadowed[e * lights]};
          });
        } else {
          pixels_of_row(x0, x1, j, begin, scratch,
                        [&](std::size_t e) { return TracedSample{scratch.rays[e].ray, scratch.hits[e]}; });
        }
      }
    }
  }

 private:
  // The surface at each hit of rays begin … end−1 of a few rows.
  void surfaces_of_rays(ThreadState& scratch, std::size_t begin, std::size_t end) const {
    scratch.surfaces.resize(scratch.rays.size());
    // Each made in its place (an assigned copy would be read back in wide loads: shadow_ray).
    for (std::size_t e = begin; e < end; ++e)
      if (scratch.hits[e].found())
        ::new (&scratch.surfaces[e]) Surface(surface_at(plan_, scratch.rays[e].ray, scratch.hits[e]));
  }

  // Every light's shadow answer at each hit of a few rows of rays, a light at a time: each
  // light's rays block by block, traced kPacketRays at a time (occluded_rays), exactly the rays
  // the shading would trace (shadow_ray).
  void shadows_of_rows(ThreadState& scratch, const RayBlock& block) const {
    const std::size_t count = scratch.rays.size(), lights = plan_.lights.size();
    scratch.shadowed.assign(count * lights, kNoShadowRay);
    for (std::size_t l = 0; l < lights; ++l) {
      const LightPlan& light = plan_.lights[l];
      if (!light.shadows) continue;
      scratch.shadow_rays.clear();
      scratch.shadow_owners.clear();
      const auto add = [&](std::size_t e) {
        if (!scratch.hits[e].found()) return;
        // Made where it is kept (a copy would be read back in wide loads: shadow_ray).
        if (shadow_ray(plan_, light, scratch.hits[e], scratch.surfaces[e], scratch.shadow_rays.emplace_back()))
          scratch.shadow_owners.push_back(static_cast<std::uint32_t>(e));
        else
          scratch.shadow_rays.pop_back();
      };
      block.split(
          count, [&](std::size_t first) { for (int r = 0; r < kPacketRays; ++r) add(block.at(first, r)); },
          [&](std::size_t begin, std::size_t end) { for (std::size_t e = begin; e < end; ++e) add(e); });
      scratch.answers.resize(scratch.shadow_rays.size());
      occluded_rays(plan_, scratch.shadow_rays, plan_.epsilon, light.cells.empty() ? nullptr : &light.cells,
                    scratch.answers.data());
      for (std::size_t k = 0; k < scratch.shadow_rays.size(); ++k)
        scratch.shadowed[scratch.shadow_owners[k] * lights + l] = scratch.answers[k];
    }
  }

  // The Terms of each hit of rays begin … end−1 of a few rows, four at a time in lanes
  // (shade_in_lanes), with the shadow answers traced ahead where plan.shadow_packets.
  void shade_rays(ThreadState& scratch, std::size_t begin, std::size_t end) const {
    const std::size_t lights = plan_.lights.size();
    scratch.to_shade.clear();
    for (std::size_t e = begin; e < end; ++e)
      if (scratch.hits[e].found()) {
        scratch.shaded_at[e] = static_cast<std::uint32_t>(scratch.to_shade.size());
        scratch.to_shade.push_back({&scratch.rays[e].ray, &scratch.hits[e], &scratch.surfaces[e],
                                    plan_.shadow_packets ? &scratch.shadowed[e * lights] : nullptr});
      }
    scratch.shaded.resize(scratch.to_shade.size());
    shade_in_lanes(plan_, scratch.to_shade.data(), scratch.to_shade.size(), scratch.shade, scratch.shaded);
  }

  // At one sample a pixel and without layers, the colours of pixels x0 … x1−1 of row j (their
  // rays from `begin`) straight from the row's shaded terms, by the operations render_pixel
  // makes (ambient + diffuse + specular, summed from 0, the mean of one sample), without its
  // per-sample loop and lambdas (sphere-plane traced 1.05–1.07× faster). The terms' rows are
  // found once (ShadedTerms::at for each pixel, re-reading them, made the loop slower than
  // render_pixel).
  void colours_of_row(int x0, int x1, int j, std::size_t begin, const ThreadState& scratch) {
    const std::size_t row = static_cast<std::size_t>(j - window_.y0) * static_cast<std::size_t>(window_.width());
    const double* t[9];  // term t[3a + c]: component c of ambient (a = 0), diffuse, specular
    for (int k = 0; k < 9; ++k) t[k] = scratch.shaded.term(k / 3, k % 3);
    for (int i = x0; i < x1; ++i) {
      const std::size_t e = begin + static_cast<std::size_t>(i - x0);
      Color value;
      if (scratch.hits[e].found()) {
        const std::size_t k = scratch.shaded_at[e];
        value = Color(t[0][k], t[1][k], t[2][k]) + Color(t[3][k], t[4][k], t[5][k]) + Color(t[6][k], t[7][k], t[8][k]);
      } else {
        value = plan_.background;
      }
      store(out_.color, row + static_cast<std::size_t>(i - window_.x0), pixel_mean(plan_, Color(0) + value));
    }
  }

  // The pixels x0 … x1−1 of row j, whose samples' rays start at `begin` in the thread's rays:
  // sample_at(e) is the TracedSample of ray e. Each path's own lambda and the layers' switch
  // are chosen once a row, not tested for each sample.
  template <class SampleAt>
  void pixels_of_row(int x0, int x1, int j, std::size_t begin, ThreadState& scratch, SampleAt&& sample_at) {
    const int n = plan_.samples;
    const auto row = [&]<bool kLayers>() {
      for (int i = x0; i < x1; ++i) {
        const std::size_t first = begin + static_cast<std::size_t>((i - x0) * n * n);
        render_pixel<kLayers>(
            i, j, [&](int k, int l) { return sample_at(first + static_cast<std::size_t>(l * n + k)); }, scratch.shade);
      }
    };
    if (settings_.layers)
      row.template operator()<true>();
    else
      row.template operator()<false>();
  }

  // sample_of(k, l): the TracedSample of sample (k, l) (sum_samples_of); kLayers: the render
  // fills every layer (settings_.layers), else the colour alone.
  template <bool kLayers, class SampleOf>
  void render_pixel(int i, int j, SampleOf&& sample_of, ShadeScratch& scratch) {
    const PixelSums sum = sum_samples_of<kLayers>(
        plan_, sample_of,
        [&](const TracedSample& sample, const Surface& s) {
          scratch.shadowed = sample.shadowed;
          return shade_(plan_, sample.ray, sample.hit, s, scratch);
        },
        [](int, int, const Ray&, const Hit&, const Surface*, const Terms*, const Color&) {});
    const auto pixel = static_cast<std::size_t>(j - window_.y0) * static_cast<std::size_t>(window_.width()) +
                       static_cast<std::size_t>(i - window_.x0);
    store(out_.color, pixel, pixel_mean(plan_, sum.color));
    if constexpr (!kLayers) return;
    store(out_.ambient, pixel, pixel_mean(plan_, sum.ambient));
    store(out_.diffuse, pixel, pixel_mean(plan_, sum.diffuse));
    store(out_.specular, pixel, pixel_mean(plan_, sum.specular));
    // The ray through the pixel centre: with one sample a pixel, that sample's ray and hit (its
    // fractions are the centre's, (i + 0.5)/W, to the bit), else traced here.
    const auto centre_layers = [&](const Ray& centre, const Hit& hit) {
      if (!hit.found()) {
        out_.id[pixel] = -1.0f;
        return;
      }
      const Surface s = surface_at(plan_, centre, hit);
      store(out_.normal, pixel, s.normal);
      out_.depth[pixel] = static_cast<float>(hit.t);
      out_.id[pixel] = static_cast<float>(s.object);
    };
    if (plan_.samples == 1) {
      const TracedSample sample = sample_of(0, 0);
      centre_layers(sample.ray, sample.hit);
      return;
    }
    const Ray centre = camera_ray(plan_.camera, (i + 0.5) / plan_.width, (j + 0.5) / plan_.height);
    centre_layers(centre, closest_hit(plan_, centre, plan_.epsilon));
  }

  const RenderPlan& plan_;
  const RenderSettings& settings_;
  const PixelWindow window_;  // the pixels rendered: the whole image, or the crop
  ImageLayers& out_;
  const ShadeFunction shade_;  // chosen once per render for the scene's features
};

}  // namespace

void column_fractions(const RenderPlan& plan, int x0, int x1, std::vector<double>& fx) {
  const int n = plan.samples;
  const double nw = static_cast<double>(n) * plan.width;
  fx.clear();
  for (int i = x0; i < x1; ++i)
    for (int k = 0; k < n; ++k) fx.push_back(sample_coordinate(n, i, k) / nw);
}

namespace {

// primary_rays_of_row with L's lanes (Lanes2 or Lanes4): sample (i, k, l) walks the row in
// order, each lane's fractions read from `fx` and `fy`; a last group's spare lanes repeat its
// first, and are dropped.
template <class L>
[[gnu::always_inline]] inline void primary_rays_in_lanes(const RenderPlan& plan, int x0, int x1, int j,
                                                         const double* fx, std::vector<PrimaryRay>& rays) {
  constexpr int kWidth = sizeof(L) / sizeof(double);
  const int n = plan.samples;
  const double nh = static_cast<double>(n) * plan.height;
  double fy[kRowRaysSide];
  for (int l = 0; l < n; ++l) fy[l] = sample_coordinate(n, j, l) / nh;
  int i = x0, k = 0, l = 0;
  const auto advance = [&] {
    if (++k < n) return;
    k = 0;
    if (++l < n) return;
    l = 0;
    ++i;
  };
  const int count = (x1 - x0) * n * n;
  for (int e = 0; e < count; e += kWidth) {
    double px[kWidth], py[kWidth];
    for (int w = 0; w < kWidth; ++w) {
      if (e + w < count) {
        px[w] = fx[(i - x0) * n + k];
        py[w] = fy[l];
        advance();
      } else {
        px[w] = px[0];
        py[w] = py[0];
      }
    }
    const CameraRaysOf<L> r = camera_rays(plan.camera, lanes_of<L>(px), lanes_of<L>(py));
    const L inverse[3] = {1.0 / r.direction[0], 1.0 / r.direction[1], 1.0 / r.direction[2]};
    for (int w = 0; w < kWidth && e + w < count; ++w)
      rays.emplace_back(r.at(w), Vec3{inverse[0][w], inverse[1][w], inverse[2][w]});
  }
}

[[gnu::noinline]] void primary_rays_sse2(const RenderPlan& plan, int x0, int x1, int j, const double* fx,
                                         std::vector<PrimaryRay>& rays) {
  primary_rays_in_lanes<Lanes2>(plan, x0, x1, j, fx, rays);
}
[[gnu::noinline, gnu::target("avx2")]] void primary_rays_avx2(const RenderPlan& plan, int x0, int x1, int j,
                                                              const double* fx, std::vector<PrimaryRay>& rays) {
  primary_rays_in_lanes<Lanes4>(plan, x0, x1, j, fx, rays);
}

}  // namespace

void primary_rays_of_row(const RenderPlan& plan, int x0, int x1, int j, const std::vector<double>& fx,
                         std::vector<PrimaryRay>& rays) {
  if (plan.samples > kRowRaysSide)
    throw std::invalid_argument("primary_rays_of_row: " + std::to_string(plan.samples) + " samples a side, at most " +
                                std::to_string(kRowRaysSide));
  if (fx.size() != static_cast<std::size_t>((x1 - x0) * plan.samples))
    throw std::invalid_argument("primary_rays_of_row: fx is not the column_fractions of these pixels");
  if (plan.avx2)
    primary_rays_avx2(plan, x0, x1, j, fx.data(), rays);
  else
    primary_rays_sse2(plan, x0, x1, j, fx.data(), rays);
}

ImageLayers render(const RenderPlan& plan, const RenderSettings& settings, ImageLayers recycled) {
  const PixelWindow window = settings.crop.value_or(PixelWindow{0, 0, plan.width, plan.height});
  if (!window.fits(plan.width, plan.height))
    throw std::invalid_argument("crop " + std::to_string(window.x0) + "," + std::to_string(window.y0) + "," +
                                std::to_string(window.x1) + "," + std::to_string(window.y1) + " is not a window of the " +
                                std::to_string(plan.width) + "x" + std::to_string(plan.height) + " image");
  ImageLayers out = std::move(recycled);  // assign() below keeps a buffer that is big enough
  out.width = window.width();
  out.height = window.height();
  out.x = window.x0;
  out.y = window.y0;
  out.full_width = plan.width;
  out.full_height = plan.height;
  const auto pixels = static_cast<std::size_t>(out.width) * static_cast<std::size_t>(out.height);
  out.color.assign(pixels * 3, 0.0f);
  if (settings.layers) {
    out.ambient.assign(pixels * 3, 0.0f);
    out.diffuse.assign(pixels * 3, 0.0f);
    out.specular.assign(pixels * 3, 0.0f);
    out.normal.assign(pixels * 3, 0.0f);
    out.depth.assign(pixels, 0.0f);
    out.id.assign(pixels, -1.0f);
  } else {
    // Freed: a recycled image's layers are not needed (`= {}` would keep their memory).
    for (FloatBuffer* layer : {&out.ambient, &out.diffuse, &out.specular, &out.normal, &out.depth, &out.id})
      *layer = FloatBuffer();
  }
  Renderer renderer(plan, settings, window, out);
  const int tiles = renderer.tiles();
  std::atomic<int> next{0}, done{0};
  const std::function<void()> work = [&] {
    Renderer::ThreadState scratch(plan);  // this thread's, for this render
    const auto stopped = [stop = settings.stop] { return stop != nullptr && stop->load(std::memory_order_relaxed); };
    for (int tile = next++; tile < tiles && !stopped(); tile = next++) {
      renderer.render_tile(tile, scratch);
      if (settings.tile_done) settings.tile_done(++done, tiles);
    }
  };
  if (settings.pool != nullptr) {
    settings.pool->run(work);
  } else {
    // No more threads than tiles (a tiny image at --threads 1024).
    WorkerPool(settings.threads > 0 ? std::min(settings.threads, std::max(tiles, 1)) : 0).run(work);
  }
  return out;
}

}  // namespace phong
