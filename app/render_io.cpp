// `phong render`'s standard streams, EXR compression and --stats output (app/render_io.h).
#include "app/render_io.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <iterator>
#include <string_view>
#include <algorithm>
#include <iostream>

#include "app/json_text.h"
#include "image/image_library.h"
#include "renderer/render_plan.h"
#include "scene/file_io.h"
#include "scene/obj_loader.h"
#include "scene/text.h"

namespace phong {

namespace {

constexpr const char* kStdinName = "<stdin>";

}  // namespace

void add_render_io_options(CLI::App& render, RenderIo& io) {
  render.add_option("--format", io.format,
                    "with -o -: the image format written to standard output, as an extension (png, exr, tif, ...)");
  std::vector<std::string> compressions(kExrCompressions.begin(), kExrCompressions.end());
  render
      .add_option("--compression", io.compression,
                  "EXR compression (default " + std::string(kDefaultExrCompression) +
                      "; lossless: none, rle, zips, zip, piz; lossy: pxr24, b44, b44a, dwaa, dwab)")
      ->check(CLI::IsMember(compressions));
  render.add_flag("--json", io.json, "with --stats: print the figures as one JSON object per image (stderr)")
      ->needs("--stats");
}

Diagnostics check_render_io(const std::vector<std::string>& scenes, const std::string& output, const RenderIo& io) {
  Diagnostics errors;
  const auto from_stdin = std::count(scenes.begin(), scenes.end(), kStandardStream);
  if (from_stdin > 1) errors.push_back({"-", "standard input can be read once: give \"-\" as one scene only"});
  if (from_stdin > 0 && isatty(STDIN_FILENO) != 0)
    errors.push_back({"-", "standard input is a terminal: pipe or redirect a scene into it (phong render - < scene.json)"});
  if (output.empty()) errors.push_back({"-o", "is empty: name the image file (.png, .exr, …), or - for standard output"});
  if (output == kStandardStream) {
    if (io.format.empty())
      errors.push_back({"-o -", "standard output has no file name to take the format from: add --format png, exr, "
                                "tif or another extension"});
    if (isatty(STDOUT_FILENO) != 0)
      errors.push_back({"-o -", "standard output is a terminal: redirect it to a file or a pipe"});
  } else if (!io.format.empty()) {
    errors.push_back({"--format " + io.format, "applies to -o - only: a file's extension picks its format (" + output +
                                                   ")"});
  }
  return errors;
}

LoadResult load_render_scene(const std::string& scene_file, std::uint64_t& text_hash) {
  if (scene_file != kStandardStream)  // load_scene_file's read, with the bytes hashed as they are parsed
    return load_text_file<LoadResult>(
        scene_file,
        [&](std::string_view text, const std::filesystem::path& path) {
          text_hash = fnv1a_64(text);
          return load_scene_text(text, path);
        },
        [&](LoadResult& r) { r.scene.source = scene_file; });
  std::string text(std::istreambuf_iterator<char>(std::cin), {});
  if (std::cin.bad()) return {{}, {{kStdinName, "cannot read standard input"}}};
  text_hash = fnv1a_64(text);
  // The name has no folder part: mesh paths resolve against the current directory.
  return load_scene_text(text, kStdinName);
}

std::string image_identity(std::uint64_t text_hash, const Output& output) {
  char text[80];
  std::snprintf(text, sizeof text, "%016llx %dx%d %dx%d", static_cast<unsigned long long>(text_hash), output.width,
                output.height, output.samples, output.samples);
  return text;
}

Diagnostics write_render_output(const ImageLayers& image, const std::string& path, WriteOptions options,
                                const RenderIo& io) {
  options.compression = io.compression;
  if (path != kStandardStream) return write_image(image, path, options);
  std::vector<unsigned char> bytes;
  if (Diagnostics e = encode_image(image, io.format, options, bytes, "standard output"); !e.empty()) return e;
  const std::size_t written = std::fwrite(bytes.data(), 1, bytes.size(), stdout);
  if (written != bytes.size() || std::fflush(stdout) != 0)
    return {{"standard output", std::string("cannot write: ") + std::strerror(errno)}};
  return {};
}

Diagnostics render_output_folder_problem(const std::string& path) {
  return path == kStandardStream ? Diagnostics{} : folder_problem(path);
}

Diagnostics render_output_replaces_a_scene(const std::string& path, const std::vector<std::string>& scenes) {
  if (path == kStandardStream) return {};
  for (const std::string& scene : scenes)
    if (scene != kStandardStream && same_file(path, scene))
      return {{path, "is the scene file " + scene + ": write the image to another file"}};
  return {};
}

Diagnostics render_output_problem(const std::string& path, WriteOptions options, const RenderIo& io) {
  if (Diagnostics missing = image_library_ready(); !missing.empty()) return missing;
  options.compression = io.compression;
  if (path != kStandardStream) return check_image_output(path, options);
  return check_image_encoding(io.format, options, "standard output");
}

void print_render_stats(const RenderFigures& f, bool json) {
  const PlanStats& st = f.plan;
  const double total = f.load_s + f.build_s + f.trace_s + f.write_s;
  const double bvh_mib = static_cast<double>(st.bvh_bytes) / (1 << 20);
  if (json) {
    using json_text::Json;
    const Json object = Json::Object{
        {"scene", f.scene == kStandardStream ? std::string(kStdinName) : f.scene},
        {"output", f.path},
        {"width", f.width},
        {"height", f.height},
        {"samples_per_side", f.samples},
        {"triangles", st.triangles},
        {"bvh_nodes", st.bvh_nodes},
        {"bvh_bytes", st.bvh_bytes},
        {"lights", st.lights},
        {"lights_in_light_bvh", st.culled_lights},
        {"light_buffers", st.light_buffers},
        {"light_buffer_bytes", st.light_buffer_bytes},
        {"specular", st.features.specular},
        {"attenuation", st.features.attenuation},
        {"shadows", st.features.shadows},
        {"ray_packets", st.ray_packets},
        {"shadow_packets", st.shadow_packets},
        {"avx2", st.avx2},
        {"triangle_lanes", st.triangle_lanes},
        {"shading_lanes", st.shade_lanes},
        {"load_s", f.load_s},
        {"build_s", f.build_s},
        {"trace_s", f.trace_s},
        {"write_s", f.write_s},
        {"total_s", total},
        {"image_library_wait_s", f.wait_s},
    };
    std::fprintf(stderr, "%s\n", json_text::to_text(object, true).c_str());
    return;
  }
  std::fprintf(stderr,
               "phong: %s: %dx%d, %d×%d samples, %zu triangles, %zu BVH nodes (%.1f MiB), %zu lights (%zu in the "
               "light BVH, %zu with light buffers of %.1f MiB), shading: specular %s, attenuation %s, shadows %s; "
               "traversal: ray packets %s, shadow packets %s, AVX2 %s, triangle lanes %s, shading lanes %s\n"
               "phong: load %.4f s, build %.4f s, trace %.4f s, write %.4f s, total %.4f s; waited %.4f s for "
               "OpenImageIO to load\n",
               f.path.c_str(), f.width, f.height, f.samples, f.samples, st.triangles, st.bvh_nodes, bvh_mib,
               st.lights, st.culled_lights, st.light_buffers,
               static_cast<double>(st.light_buffer_bytes) / (1 << 20), st.features.specular ? "on" : "off",
               st.features.attenuation ? "on" : "off", st.features.shadows ? "on" : "off",
               st.ray_packets ? "on" : "off", st.shadow_packets ? "on" : "off", st.avx2 ? "on" : "off",
               st.triangle_lanes ? "on" : "off", st.shade_lanes ? "on" : "off", f.load_s, f.build_s,
               f.trace_s, f.write_s, total, f.wait_s);
}

void print_batch_stats(int images, int failed, double seconds, bool json) {
  const double per_image = images > 0 ? seconds / images : 0;
  if (json) {
    using json_text::Json;
    const Json object = Json::Object{{"images_written", images},
                                     {"failed", failed},
                                     {"total_s", seconds},
                                     {"per_image_s", images > 0 ? Json(per_image) : Json(nullptr)}};
    std::fprintf(stderr, "%s\n", json_text::to_text(object, true).c_str());
    return;
  }
  if (images == 0) {
    std::fprintf(stderr, "phong: 0 images written, %d failed, %.4f s in all\n", failed, seconds);
    return;
  }
  std::fprintf(stderr, "phong: %d images written, %d failed, %.4f s in all (%.4f s per image)\n", images, failed,
               seconds, per_image);
}

}  // namespace phong
