// Comparison through OpenImageIO (ImageBufAlgo::compare, resize, color_map, and the drawing
// functions for the heatmap's legend).
#include "image/compare.h"
#include "image/oiio_image_data.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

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

// OIIO's named colour maps hold linear values (its "inferno" at ½ is 0.50, 0.04, 0.09: the
// sRGB decoding of matplotlib's #bc3754), so they are sRGB-encoded here for the 8-bit PNG,
// whose other colours (the classes', the legend's) are display values already.
float srgb_encoded(float v) {
  v = std::clamp(v, 0.0f, 1.0f);
  return v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1.0f / 2.4f) - 0.055f;
}

// Values in [0, 1] (w × h) through "inferno", as display-encoded RGB.
std::vector<float> colour_mapped(const std::vector<float>& values, int w, int h) {
  OIIO::ImageBuf v(OIIO::ImageSpec(w, h, 1, OIIO::TypeDesc::FLOAT));
  v.set_pixels(OIIO::ROI::All(), OIIO::TypeDesc::FLOAT, values.data());
  const OIIO::ImageBuf coloured = OIIO::ImageBufAlgo::color_map(v, 0, "inferno");
  std::vector<float> rgb(values.size() * 3);
  coloured.get_pixels(OIIO::ROI(0, w, 0, h, 0, 1, 0, 3), OIIO::TypeDesc::FLOAT, rgb.data());
  for (float& c : rgb) c = srgb_encoded(c);
  return rgb;
}

// The legend strip below the heatmap: the colour ramp from 0 to full scale with a tick at
// every quarter, then a swatch and its label for each class the image shows. It is drawn
// only where the image is wide enough for its labels (the reports give the same legend in
// words); without the font, swatches and ramp are drawn unlabelled.
constexpr int kLegendMinWidth = 96;
constexpr const char* kLegendFont = "DejaVuSans";  // Debian 12: fonts-dejavu-core, found under /usr/share/fonts
constexpr float kLegendPaper[3] = {0.94f, 0.94f, 0.94f}, kLegendInk[3] = {0.1f, 0.1f, 0.1f},
                kLegendRule[3] = {0.4f, 0.4f, 0.4f};
constexpr const char* kRampLow = "0";
constexpr const char* kRampHigh = ">= full scale";  // ASCII (see ascii() below)

struct Legend {
  int height = 0;  // of the strip; 0: none
  int font = 0, pad = 0, tick = 0;
  bool text = false;  // the font was found
  int ramp_y = 0, labels_y = 0;  // strip coordinates: the ramp's top, the ramp labels' baseline
  std::vector<std::array<int, 3>> swatches;  // x, y (top) and label x of each class
};

// OIIO 2.4's render_text draws the bytes of a UTF-8 sequence as separate (wrong) glyphs.
std::string ascii(const std::string& s) {
  std::string out;
  for (char c : s)
    if (static_cast<unsigned char>(c) < 0x80) out += c;
    else if ((static_cast<unsigned char>(c) & 0xC0) == 0xC0) out += '?';  // one per multi-byte character
  return out;
}

int text_width(const std::string& text, int font) {
  const OIIO::ROI r = OIIO::ImageBufAlgo::text_size(text, font, kLegendFont);
  return r.defined() ? r.width() : 0;
}

Legend layout_legend(int width, const std::vector<const HeatmapClass*>& classes) {
  Legend l;
  if (width < kLegendMinWidth) return l;
  l.font = std::clamp(width / 14, 10, 14);
  l.pad = std::max(3, l.font / 3);
  l.tick = l.pad;
  l.text = OIIO::ImageBufAlgo::text_size(kRampLow, l.font, kLegendFont).defined();
  l.ramp_y = 1 + l.pad;  // below a one-pixel rule
  int y = l.ramp_y + l.font + l.tick;
  if (l.text) {
    l.labels_y = y + l.font;  // baseline: a line of text below the ticks
    y += l.font + l.font / 3;
  }
  y += l.pad;
  int x = l.pad;
  for (const HeatmapClass* c : classes) {
    const int label = l.text ? text_width(ascii(c->label), l.font) : 0;
    const int item = l.font + (label > 0 ? l.pad + label : 0);
    if (x > l.pad && x + item > width - l.pad) {
      x = l.pad;
      y += l.font + l.pad;
    }
    l.swatches.push_back({x, y, x + l.font + l.pad});
    x += item + 2 * l.pad;
  }
  if (!classes.empty()) y += l.font + l.pad;
  l.height = y;
  return l;
}

