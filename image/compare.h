// Image comparison for the validation harness, through OpenImageIO's ImageBufAlgo: error
// statistics over the pixels a mask keeps, counts of pixels over several thresholds, box
// downsampling of supersampled renders, and a false-colour difference heatmap.
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "image/image_io.h"

namespace phong {

struct ThresholdCount {
  double threshold = 0;   // in the units of the comparison (e.g. LSB of 16-bit)
  std::int64_t pixels = 0;  // pixels with some channel's error above it
};

struct ErrorStats {
  std::int64_t pixels = 0;     // pixels compared (mask kept)
  double mean = 0, rms = 0;    // over every channel of the compared pixels
  double max = 0;              // largest channel error
  int max_x = -1, max_y = -1, max_channel = -1;
  double psnr = 0;             // as OIIO computes it (peak 1)
  std::vector<ThresholdCount> over;
};

// Compares the first 3 channels of a and b (same size) over pixels whose mask entry is 1
// (an empty mask keeps every pixel); errors are reported divided by `unit` (e.g. 1/65535),
// and `thresholds` are in that unit.
ErrorStats compare_images(const ImageData& a, const ImageData& b, std::span<const std::uint8_t> mask, double unit,
                          std::span<const double> thresholds);

// Averages each factor×factor block (the N×N box filter of the sample grid).
ImageData box_downsample(const ImageData& image, int factor);

// How the heatmap draws the pixels of one excluded class.
struct HeatmapClass {
  std::string label;          // e.g. "silhouette"
  float rgb[3] = {0.5f, 0.5f, 0.5f};  // display-encoded colour
};

// |a − b| (largest channel) divided by `full_scale`, through the perceptual colour map
// "inferno" (black at 0, yellow at ≥ 1, sRGB-encoded); a pixel whose pixel_class entry k is
// not 0 is drawn in classes[k − 1].rgb instead (an empty pixel_class compares every pixel).
// Where the image is at least 96 pixels wide, a legend strip goes below it (the file is that
// much taller; the map's own pixels are unchanged): the ramp from "0" to ">= full scale" with
// a tick every quarter, and a swatch and label for each class the image shows (labels in
// ASCII, font DejaVuSans; without the font, unlabelled). Written atomically as 8-bit PNG.
Diagnostics write_heatmap(const ImageData& a, const ImageData& b, std::span<const std::uint8_t> pixel_class,
                          std::span<const HeatmapClass> classes, double full_scale, const std::filesystem::path& path);

}  // namespace phong
