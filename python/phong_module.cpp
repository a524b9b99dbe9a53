// phong._phong: the C++ side of the Python package `phong` (python/phong/__init__.py wraps it;
// docs/python.md is the user's page). It calls the same library functions as the command line
// (loader, compile + render, the image writer and reader, compare and validate, the scene
// warnings) and converts at the boundary only: diagnostics to (location, message) pairs, image
// layers to numpy arrays that own the renderer's buffers, reports to their report.json text.
// Every long call releases the GIL.
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "image/image_io.h"
#include "lint/scene_warnings.h"
#include "renderer/render.h"
#include "scene/loader.h"
#include "validation/compare_image.h"
#include "validation/harness.h"

namespace py = pybind11;
namespace fs = std::filesystem;

namespace {

using DiagnosticList = std::vector<std::pair<std::string, std::string>>;

DiagnosticList to_list(const phong::Diagnostics& diagnostics) {
  DiagnosticList out;
  for (const phong::Diagnostic& d : diagnostics) out.emplace_back(d.location, d.message);
  return out;
}

// (scene or None, diagnostics)
std::pair<std::optional<phong::Scene>, DiagnosticList> loaded(phong::LoadResult&& r) {
  if (!r.ok()) return {std::nullopt, to_list(r.errors)};
  return {std::move(r.scene), {}};
}

// The command line's limits on --width, --height and --samples.
void check_overrides(std::optional<int> width, std::optional<int> height, std::optional<int> samples) {
  const auto side = [](const char* name, std::optional<int> v) {
    if (v && (*v < 1 || *v > phong::kMaxImageSide))
      throw py::value_error(std::string(name) + " must be in 1…" + std::to_string(phong::kMaxImageSide) + ", got " +
                            std::to_string(*v));
  };
  side("width", width);
  side("height", height);
  if (samples && (*samples < 1 || *samples > phong::kMaxSamples))
    throw py::value_error("samples must be in 1…" + std::to_string(phong::kMaxSamples) + " (an N×N grid), got " +
                          std::to_string(*samples));
}

// The output the call asks for: the scene's, with the overrides.
phong::Output output_of(const phong::Scene& scene, std::optional<int> width, std::optional<int> height,
                        std::optional<int> samples) {
  check_overrides(width, height, samples);
  phong::Output o = scene.output;
  if (width) o.width = *width;
  if (height) o.height = *height;
  if (samples) o.samples = *samples;
  if (const std::string e = phong::image_size_error(o.width, o.height); !e.empty()) throw py::value_error(e);
  return o;
}

// A float32 array of shape `shape` that owns `buffer` (moved in, freed with the array).
py::array_t<float> owning_array(phong::FloatBuffer&& buffer, std::vector<py::ssize_t> shape) {
  auto* owned = new phong::FloatBuffer(std::move(buffer));
  py::capsule free_it(owned, [](void* p) { delete static_cast<phong::FloatBuffer*>(p); });
  return py::array_t<float>(shape, owned->data(), free_it);
}

py::dict render(const phong::Scene& scene, std::optional<int> width, std::optional<int> height,
                std::optional<int> samples, int threads, bool layers) {
  if (threads < 0 || threads > 1024) throw py::value_error("threads must be in 0…1024 (0: all), got " + std::to_string(threads));
  const phong::Output output = output_of(scene, width, height, samples);
  phong::ImageLayers image;
  {
    py::gil_scoped_release release;
    const phong::RenderPlan plan = phong::compile(scene, output);
    image = phong::render(plan, {.threads = threads, .layers = layers});
  }
  const py::ssize_t h = image.height, w = image.width;
  py::dict out;
  out["color"] = owning_array(std::move(image.color), {h, w, 3});
  if (layers) {
    out["ambient"] = owning_array(std::move(image.ambient), {h, w, 3});
    out["diffuse"] = owning_array(std::move(image.diffuse), {h, w, 3});
    out["specular"] = owning_array(std::move(image.specular), {h, w, 3});
    out["normal"] = owning_array(std::move(image.normal), {h, w, 3});
    out["depth"] = owning_array(std::move(image.depth), {h, w});
    out["id"] = owning_array(std::move(image.id), {h, w});
  }
  return out;
}

using FloatArray = py::array_t<float, py::array::c_style | py::array::forcecast>;

// A layer of `channels` channels of an H×W image, checked and copied into a FloatBuffer.
phong::FloatBuffer layer_of(const FloatArray& a, const char* name, py::ssize_t h, py::ssize_t w, int channels) {
  const bool shaped = channels == 1 ? (a.ndim() == 2 && a.shape(0) == h && a.shape(1) == w)
                                    : (a.ndim() == 3 && a.shape(0) == h && a.shape(1) == w && a.shape(2) == channels);
  if (!shaped)
    throw py::value_error(std::string("layer \"") + name + "\" must have shape (" + std::to_string(h) + ", " +
                          std::to_string(w) + (channels == 1 ? "" : ", " + std::to_string(channels)) + ")");
  return phong::FloatBuffer(a.data(), a.data() + a.size());
}

// (path, color H×W×3, the other layers or None, bits) → (the writer's errors, its warnings:
// the +inf colour values an integer format clips, WriteOptions::warnings).
std::pair<DiagnosticList, DiagnosticList> write_py(const fs::path& path, const FloatArray& color, std::optional<py::dict> layers, int bits) {
  if (color.ndim() != 3 || color.shape(2) != 3 || color.shape(0) < 1 || color.shape(1) < 1)
    throw py::value_error("the image must be an array of shape (height, width, 3)");
  const py::ssize_t h = color.shape(0), w = color.shape(1);
  if (h > phong::kMaxImageSide || w > phong::kMaxImageSide) throw py::value_error(phong::image_size_error(w, h));
  phong::ImageLayers image;
  image.width = static_cast<int>(w);
  image.height = static_cast<int>(h);
  image.color = layer_of(color, "color", h, w, 3);
  if (layers) {
    const auto get = [&](const char* name, int channels) {
      if (!layers->contains(name)) throw py::value_error(std::string("layers=True needs the layer \"") + name + "\"");
      return layer_of((*layers)[name].cast<FloatArray>(), name, h, w, channels);
    };
    image.ambient = get("ambient", 3);
    image.diffuse = get("diffuse", 3);
    image.specular = get("specular", 3);
    image.normal = get("normal", 3);
    image.depth = get("depth", 1);
    image.id = get("id", 1);
  }
  phong::Diagnostics warnings;
  phong::Diagnostics errors;
  {
    py::gil_scoped_release release;
    errors = phong::write_image(image, path, {.bits = bits, .layers = layers.has_value(), .warnings = &warnings});
  }
  return {to_list(errors), to_list(warnings)};
}

// (pixels H×W×C, channel names, file format, data type, colour space) or the diagnostics.
py::object read_py(const fs::path& path) {
  phong::ImageData data;
  phong::Diagnostics errors;
  bool ok = false;
  {
    py::gil_scoped_release release;
    ok = phong::read_image(path, data, errors);
  }
  if (!ok) return py::cast(to_list(errors));
  const auto pixels = owning_array(phong::FloatBuffer(data.pixels.begin(), data.pixels.end()),
                                   {data.height, data.width, data.channels});
  return py::make_tuple(pixels, data.channel_names, data.file_format, data.data_type, data.color_space);
}

// (report.json text, diagnostics, status value)
py::tuple compare(const phong::Scene& scene, const fs::path& image, std::optional<std::string> encoding,
                  std::optional<double> fail, std::optional<double> warn, double fail_percent,
                  std::optional<int> samples, int threads, std::optional<fs::path> report_dir, bool diagnose) {
  phong::CompareOptions o;
  if (!encoding) o.encoding = phong::ImageEncoding::automatic;
  else if (*encoding == "linear") o.encoding = phong::ImageEncoding::linear;
  else if (*encoding == "srgb") o.encoding = phong::ImageEncoding::srgb;
  else throw py::value_error("encoding must be None, \"linear\" or \"srgb\", got \"" + *encoding + "\"");
  if ((fail && !(*fail >= 0)) || (warn && !(*warn >= 0))) throw py::value_error("fail and warn must be >= 0 (LSB)");
  if (!(fail_percent >= 0 && fail_percent <= 100)) throw py::value_error("fail_percent must be in [0, 100]");
  check_overrides(std::nullopt, std::nullopt, samples);
  o.fail_lsb = fail;
  o.warn_lsb = warn;
  o.fail_percent = fail_percent;
  o.samples = samples;
  o.threads = threads;
  if (report_dir) o.report_dir = *report_dir;
  o.diagnose = diagnose;
  phong::CompareReport r;
  std::string json;
  {
    py::gil_scoped_release release;
    r = phong::compare_image(scene, image, o);
    json = phong::compare_report_json(r);
  }
  return py::make_tuple(json, to_list(r.errors), static_cast<int>(r.status));
}

// (report.json text, diagnostics of writing the report folder)
py::tuple validate(const fs::path& scene_file, const fs::path& report_dir, bool write_reports, int threads,
                   int povray_jobs, std::optional<int> width, std::optional<int> height, std::optional<int> samples) {
  check_overrides(width, height, samples);
  phong::ValidateOptions o;
  o.report_dir = report_dir;
  o.threads = threads;
  o.povray_jobs = povray_jobs;
  std::string json;
  phong::Diagnostics written;
  {
    py::gil_scoped_release release;
    const phong::SceneReport r = phong::validate_scene(scene_file, o, [&](phong::Scene& s) {
      if (width) s.output.width = *width;
      if (height) s.output.height = *height;
      if (samples) s.output.samples = *samples;
    });
    json = phong::scene_report_json(r);
    if (write_reports) written = phong::write_reports({r}, o);
  }
  return py::make_tuple(json, to_list(written));
}

py::list warnings(const phong::Scene& scene, std::optional<int> width, std::optional<int> height) {
  py::list out;
  for (const phong::SceneWarning& w : phong::scene_warnings(scene, output_of(scene, width, height, std::nullopt))) {
    py::dict d;
    d["code"] = w.code;
    d["location"] = w.location;
    d["message"] = w.message;
    d["text"] = w.format();
    out.append(d);
  }
  return out;
}

}  // namespace