void draw_legend(OIIO::ImageBuf& canvas, int top, const Legend& l, const std::vector<const HeatmapClass*>& classes) {
  const int w = canvas.spec().width;
  namespace IBA = OIIO::ImageBufAlgo;
  IBA::fill(canvas, kLegendPaper, OIIO::ROI(0, w, top, top + l.height, 0, 1, 0, 3));
  IBA::render_line(canvas, 0, top, w - 1, top, kLegendRule);
  // The ramp: one colour-mapped row, repeated.
  const int x0 = l.pad, ramp_w = w - 2 * l.pad, y0 = top + l.ramp_y;
  std::vector<float> ramp(static_cast<std::size_t>(ramp_w) * static_cast<std::size_t>(l.font));
  for (int y = 0; y < l.font; ++y)
    for (int x = 0; x < ramp_w; ++x)
      ramp[static_cast<std::size_t>(y) * static_cast<std::size_t>(ramp_w) + static_cast<std::size_t>(x)] =
          static_cast<float>(x) / static_cast<float>(ramp_w - 1);
  const std::vector<float> rgb = colour_mapped(ramp, ramp_w, l.font);
  canvas.set_pixels(OIIO::ROI(x0, x0 + ramp_w, y0, y0 + l.font, 0, 1, 0, 3), OIIO::TypeDesc::FLOAT, rgb.data());
  IBA::render_box(canvas, x0 - 1, y0 - 1, x0 + ramp_w, y0 + l.font, kLegendRule);
  for (int q = 0; q <= 4; ++q) {
    const int x = x0 + (q * (ramp_w - 1) + 2) / 4;
    IBA::render_line(canvas, x, y0 + l.font, x, y0 + l.font + l.tick - 1, kLegendInk);
  }
  if (l.text) {
    IBA::render_text(canvas, x0, top + l.labels_y, kRampLow, l.font, kLegendFont, kLegendInk);
    IBA::render_text(canvas, x0 + ramp_w, top + l.labels_y, kRampHigh, l.font, kLegendFont, kLegendInk,
                     IBA::TextAlignX::Right);
  }
  for (std::size_t k = 0; k < classes.size(); ++k) {
    const auto [x, y, label_x] = l.swatches[k];
    IBA::render_box(canvas, x, top + y, x + l.font - 1, top + y + l.font - 1, classes[k]->rgb, true);
    IBA::render_box(canvas, x, top + y, x + l.font - 1, top + y + l.font - 1, kLegendRule);
    if (l.text)
      IBA::render_text(canvas, label_x, top + y + l.font - l.font / 5, ascii(classes[k]->label), l.font, kLegendFont,
                       kLegendInk);
  }
  (void)canvas.geterror();  // a glyph the font lacks is not worth failing the heatmap for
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
  const int w = a.width, h = a.height;
  const auto pixels = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  std::vector<float> e(pixels);
  for (std::size_t p = 0; p < pixels; ++p) {
    float m = 0;
    for (std::size_t c = 0; c < 3; ++c)
      m = std::max(m, std::abs(a.pixels[p * static_cast<std::size_t>(a.channels) + c] -
                               b.pixels[p * static_cast<std::size_t>(b.channels) + c]));
    e[p] = static_cast<float>(std::min(1.0, m / full_scale));
  }
  std::vector<bool> shown(classes.size(), false);
  std::vector<float> rgb = colour_mapped(e, w, h);
  for (std::size_t p = 0; p < pixels; ++p) {
    const std::size_t k = pixel_class.empty() ? 0 : pixel_class[p];
    if (k == 0) continue;
    const HeatmapClass drawn = k <= classes.size() ? classes[k - 1] : HeatmapClass{};
    if (k <= classes.size()) shown[k - 1] = true;
    for (std::size_t c = 0; c < 3; ++c) rgb[p * 3 + c] = drawn.rgb[c];
  }
  std::vector<const HeatmapClass*> legend_classes;
  for (std::size_t k = 0; k < classes.size(); ++k)
    if (shown[k]) legend_classes.push_back(&classes[k]);

  const Legend legend = layout_legend(w, legend_classes);
  OIIO::ImageBuf canvas(OIIO::ImageSpec(w, h + legend.height, 3, OIIO::TypeDesc::FLOAT));
  canvas.set_pixels(OIIO::ROI(0, w, 0, h, 0, 1, 0, 3), OIIO::TypeDesc::FLOAT, rgb.data());
  if (legend.height > 0) draw_legend(canvas, h, legend, legend_classes);
  ImageLayers out;
  out.width = w;
  out.height = h + legend.height;
  out.color.resize(static_cast<std::size_t>(out.width) * static_cast<std::size_t>(out.height) * 3);
  canvas.get_pixels(OIIO::ROI(0, out.width, 0, out.height, 0, 1, 0, 3), OIIO::TypeDesc::FLOAT, out.color.data());
  return write_image(out, path, {.bits = 8, .display_encoded = true});
}

}  // namespace phong
