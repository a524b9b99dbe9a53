// compare_image: another renderer's image against phong's reference (compare_image.h).
//
// Errors are measured in the image's own format. For an integer format phong's reference is
// encoded (sRGB or linear, as the image is), clipped to [0, 1] and rounded to the format's
// steps, exactly as a correct renderer writing that file would store it; the error is then a
// whole number of LSB, and a correct image differs by at most 1 LSB (a value within float
// rounding of a half step may round either way in another renderer's arithmetic). For a float
// format there is no step: the error is relative to the pixel's largest reference channel, in
// units of the format's precision (half: 2^-10, float: 2^-16 chosen as a 16-bit-sized step far
// above float32 arithmetic noise, RGBE: 2^-7).
#include "validation/compare_image.h"

#include <algorithm>
#include <atomic>
#include <cctype>
#include <chrono>
#include <cmath>
#include <new>
#include <utility>

#include "renderer/render.h"
#include "renderer/trace.h"
#include "validation/srgb.h"
#include "renderer/worker_pool.h"
#include "scene/file_io.h"
#include "scene/loader.h"
#include "validation/harness.h"

namespace phong {

namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

constexpr double kThresholds[] = {0.5, 1, 2, 4, 16, 256};
constexpr std::size_t kWorstNamed = 10;
constexpr double kFloatFloor = 1.0 / 256;  // float formats: errors relative to max(value, this)

// The object every sample of the N×N grid sees (−1: background), row-major on the grid: the
// renderer's own sample positions and ray queries.
std::vector<int> sample_ids(const RenderPlan& plan, int threads) {
  const int n = plan.samples, gw = plan.width * n, gh = plan.height * n;
  std::vector<int> ids(static_cast<std::size_t>(gw) * static_cast<std::size_t>(gh), -1);
  std::atomic<int> next_row{0};
  const double nw = gw, nh = gh;
  WorkerPool pool(threads);
  pool.run([&] {
    for (int y = next_row++; y < gh; y = next_row++)
      for (int x = 0; x < gw; ++x) {
        const Ray ray = camera_ray(plan.camera, (x + 0.5) / nw, (y + 0.5) / nh);
        const Hit hit = closest_hit(plan, ray, plan.epsilon);
        if (hit.found())
          ids[static_cast<std::size_t>(y) * static_cast<std::size_t>(gw) + static_cast<std::size_t>(x)] =
              surface_at(plan, ray, hit).object;
      }
  });
  return ids;
}

// 1 where the samples of the pixel or of one of its 8 neighbours see more than one object.
std::vector<std::uint8_t> edge_pixels(const std::vector<int>& ids, int w, int h, int n) {
  const auto pixels = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  std::vector<int> lo(pixels, std::numeric_limits<int>::max()), hi(pixels, std::numeric_limits<int>::min());
  for (int y = 0; y < h * n; ++y)
    for (int x = 0; x < w * n; ++x) {
      const int id = ids[static_cast<std::size_t>(y) * static_cast<std::size_t>(w * n) + static_cast<std::size_t>(x)];
      const std::size_t p = static_cast<std::size_t>(y / n) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x / n);
      lo[p] = std::min(lo[p], id);
      hi[p] = std::max(hi[p], id);
    }
  std::vector<std::uint8_t> edge(pixels, 0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      int a = std::numeric_limits<int>::max(), b = std::numeric_limits<int>::min();
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int nx = x + dx, ny = y + dy;
          if (nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
          const std::size_t q = static_cast<std::size_t>(ny) * static_cast<std::size_t>(w) + static_cast<std::size_t>(nx);
          a = std::min(a, lo[q]);
          b = std::max(b, hi[q]);
        }
      edge[static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x)] = a != b;
    }
  return edge;
}