PYBIND11_MODULE(_phong, m) {
  m.doc() = "the C++ side of the phong package (use `import phong`)";
  m.attr("MAX_IMAGE_SIDE") = phong::kMaxImageSide;
  m.attr("MAX_SAMPLES") = phong::kMaxSamples;

  py::class_<phong::Scene>(m, "Scene", "a loaded scene (phong.load); read-only")
      .def_property_readonly("source", [](const phong::Scene& s) { return s.source; },
                             "the scene file (mesh paths are relative to its folder)")
      .def_property_readonly("width", [](const phong::Scene& s) { return s.output.width; })
      .def_property_readonly("height", [](const phong::Scene& s) { return s.output.height; })
      .def_property_readonly("samples", [](const phong::Scene& s) { return s.output.samples; })
      .def_property_readonly("object_names", [](const phong::Scene& s) {
        std::vector<std::string> v;
        for (const phong::Object& o : s.objects) v.push_back(o.name);
        return v;
      })
      .def_property_readonly("object_kinds", [](const phong::Scene& s) {
        std::vector<std::string> v;
        for (const phong::Object& o : s.objects) v.push_back(phong::kind_name(o.shape));
        return v;
      })
      .def_property_readonly("light_names", [](const phong::Scene& s) {
        std::vector<std::string> v;
        for (const phong::Light& l : s.lights) v.push_back(l.name);
        return v;
      })
      .def("warnings", &warnings, py::arg("width") = py::none(), py::arg("height") = py::none(),
           "the scene's warnings for likely mistakes (as `phong render` prints them), as dicts")
      .def("__repr__", [](const phong::Scene& s) {
        return "<phong.Scene " + s.source.string() + ": " + std::to_string(s.output.width) + "x" +
               std::to_string(s.output.height) + ", " + std::to_string(s.objects.size()) + " objects, " +
               std::to_string(s.lights.size()) + " lights>";
      });

  m.def("load_file", [](const fs::path& path) {
    phong::LoadResult r;
    {
      py::gil_scoped_release release;
      r = phong::load_scene_file(path);
    }
    return loaded(std::move(r));
  });
  m.def("load_text", [](const std::string& text, const fs::path& path) {
    phong::LoadResult r;
    {
      py::gil_scoped_release release;
      r = phong::load_scene_text(text, path);
    }
    return loaded(std::move(r));
  });
  m.def("render", &render, py::arg("scene"), py::arg("width"), py::arg("height"), py::arg("samples"),
        py::arg("threads"), py::arg("layers"));
  m.def("write", &write_py, py::arg("path"), py::arg("color"), py::arg("layers"), py::arg("bits"));
  m.def("read", &read_py, py::arg("path"));
  m.def("compare", &compare, py::arg("scene"), py::arg("image"), py::arg("encoding"), py::arg("fail"),
        py::arg("warn"), py::arg("fail_percent"), py::arg("samples"), py::arg("threads"), py::arg("report_dir"),
        py::arg("diagnose"));
  m.def("validate", &validate, py::arg("scene"), py::arg("report_dir"), py::arg("write_reports"),
        py::arg("threads"), py::arg("povray_jobs"), py::arg("width"), py::arg("height"), py::arg("samples"));
}
