// `phong explain`: the text and JSON forms of renderer/explain.h's PixelExplanation.
#include "app/explain.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <new>
#include <stdexcept>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "app/json_text.h"
#include "renderer/explain.h"
#include "renderer/render.h"
#include "renderer/render_plan.h"
#include "scene/loader.h"

namespace phong {

namespace {

using json_text::Json;

Json vec(const Vec3& p) { return Json::Array{p.x, p.y, p.z}; }
Json rgb(const std::array<float, 3>& c) { return Json::Array{c[0], c[1], c[2]}; }

// ---- what both forms say about a light ---------------------------------------------------------

const char* light_type(const Light& l) { return l.type == LightType::point ? "point" : "directional"; }

const char* attenuation_name(const Light& l) { return kind_name(l.attenuation); }

Json light_json(const LightExplanation& le, const Light& light) {
  const LightRecord& r = le.record;
  const bool has_direction = r.outcome != LightOutcome::on_surface;
  const bool shadowed = r.outcome == LightOutcome::shadowed;
  return Json::Object{
      {"index", r.index},
      {"name", le.name},
      {"type", light_type(light)},
      {"attenuation", light.type == LightType::point ? Json(attenuation_name(light)) : Json(nullptr)},
      {"outcome", to_string(r.outcome)},
      {"L", has_direction ? vec(r.L) : Json(nullptr)},
      {"d", light.type == LightType::point ? Json(r.d) : Json(nullptr)},
      {"n_dot_l", has_direction ? Json(r.n_dot_l) : Json(nullptr)},
      {"v_dot_r", has_direction ? Json(r.v_dot_r) : Json(nullptr)},
      {"f_att", r.f_att_known ? Json(r.f_att) : Json(nullptr)},
      {"shadow_ray", r.shadow_traced},
      {"shadow_t_max", r.shadow_traced ? Json(r.shadow_t_max) : Json(nullptr)},
      {"shadowed", shadowed},
      {"occluder", le.occluder},
      {"occluder_name", le.occluder_name},
      {"occluder_t", le.occluder >= 0 ? Json(le.occluder_t) : Json(nullptr)},
      {"diffuse", vec(r.diffuse)},
      {"specular", vec(r.specular)},
  };
}

Json sample_json(const SampleExplanation& s, int n, const Scene& scene) {
  Json::Object hit{{"object", s.object}, {"name", s.name}, {"kind", s.kind}};
  if (s.hit) {
    hit.emplace_back("t", s.t);
    hit.emplace_back("point", vec(s.point));
    hit.emplace_back("normal_before_face_forwarding", vec(s.normal_before));
    hit.emplace_back("normal", vec(s.normal));
    hit.emplace_back("face_forwarded", s.flipped);
  } else {
    hit.emplace_back("t", nullptr);
  }
  Json::Array lights;
  for (const LightExplanation& le : s.lights)
    lights.push_back(light_json(le, scene.lights[static_cast<std::size_t>(le.record.index)]));
  return Json::Object{
      {"index", s.l * n + s.k},
      {"k", s.k},
      {"l", s.l},
      {"position", Json::Array{s.px, s.py}},
      {"ray", Json::Object{{"origin", vec(s.ray.origin)}, {"direction", vec(s.ray.direction)}}},
      {"hit", Json(std::move(hit))},
      {"ambient", vec(s.terms.ambient)},
      {"diffuse", vec(s.terms.diffuse)},
      {"specular", vec(s.terms.specular)},
      {"value", vec(s.value)},
      {"lights", Json(std::move(lights))},
  };
}

std::string to_json(const PixelExplanation& e, const std::vector<const SampleExplanation*>& shown,
                    const std::string& scene_file, const Scene& scene, int width, int height) {
  Json::Array samples;
  for (const SampleExplanation* s : shown) samples.push_back(sample_json(*s, e.n, scene));
  const Json root = Json::Object{
      {"scene", scene_file},
      {"x", e.x},
      {"y", e.y},
      {"width", width},
      {"height", height},
      {"samples_per_side", e.n},
      {"value", rgb(e.value)},
      {"mean", vec(e.mean)},
      {"samples", Json(std::move(samples))},
  };
  return json_text::to_text(root) + "\n";
}

// ---- text: aligned, 5 significant digits, the pixel's value with 9 ----------------------------

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}
std::string num(double v) { return std::isinf(v) ? (v > 0 ? "inf" : "-inf") : fmt("%.5g", v); }
std::string vec_text(const Vec3& v) { return "(" + num(v.x) + ", " + num(v.y) + ", " + num(v.z) + ")"; }
std::string quoted(const std::string& name) { return name.empty() ? std::string() : " \"" + name + "\""; }

// `label` padded to `width` characters (UTF-8: "Σ" is one character of two bytes).
std::string padded(const std::string& label, std::size_t width) {
  std::size_t chars = 0;
  for (const char c : label) chars += (static_cast<unsigned char>(c) & 0xC0) != 0x80;
  return label + std::string(chars < width ? width - chars : 0, ' ');
}

void rgb_row(std::string& out, const char* indent, const std::string& label, const Vec3& c) {
  char buf[160];
  std::snprintf(buf, sizeof buf, " %12.5g %12.5g %12.5g\n", c.x, c.y, c.z);
  out += indent + padded(label, 10) + buf;
}


std::string object_text(int object, const std::string& name, const Scene& scene) {
  if (object < 0) return "nothing";
  return "object " + std::to_string(object) + quoted(name) + " (" +
         kind_name(scene.objects[static_cast<std::size_t>(object)].shape) + ")";
}

void light_text(std::string& out, const LightExplanation& le, const Light& light, const Scene& scene) {
  const LightRecord& r = le.record;
  std::string head = "  light " + std::to_string(r.index) + quoted(le.name) + " (" + light_type(light);
  if (light.type == LightType::point) head += std::string(", ") + attenuation_name(light);
  head += light.shadows ? ")" : ", no shadows)";
  std::string verdict;
  switch (r.outcome) {
    case LightOutcome::lit: verdict = "lit"; break;
    case LightOutcome::on_surface: verdict = "contributes nothing: the light is on the surface (d = 0)"; break;
    case LightOutcome::behind:
      verdict = "contributes nothing: behind the surface (N·L = " + num(r.n_dot_l) + " ≤ 0), no shadow ray";
      break;
    case LightOutcome::out_of_range:
      verdict = "contributes nothing: at or beyond the windowed light's radius (f_att = 0), no shadow ray";
      break;
    case LightOutcome::shadowed: verdict = "contributes nothing: shadowed"; break;
  }
  out += head + ": " + verdict + "\n";
  if (r.outcome != LightOutcome::on_surface) {
    out += "           L " + vec_text(r.L) + "  d " + num(r.d) + "  N·L " + num(r.n_dot_l) + "  V·R " +
           num(r.v_dot_r) + "  f_att " + (r.f_att_known ? num(r.f_att) : std::string("(not reached)")) + "\n";
  }
  if (r.shadow_traced) {
    out += "           shadow ray over (ε, " + num(r.shadow_t_max) + "): ";
    if (r.outcome == LightOutcome::shadowed)
      out += le.occluder >= 0 ? "blocked, nearest occluder " + object_text(le.occluder, le.occluder_name, scene) +
                                    " at t " + num(le.occluder_t) + "\n"
                              : "blocked\n";
    else
      out += "reaches the light\n";
  } else if (r.outcome == LightOutcome::lit) {
    out += std::string("           no shadow ray (") + (light.shadows ? "not needed" : "the light casts no shadows") +
           ")\n";
  }
  if (r.outcome == LightOutcome::lit) {
    rgb_row(out, "           ", "diffuse", r.diffuse);
    rgb_row(out, "           ", "specular", r.specular);
  }
}

std::string to_text(const PixelExplanation& e, const std::vector<const SampleExplanation*>& shown,
                    const std::string& scene_file, const Scene& scene, int width, int height) {
  std::string out;
  char buf[256];
  std::snprintf(buf, sizeof buf, "%s: pixel (%d, %d) of %dx%d, %d×%d sample%s\n", scene_file.c_str(), e.x, e.y, width,
                height, e.n, e.n, e.n * e.n == 1 ? "" : "s");
  out += buf;
  std::snprintf(buf, sizeof buf, "value  %.9g %.9g %.9g  (RGB as rendered: the mean of the %d sample%s)\n",
                static_cast<double>(e.value[0]), static_cast<double>(e.value[1]), static_cast<double>(e.value[2]),
                e.n * e.n, e.n * e.n == 1 ? "" : "s");
  out += buf;
  for (const SampleExplanation* sp : shown) {
    const SampleExplanation& s = *sp;
    out += "\nsample " + std::to_string(s.l * e.n + s.k) + " (column " + std::to_string(s.k) + ", row " +
           std::to_string(s.l) + ") at (" + fmt("%.6g", s.px) + ", " + fmt("%.6g", s.py) + ")\n";
    out += "  ray      origin " + vec_text(s.ray.origin) + "  direction " + vec_text(s.ray.direction) + "\n";
    if (!s.hit) {
      out += "  hit      nothing: the background\n";
      rgb_row(out, "  ", "value", s.value);
      continue;
    }
    out += "  hit      " + object_text(s.object, s.name, scene) + " at t " + num(s.t) + "\n";
    out += "           point " + vec_text(s.point) + "\n";
    out += "           normal " + vec_text(s.normal) +
           (s.flipped ? "  (face-forwarded from " + vec_text(s.normal_before) + ")" : std::string("  (faces the viewer as is)")) +
           "\n";
    for (const LightExplanation& le : s.lights) light_text(out, le, scene.lights[static_cast<std::size_t>(le.record.index)], scene);
    out += "  " + std::string(10, ' ') + "            R            G            B\n";
    rgb_row(out, "  ", "ambient", s.terms.ambient);
    rgb_row(out, "  ", "Σ diffuse", s.terms.diffuse);
    rgb_row(out, "  ", "Σ specular", s.terms.specular);
    rgb_row(out, "  ", "value", s.value);
  }
  if (shown.size() > 1) {
    out += "\n";
    rgb_row(out, "", "Σ samples", e.sum);
    std::snprintf(buf, sizeof buf, "%-10s %12.9g %12.9g %12.9g  (Σ / %d, as float)\n", "pixel",
                  static_cast<double>(e.value[0]), static_cast<double>(e.value[1]), static_cast<double>(e.value[2]),
                  e.n * e.n);
    out += buf;
  }
  return out;
}

int report(const Diagnostics& errors) {
  std::fputs(format(errors).c_str(), stderr);
  return errors.empty() ? 0 : 1;
}

}  // namespace