// The format's precision, from the stored type.
void describe_format(CompareReport& r) {
  const std::string& t = r.data_type;
  r.float_format = t == "half" || t == "float" || t == "double";
  if (t == "uint8" || t == "int8") r.bits = 8;
  else if (t == "uint16" || t == "int16") r.bits = 16;
  else if (t == "uint32" || t == "int32") r.bits = 32;
  else if (t == "half") r.bits = 16;
  else if (t == "double") r.bits = 64;
  else r.bits = 32;  // float, and anything OIIO names otherwise
  if (!r.float_format) {
    r.lsb = 1.0 / (std::exp2(r.bits) - 1);
    r.lsb_floor = 0;
    r.lsb_meaning = "1 LSB = 1/" + std::to_string(static_cast<long long>(std::exp2(r.bits) - 1)) + " of full scale in the "
                    "image's " + (r.encoding == ImageEncoding::srgb ? "sRGB-encoded" : "linear") + " " +
                    std::to_string(r.bits) + "-bit values; phong's reference is encoded and rounded the same way";
  } else if (r.file_format == "hdr") {
    r.lsb = 0x1p-7;
    r.lsb_floor = kFloatFloor;
    r.lsb_meaning = "RGBE (8-bit mantissas): 1 LSB = 2^-7 of the pixel's largest reference channel (at least 1/256)";
  } else if (t == "half") {
    r.lsb = 0x1p-10;
    r.lsb_floor = kFloatFloor;
    r.lsb_meaning = "half float: 1 LSB = 2^-10 (one step of its 10-bit mantissa) of the pixel's largest reference "
                    "channel (at least 1/256)";
  } else {
    r.lsb = 0x1p-16;
    r.lsb_floor = kFloatFloor;
    r.lsb_meaning = "float: 1 LSB = 2^-16 (a 16-bit-sized step, far above float32 arithmetic noise) of the pixel's "
                    "largest reference channel (at least 1/256)";
  }
}

}  // namespace

const char* to_string(ImageEncoding e) {
  switch (e) {
    case ImageEncoding::automatic: return "auto";
    case ImageEncoding::linear: return "linear";
    case ImageEncoding::srgb: return "srgb";
  }
  return "?";
}

const char* to_string(CompareStatus s) {
  switch (s) {
    case CompareStatus::pass: return "PASS";
    case CompareStatus::warning: return "WARNING";
    case CompareStatus::failure: return "FAILURE";
    case CompareStatus::sizes_differ: return "SIZES DIFFER";
    case CompareStatus::unreadable: return "UNREADABLE";
  }
  return "?";
}

std::string compare_explain_command(const CompareReport& r, int x, int y) {
  std::string scene = r.scene.string();
  const bool plain = !scene.empty() && std::all_of(scene.begin(), scene.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || std::string_view("/._-+:,=@%").find(c) != std::string_view::npos;
  });
  if (!plain) {
    std::string q = "'";
    for (char c : scene) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    scene = q + "'";
  }
  return "phong explain " + scene + " " + std::to_string(x) + " " + std::to_string(y) + r.explain_suffix;
}

CompareReport compare_image(const fs::path& scene_file, const fs::path& image_file, const CompareOptions& options) {
  LoadResult loaded = load_scene_file(scene_file);
  if (!loaded.ok()) {
    CompareReport r;
    r.scene = scene_file;
    r.image = image_file;
    r.scene_name = scene_file.stem().string();
    r.errors = loaded.errors;
    return r;
  }
  return compare_image(std::move(loaded.scene), image_file, options);
}

Diagnostics compare_report_problem(const fs::path& dir, const fs::path& scene_file, const fs::path& image_file) {
  Diagnostics problems = report_folder_problem(dir);
  if (!problems.empty()) return problems;
  // The same rule as every command that writes beside its inputs (same_file): a link or a
  // second name of an input counts, whichever side it is on.
  const std::pair<const fs::path*, const char*> inputs[] = {{&scene_file, "the scene"},
                                                            {&image_file, "the image under test"}};
  for (const auto& [input, what] : inputs) {
    std::error_code ec;
    if (input->empty() || !fs::exists(*input, ec)) continue;  // nothing to lose; the read will say so
    for (const char* name : kCompareReportFiles)
      if (same_file(dir / name, *input))
        problems.push_back({input->string(), std::string("is ") + what + ", and the report would replace it with its " +
                                                 name + " in " + dir.string() + ": give --report another folder"});
  }
  return problems;
}

