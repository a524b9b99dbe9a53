// Comparison through OpenImageIO (ImageBufAlgo::compare, resize, color_map).
#include "image/compare.h"
#include "image/oiio_image_data.h"

#include <algorithm>
#include <cmath>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

namespace phong {

namespace OIIO = OIIO_NAMESPACE;

namespace {

// An RGB float ImageBuf of the first three channels, with masked-out pixels set to `fill`.
OIIO::ImageBuf rgb_buffer(const ImageData& im, std::span<const std::uint8_t> mask, float fill) {
  OIIO::ImageBuf buf(OIIO::ImageSpec(im.width, im.height, 3, OIIO::TypeDesc::FLOAT));
  std::vector<float> rgb(static_cast<std::size_t>(im.width) * static_cast<std::size_t>(im.height) * 3);
  for (std::size_t p = 0; p < rgb.size() / 3; ++p)
    for (std::size_t c = 0; c < 3; ++c) {
      const bool keep = mask.empty() || mask[p];
      const std::size_t src = p * static_cast<std::size_t>(im.channels) + std::min<std::size_t>(c, static_cast<std::size_t>(im.channels) - 1);
      rgb[p * 3 + c] = keep ? im.pixels[src] : fill;
    }
  buf.set_pixels(OIIO::ROI(0, im.width, 0, im.height, 0, 1, 0, 3), OIIO::TypeDesc::FLOAT, rgb.data());
  return buf;
}

}  // namespace

ErrorStats compare_images(const ImageData& a, const ImageData& b, std::span<const std::uint8_t> mask, double unit,
                          std::span<const double> thresholds) {
  // Masked-out pixels are 0 in both images, so they add no error; the statistics are then
  // rescaled from all pixels to the kept ones.
  const OIIO::ImageBuf ba = rgb_buffer(a, mask, 0.0f), bb = rgb_buffer(b, mask, 0.0f);
  ErrorStats stats;
  const auto total = static_cast<std::int64_t>(a.width) * a.height;
  stats.pixels = mask.empty() ? total : std::count(mask.begin(), mask.end(), std::uint8_t{1});
  if (stats.pixels == 0) return stats;
  const double fraction = static_cast<double>(total) / static_cast<double>(stats.pixels);
  const OIIO::ImageBufAlgo::CompareResults r = OIIO::ImageBufAlgo::compare(ba, bb, 0.0f, 0.0f);
  stats.mean = r.meanerror * fraction / unit;
  stats.rms = r.rms_error * std::sqrt(fraction) / unit;
  stats.max = r.maxerror / unit;
  stats.max_x = r.maxerror > 0 ? r.maxx : -1;
  stats.max_y = r.maxerror > 0 ? r.maxy : -1;
  stats.max_channel = r.maxerror > 0 ? r.maxc : -1;
  const double mse = r.rms_error * r.rms_error * fraction;
  stats.psnr = mse > 0 ? 10.0 * std::log10(1.0 / mse) : std::numeric_limits<double>::infinity();
  for (double t : thresholds) {
    const float fail = static_cast<float>(t * unit);
    const auto c = OIIO::ImageBufAlgo::compare(ba, bb, fail, fail);
    stats.over.push_back({t, static_cast<std::int64_t>(c.nfail)});
  }
  return stats;
}

ImageData box_downsample(const ImageData& image, int factor) {
  if (factor == 1) return image;
  OIIO::ImageBuf src(OIIO::ImageSpec(image.width, image.height, image.channels, OIIO::TypeDesc::FLOAT));
  src.set_pixels(OIIO::ROI::All(), OIIO::TypeDesc::FLOAT, image.pixels.data());
  // A box filter one coarse pixel wide weighs exactly the factor×factor fine pixels whose
  // centres fall inside the coarse pixel, equally.
  const OIIO::ROI roi(0, image.width / factor, 0, image.height / factor, 0, 1, 0, image.channels);
  OIIO::ImageBuf dst = OIIO::ImageBufAlgo::resize(src, "box", 1.0f, roi);
  return to_image_data(dst);
}

Diagnostics write_heatmap(const ImageData& a, const ImageData& b, std::span<const std::uint8_t> pixel_class,
                          std::span<const HeatmapClass> classes, double full_scale, const std::filesystem::path& path) {
  ImageLayers out;
  out.width = a.width;
  out.height = a.height;
  OIIO::ImageBuf diff(OIIO::ImageSpec(a.width, a.height, 1, OIIO::TypeDesc::FLOAT));
  const auto pixels = static_cast<std::size_t>(a.width) * static_cast<std::size_t>(a.height);
  std::vector<float> e(pixels);
  for (std::size_t p = 0; p < pixels; ++p) {
    float m = 0;
    for (std::size_t c = 0; c < 3; ++c)
      m = std::max(m, std::abs(a.pixels[p * static_cast<std::size_t>(a.channels) + c] -
                               b.pixels[p * static_cast<std::size_t>(b.channels) + c]));
    e[p] = static_cast<float>(std::min(1.0, m / full_scale));
  }
  diff.set_pixels(OIIO::ROI::All(), OIIO::TypeDesc::FLOAT, e.data());
  const OIIO::ImageBuf coloured = OIIO::ImageBufAlgo::color_map(diff, 0, "inferno");
  out.color.resize(pixels * 3);
  coloured.get_pixels(OIIO::ROI(0, a.width, 0, a.height, 0, 1, 0, 3), OIIO::TypeDesc::FLOAT, out.color.data());
  for (std::size_t p = 0; p < pixels; ++p) {
    const std::size_t k = pixel_class.empty() ? 0 : pixel_class[p];
    if (k == 0) continue;
    const HeatmapClass drawn = k <= classes.size() ? classes[k - 1] : HeatmapClass{};
    for (std::size_t c = 0; c < 3; ++c) out.color[p * 3 + c] = drawn.rgb[c];
  }
  // The colour map's values are display values already.
  return write_image(out, path, {.bits = 8, .display_encoded = true});
}

}  // namespace phong