ExplainCommand::ExplainCommand(CLI::App& app) {
  cmd_ = app.add_subcommand("explain", "everything phong computed for one pixel: samples, rays, hits, lights, terms");
  cmd_->add_option("scene", scene_, "scene file (JSON)")->required();
  cmd_->add_option("x", x_, "pixel column, 0 at the left")->required()->check(whole_number());
  cmd_->add_option("y", y_, "pixel row, 0 at the top")->required()->check(whole_number());
  cmd_->add_option("--sample", sample_, "only sample K (0-based, row-major in the N×N grid)")->check(whole_number());
  cmd_->add_flag("--json", json_, "write JSON (numbers round-trip exactly)");
  overrides_.add_to(cmd_);
}

int ExplainCommand::run() const {
  LoadResult loaded = load_scene_file(scene_);
  if (!loaded.ok()) return report(loaded.errors);
  Scene& scene = loaded.scene;
  overrides_.apply(scene);
  if (const Diagnostics e = image_size_problem(scene.source, scene.output, overrides_.size_options()); !e.empty())
    return report(e);
  const Output& o = scene.output;
  if (x_ < 0 || x_ >= o.width || y_ < 0 || y_ >= o.height)
    return report({{scene_, "pixel (" + std::to_string(x_) + ", " + std::to_string(y_) + ") is outside the " +
                                std::to_string(o.width) + "x" + std::to_string(o.height) + " image: x must be in 0…" +
                                std::to_string(o.width - 1) + " and y in 0…" + std::to_string(o.height - 1)}});
  const int count = o.samples * o.samples;
  if (sample_ && (*sample_ < 0 || *sample_ >= count))
    return report({{"--sample " + std::to_string(*sample_),
                    "the pixel has " + std::to_string(o.samples) + "×" + std::to_string(o.samples) + " = " +
                        std::to_string(count) + " sample" + (count == 1 ? "" : "s") + ": K must be in 0…" +
                        std::to_string(count - 1)}});
  PixelExplanation e;
  try {
    const RenderPlan plan = compile(scene, scene.output);
    e = explain_pixel(plan, x_, y_);
  } catch (const std::bad_alloc&) {
    return report({{scene_, "out of memory compiling it: explain it on a machine with more memory"}});
  } catch (const std::length_error& err) {
    return report({{scene_, err.what()}});
  }
  add_names(e, scene);
  std::vector<const SampleExplanation*> shown;
  for (const SampleExplanation& s : e.samples)
    if (!sample_ || s.l * e.n + s.k == *sample_) shown.push_back(&s);
  const std::string text =
      json_ ? to_json(e, shown, scene_, scene, o.width, o.height) : to_text(e, shown, scene_, scene, o.width, o.height);
  std::fputs(text.c_str(), stdout);
  return std::fflush(stdout) == 0 ? 0 : 1;
}

}  // namespace phong