CompareReport compare_image(Scene scene, const fs::path& image_file, const CompareOptions& options) {
  CompareReport r;
  r.scene = scene.source;
  r.image = image_file;
  r.scene_name = scene.source.stem().string();
  // A report that could not be written is found now, not after the render (status unreadable).
  if (!options.report_dir.empty()) {
    r.errors = compare_report_problem(options.report_dir, scene.source, image_file);
    if (!r.errors.empty()) return r;
  }

  ImageData file;
  if (!read_image(image_file, file, r.errors)) return r;
  if (file.width <= 0 || file.height <= 0 || file.channels <= 0) {
    r.errors.push_back({image_file.string(), "cannot read image: it holds no pixels"});
    return r;
  }
  r.file_format = file.file_format;
  r.data_type = file.data_type;

  // Size: phong renders at the image's size, which must have the scene's aspect ratio (to a
  // pixel of rounding), or the images do not show the same view.
  r.scene_width = scene.output.width;
  r.scene_height = scene.output.height;
  const double expected_height =
      static_cast<double>(file.width) * scene.output.height / static_cast<double>(scene.output.width);
  if (std::abs(file.height - expected_height) > 1.0) {
    r.status = CompareStatus::sizes_differ;
    char why[400];
    std::snprintf(why, sizeof why,
                  "the image is %dx%d, but the scene's output is %dx%d: at the scene's aspect ratio an image %d "
                  "pixels wide is %.1f pixels high, not %d; render the image at the scene's aspect ratio",
                  file.width, file.height, scene.output.width, scene.output.height, file.width, expected_height,
                  file.height);
    r.errors.push_back({image_file.string(), why});
    return r;
  }
  if (const std::string e = image_size_error(file.width, file.height); !e.empty()) {
    r.status = CompareStatus::sizes_differ;
    r.errors.push_back({image_file.string(), e});
    return r;
  }
  const Output own = scene.output;
  scene.output.width = r.width = file.width;
  scene.output.height = r.height = file.height;
  if (options.samples) scene.output.samples = *options.samples;
  r.samples = scene.output.samples;
  r.explain_suffix = explain_options(own, scene.output);
  for (std::size_t k = 0; k < scene.objects.size(); ++k) r.object_names.push_back(object_label(scene, k));
  for (const Light& l : scene.lights) r.light_names.push_back(l.name);

  // Encoding and format.
  // --encoding, else what the file declares (OIIO reads PNG's gAMA and sRGB chunks: phong's
  // 16-bit PNGs say gamma 1), else by format: PNG, JPEG and 8-bit files are display images
  // (sRGB), EXR, HDR, PFM and other 16-bit or float files linear.
  const bool eight_bit = (file.data_type == "uint8" || file.data_type == "int8");
  const bool display_format = file.file_format == "png" || file.file_format == "jpeg";
  const auto declared = [&](const char* space) {
    return file.color_space.size() == std::string_view(space).size() &&
           std::equal(file.color_space.begin(), file.color_space.end(), space,
                      [](char a, char b) { return std::tolower(static_cast<unsigned char>(a)) == b; });
  };
  if (options.encoding != ImageEncoding::automatic) {
    r.encoding = options.encoding;
    r.encoding_reason = std::string("--encoding ") + to_string(options.encoding);
  } else if (declared("linear")) {
    r.encoding = ImageEncoding::linear;
    r.encoding_reason = file.data_type + " " + file.file_format +
                        " that declares itself linear (as phong writes 16-bit PNGs; --encoding srgb if it is not)";
  } else if (display_format || eight_bit) {
    r.encoding = ImageEncoding::srgb;
    r.encoding_reason = file.data_type + " " + file.file_format +
                        ": a display image, sRGB-encoded unless it says otherwise (--encoding linear if not)";
  } else {
    r.encoding = ImageEncoding::linear;
    r.encoding_reason = file.data_type + " " + file.file_format + ": linear (--encoding srgb if not)";
  }
  if (file.channels < 3)
    r.encoding_reason += file.channels == 1 ? "; one grey channel, compared as R = G = B"
                                            : "; a grey channel and alpha, the grey compared as R = G = B";
  describe_format(r);
  const double floor_lsb = 1;  // the format's error floor, in its LSB
  r.fail_lsb = options.fail_lsb.value_or(floor_lsb);
  r.warn_lsb = options.warn_lsb.value_or(std::min(floor_lsb, r.fail_lsb));
  r.fail_percent = options.fail_percent;
  if (!r.float_format)
    r.threshold_reason = "the format's error floor: phong's reference rounded to the image's " + std::to_string(r.bits) +
                         "-bit steps is what a correct renderer stores, up to 1 LSB where a value within float rounding "
                         "of a half step rounds the other way";
  else
    r.threshold_reason = "the format's error floor: a correct renderer's value is within half a step of phong's, plus "
                         "its own float arithmetic";
  if (options.fail_lsb) r.threshold_reason = "--fail given; the default, 1 LSB, is " + r.threshold_reason;
  if (file.file_format == "jpeg")
    r.threshold_reason += "; JPEG is lossy, so expect its compression error beyond these (raise --fail, or use PNG)";
  // A 16-bit file of 8-bit values widened (every sample k·257, as a converter makes them) has
  // 8-bit precision: its values are up to 128 LSB of 16-bit from phong's, which no threshold of
  // the format explains by itself.
  if (!r.float_format && r.bits == 16) {
    bool widened = true, any_between = false;
    for (const float v : file.pixels) {
      const long k = std::lround(static_cast<double>(v) * 65535.0);
      widened = widened && k % 257 == 0;
      any_between = any_between || (k != 0 && k != 65535);
      if (!widened) break;
    }
    if (widened && any_between)
      r.threshold_reason += "; every value of this 16-bit image is a multiple of 257: 8-bit values widened to 16 "
                            "bits, so it has 8-bit precision and is up to 128 LSB from phong's (compare the 8-bit "
                            "file, or raise --fail)";
  }

  // phong's reference at the image's size, and the objects its samples see.
  const auto t0 = Clock::now();
  ImageLayers reference;
  std::vector<int> ids;
  try {
    const RenderPlan plan = compile(scene, scene.output);
    reference = render(plan, {.threads = options.threads, .layers = false, .tile_done = options.tile_done});
    ids = sample_ids(plan, options.threads);
  } catch (const std::bad_alloc&) {
    r.errors.push_back({r.scene.string(), "out of memory rendering it at " + std::to_string(r.width) + "x" +
                                                 std::to_string(r.height)});
    return r;
  } catch (const std::length_error& e) {
    r.errors.push_back({r.scene.string(), e.what()});
    return r;
  }
  r.phong_seconds = seconds_since(t0);
  r.edge = edge_pixels(ids, r.width, r.height, r.samples);

  // The image's values as stored (its first three channels; a grey image's one channel, with
  // or without alpha, as all three) and decoded to linear.
  const auto pixels = static_cast<std::size_t>(r.width) * static_cast<std::size_t>(r.height);
  r.pixels = static_cast<std::int64_t>(pixels);
  std::vector<float> stored(pixels * 3), linear(pixels * 3);
  const auto nc = static_cast<std::size_t>(file.channels);
  const bool grey = nc < 3;
  for (std::size_t p = 0; p < pixels; ++p)
    for (std::size_t c = 0; c < 3; ++c) {
      const float v = file.pixels[p * nc + (grey ? 0 : c)];
      stored[p * 3 + c] = v;
      linear[p * 3 + c] = r.encoding == ImageEncoding::srgb ? static_cast<float>(srgb_decode(v)) : v;
    }

  // Errors in LSB, per channel.
  const double steps = r.float_format ? 0 : std::exp2(r.bits) - 1;
  std::vector<float> error(pixels * 3, 0.0f);
  const auto encode = [&](double v) { return r.encoding == ImageEncoding::srgb ? srgb_encode(v) : v; };
  double sum = 0, sum_sq = 0, sum_sq_encoded = 0;
  std::size_t channels_compared = 0;
  ErrorStats& s = r.stats;
  for (double t : kThresholds) s.over.push_back({t, 0});
  for (std::size_t p = 0; p < pixels; ++p) {
    double largest = 0;
    double ref_encoded[3];
    for (std::size_t c = 0; c < 3; ++c) {
      ref_encoded[c] = encode(reference.color[p * 3 + c]);
      largest = std::max(largest, ref_encoded[c]);
    }
    double worst = 0;
    for (std::size_t c = 0; c < 3; ++c) {
      double e = 0, d = 0;
      if (!r.float_format) {
        const double q = std::round(std::clamp(ref_encoded[c], 0.0, 1.0) * steps);
        e = std::abs(q - std::round(static_cast<double>(stored[p * 3 + c]) * steps));  // whole steps, as stored
        d = e / steps;
      } else {
        d = std::abs(ref_encoded[c] - static_cast<double>(stored[p * 3 + c]));
        e = d / (r.lsb * std::max(largest, r.lsb_floor));
      }
      error[p * 3 + c] = static_cast<float>(e);
      if (r.edge[p]) continue;
      worst = std::max(worst, e);
      sum += e;
      sum_sq += e * e;
      sum_sq_encoded += d * d;
      ++channels_compared;
      r.max_linear = std::max(r.max_linear, std::abs(static_cast<double>(reference.color[p * 3 + c]) - linear[p * 3 + c]));
      if (e > s.max) {
        s.max = e;
        s.max_x = static_cast<int>(p % static_cast<std::size_t>(r.width));
        s.max_y = static_cast<int>(p / static_cast<std::size_t>(r.width));
        s.max_channel = static_cast<int>(c);
      }
    }
    if (r.edge[p]) {
      ++r.edge_pixels;
      continue;
    }
    ++r.interior_pixels;
    for (ThresholdCount& t : s.over) t.pixels += worst > t.threshold;
    const bool fails = worst > r.fail_lsb, warns = fails || worst > r.warn_lsb;
    r.over_fail += fails;
    r.over_warn += warns;
  }
  s.pixels = r.interior_pixels;
  if (channels_compared > 0) {
    s.mean = sum / static_cast<double>(channels_compared);
    s.rms = std::sqrt(sum_sq / static_cast<double>(channels_compared));
    const double mse = sum_sq_encoded / static_cast<double>(channels_compared);
    s.psnr = mse > 0 ? 10.0 * std::log10(1.0 / mse) : std::numeric_limits<double>::infinity();
  }
  if (s.max == 0) s.max_x = s.max_y = s.max_channel = -1;

  // idiff's verdict: failure when more than fail_percent % of the interior is over --fail,
  // warning when any interior pixel is over --warn (or over --fail within that share).
  if (static_cast<double>(r.over_fail) > r.fail_percent / 100.0 * static_cast<double>(r.interior_pixels))
    r.status = CompareStatus::failure;
  else if (r.over_warn > 0)
    r.status = CompareStatus::warning;
  else
    r.status = CompareStatus::pass;

  // The worst interior pixels beyond --warn, each named once by its worst channel.
  std::vector<ComparePixel> found;
  for (std::size_t p = 0; p < pixels; ++p) {
    if (r.edge[p]) continue;
    std::size_t c = 0;
    for (std::size_t k = 1; k < 3; ++k)
      if (error[p * 3 + k] > error[p * 3 + c]) c = k;
    const double e = error[p * 3 + c];
    if (!(e > r.warn_lsb) && !(e > r.fail_lsb)) continue;
    ComparePixel f;
    f.x = static_cast<int>(p % static_cast<std::size_t>(r.width));
    f.y = static_cast<int>(p / static_cast<std::size_t>(r.width));
    f.channel = static_cast<int>(c);
    f.error_lsb = e;
    f.phong = reference.color[p * 3 + c];
    f.image = linear[p * 3 + c];
    f.over_fail = e > r.fail_lsb;
    found.push_back(f);
  }
  const std::size_t named = std::min(found.size(), kWorstNamed);
  std::partial_sort(found.begin(), found.begin() + static_cast<std::ptrdiff_t>(named), found.end(),
                    [](const ComparePixel& a, const ComparePixel& b) {
                      return a.error_lsb != b.error_lsb ? a.error_lsb > b.error_lsb : (a.y != b.y ? a.y < b.y : a.x < b.x);
                    });
  found.resize(named);
  const int n = r.samples;
  for (ComparePixel& f : found) {
    std::vector<int> seen;
    for (int l = 0; l < n; ++l)
      for (int k = 0; k < n; ++k)
        seen.push_back(ids[static_cast<std::size_t>(f.y * n + l) * static_cast<std::size_t>(r.width * n) +
                           static_cast<std::size_t>(f.x * n + k)]);
    std::sort(seen.begin(), seen.end());
    seen.erase(std::unique(seen.begin(), seen.end()), seen.end());
    for (int id : seen)
      f.objects.push_back(id < 0 ? std::string("background") : r.object_names[static_cast<std::size_t>(id)]);
  }
  r.worst = std::move(found);

  // Why, when it is not right: phong's hypotheses tested against the interior pixels.
  if (options.diagnose && (r.status == CompareStatus::failure || r.status == CompareStatus::warning)) {
    const auto t1 = Clock::now();
    ImageUnderTest under_test;
    under_test.width = r.width;
    under_test.height = r.height;
    under_test.rgb = linear;
    under_test.interior.resize(pixels);
    for (std::size_t p = 0; p < pixels; ++p) under_test.interior[p] = r.edge[p] ? 0 : 1;
    under_test.reference.assign(reference.color.begin(), reference.color.end());
    r.diagnosis = diagnose(scene, under_test, options.threads, options.diagnosis_step_done);
    r.diagnose_seconds = seconds_since(t1);
  }

  // The report folder: both images as displayed, the heatmap and the reports.
  if (!options.report_dir.empty()) {
    std::error_code ec;
    fs::create_directories(options.report_dir, ec);
    if (ec) {
      r.errors.push_back({options.report_dir.string(), "cannot create the report folder: " + ec.message()});
      return r;
    }
    const auto add = [&](const Diagnostics& d, const char* name) {
      if (d.empty()) r.files.push_back(name);
      r.errors.insert(r.errors.end(), d.begin(), d.end());
    };
    add(write_image(reference, options.report_dir / "phong.png", {}), "phong.png");
    ImageLayers shown;
    shown.width = r.width;
    shown.height = r.height;
    shown.color.assign(linear.begin(), linear.end());
    add(write_image(shown, options.report_dir / "image.png", {}), "image.png");
    // The heatmap of the errors in LSB (edges drawn grey): full scale at 4 × --fail.
    ImageData err, zero;
    err.width = zero.width = r.width;
    err.height = zero.height = r.height;
    err.channels = zero.channels = 3;
    err.pixels.assign(error.begin(), error.end());
    zero.pixels.assign(error.size(), 0.0f);
    static const HeatmapClass edge_class[] = {{"edge (excluded)", {0.5f, 0.5f, 0.5f}}};
    add(write_heatmap(err, zero, r.edge, edge_class, 4 * std::max(r.fail_lsb, 0.25), options.report_dir / "heatmap.png"),
        "heatmap.png");
    const Diagnostics written = write_compare_report(r, options.report_dir);
    r.errors.insert(r.errors.end(), written.begin(), written.end());
  }
  return r;
}

}  // namespace phong
