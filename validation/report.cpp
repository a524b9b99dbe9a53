// Reports of a validation run. Per scene: report.json, which carries everything any other
// report shows, and report.md rendered from it. Over every scene in the folder: index.md and a
// self-contained index.html (inline CSS, images by relative path, no script), both rebuilt from
// the folder's report.json files, so separate runs into one folder (ctest's one test per
// scene) share one index. The images themselves are the harness's; this file only links them,
// and only those the scene's report says were written.
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <optional>
#include <sstream>

#include <nlohmann/json.hpp>

#include "scene/file_io.h"
#include "validation/compare_image.h"
#include "validation/harness.h"

namespace phong {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// report.json's layout: a new key keeps the version, a key changed or removed bumps it.
constexpr const char* kReportFormat = "phong-validation-report";
constexpr int kReportVersion = 2;
constexpr const char* kPixelOrigin = "pixel (x, y): x from the left, y from the top, 0-based";
constexpr const char* kPixelOriginSentence = "Pixel (x, y): x from the left, y from the top, 0-based.";
constexpr std::size_t kFindingsShown = 50;  // per scene in report.md and index.html; report.json has all

// OIIO's "inferno" (the heatmap's colour map) at every 16th of full scale, sRGB-encoded as the
// heatmap writes it: the same ramp as the PNG's legend strip.
constexpr const char* kInferno[] = {"#000004", "#0b0724", "#210c4a", "#3d0965", "#57106e", "#71196e",
                                    "#8a226a", "#a32c61", "#bc3754", "#d24644", "#e45a31", "#f1731d",
                                    "#f98e09", "#fcac11", "#f9cb35", "#f2ea69", "#fcffa4"};

const char* const kImages[][2] = {{"phong.png", "phong"}, {"povray.png", "POV-Ray 3.7"}, {"heatmap.png", "difference"}};

// ---- report.json: SceneReport → JSON ----------------------------------------------------------

json to_json(const ErrorStats& s) {
  json over = json::object();
  for (const ThresholdCount& t : s.over) {
    std::ostringstream key;
    key << t.threshold;
    over[key.str()] = t.pixels;
  }
  return {{"pixels", s.pixels}, {"mean_lsb", s.mean}, {"rms_lsb", s.rms}, {"max_lsb", s.max},
          {"max_at", {s.max_x, s.max_y, s.max_channel}}, {"psnr_db", std::isfinite(s.psnr) ? json(s.psnr) : json("inf")},
          {"pixels_over_lsb", over}};
}

std::string hex_colour(const float rgb[3]) {
  char s[8];
  std::snprintf(s, sizeof s, "#%02x%02x%02x", static_cast<int>(std::lround(std::clamp(rgb[0], 0.0f, 1.0f) * 255)),
                static_cast<int>(std::lround(std::clamp(rgb[1], 0.0f, 1.0f) * 255)),
                static_cast<int>(std::lround(std::clamp(rgb[2], 0.0f, 1.0f) * 255)));
  return s;
}

// A word for the shell: quoted unless made only of characters no shell treats specially.
std::string shell_word(const std::string& s) {
  const bool plain = !s.empty() && std::all_of(s.begin(), s.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || std::string_view("/._-+:,=@%").find(c) != std::string_view::npos;
  });
  if (plain) return s;
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string explain_command(const SceneReport& r, int x, int y) {
  return "phong explain " + shell_word(r.scene.string()) + " " + std::to_string(x) + " " + std::to_string(y) +
         r.explain_options;
}

std::string name_at(const std::vector<std::string>& names, int k) {
  return k >= 0 && static_cast<std::size_t>(k) < names.size() ? names[static_cast<std::size_t>(k)] : std::string();
}

// The heatmap's colour of each class (heatmap_classes() has entry k − 1 for PixelClass k).
json heatmap_json() {
  json classes = json::array();
  const std::span<const HeatmapClass> drawn = heatmap_classes();
  for (int k = 1; k < kPixelClassCount; ++k) {
    const auto c = static_cast<PixelClass>(k);
    const std::size_t i = static_cast<std::size_t>(k - 1);
    classes.push_back({{"pixel_class", to_string(c)}, {"colour", i < drawn.size() ? hex_colour(drawn[i].rgb) : "#808080"},
                       {"meaning", describe(c)}});
  }
  return {{"file", "heatmap.png"},
          {"value", "the largest channel difference |phong − POV-Ray| of the whole image"},
          {"colour_map", "inferno"},
          {"full_scale_lsb", kHeatmapFullScaleLsb},
          {"legend_strip", "below the image, where it is at least 96 pixels wide: the ramp from 0 to full scale "
                           "with a tick every quarter, and the colour of each class the image shows"},
          {"classes", classes}};
}

json to_json(const SceneReport& r) {
  json comparisons = json::array();
  for (const Comparison& c : r.comparisons)
    comparisons.push_back({{"name", c.name}, {"light", c.light}, {"light_name", name_at(r.light_names, c.light)},
                           {"passed", c.passed}, {"tolerance_lsb", c.tolerance}, {"tolerance_reason", c.tolerance_reason},
                           {"interior", to_json(c.stats)},
                           {"explain", !c.passed && c.stats.max_x >= 0 ? explain_command(r, c.stats.max_x, c.stats.max_y)
                                                                       : std::string()}});
  json classes = json::array();
  for (const ClassCount& c : r.classes)
    classes.push_back({{"pixel_class", to_string(c.pixel_class)}, {"pixels", c.pixels}, {"fraction", c.fraction},
                       {"limit", c.limit}, {"passed", c.passed}, {"meaning", describe(c.pixel_class)}});
  json findings = json::array();
  for (const PixelFinding& f : r.findings) {
    static const char* const channel_names[] = {"R", "G", "B"};
    findings.push_back({{"comparison", f.comparison}, {"pixel_class", f.pixel_class}, {"x", f.x}, {"y", f.y},
                        {"channel", f.channel},
                        {"channel_name", f.channel >= 0 && f.channel < 3 ? channel_names[f.channel] : ""},
                        {"phong", f.phong}, {"povray", f.povray}, {"error_lsb", f.error_lsb}, {"light", f.light},
                        {"light_name", name_at(r.light_names, f.light)}, {"objects", f.objects},
                        {"explain", explain_command(r, f.x, f.y)}});
  }
  std::vector<std::string> files = r.files;
  for (const char* own : {"report.json", "report.md"})
    if (std::find(files.begin(), files.end(), own) == files.end()) files.push_back(own);
  return {{"format", kReportFormat}, {"version", kReportVersion}, {"name", r.name}, {"scene", r.scene.string()},
          {"status", to_string(r.status)}, {"passed", r.passed}, {"error", r.error}, {"width", r.width},
          {"height", r.height}, {"samples", r.samples}, {"range", r.range}, {"lsb", r.range / 65535.0},
          {"export_scale", r.export_scale}, {"pixel_origin", kPixelOrigin}, {"pixels", r.pixels},
          {"silhouette_pixels", r.silhouette_pixels}, {"silhouette_fraction", r.silhouette_fraction},
          {"max_silhouette_fraction", kMaxSilhouetteFraction}, {"classes", classes}, {"comparisons", comparisons},
          {"findings", findings},
          {"names", {{"objects", r.object_names}, {"object_kinds", r.object_kinds}, {"materials", r.material_names},
                     {"lights", r.light_names}}},
          {"approximations", r.approximations}, {"files", files}, {"heatmap", heatmap_json()},
          {"phong_seconds", r.phong_seconds}, {"povray_seconds", r.povray_seconds}, {"povray_runs", r.povray_runs}};
}

// ---- reading report.json back (also those of older versions) ----------------------------------

std::string fixed(double v, int digits) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(digits);
  s << v;
  return s.str();
}

std::string percent(double fraction) { return fixed(100 * fraction, 3) + " %"; }

std::string text(const json& j, const char* key) {
  const auto it = j.find(key);
  return it != j.end() && it->is_string() ? it->get<std::string>() : std::string();
}

double number(const json& j, const char* key, double fallback = 0) {
  const auto it = j.find(key);
  return it != j.end() && it->is_number() ? it->get<double>() : fallback;
}

long long integer(const json& j, const char* key, long long fallback = 0) {
  const auto it = j.find(key);
  return it != j.end() && it->is_number() ? it->get<long long>() : fallback;
}

bool flag(const json& j, const char* key) {
  const auto it = j.find(key);
  return it != j.end() && it->is_boolean() && it->get<bool>();
}

const json& array(const json& j, const char* key) {
  static const json empty = json::array();
  const auto it = j.find(key);
  return it != j.end() && it->is_array() ? *it : empty;
}

std::string status_of(const json& r) {
  std::string s = text(r, "status");
  if (s.empty()) s = !text(r, "error").empty() ? "ERROR" : flag(r, "passed") ? "PASS" : "FAIL";  // version 1
  return s;
}

bool listed(const json& r, const std::string& file) {
  for (const json& f : array(r, "files"))
    if (f.is_string() && f.get<std::string>() == file) return true;
  return false;
}

// One Markdown table row of the listed images (file, title), titles as the header; "" if none.
template <class Images>
std::string md_image_row(const json& r, const Images& all) {
  std::vector<std::pair<std::string, std::string>> images;
  for (const auto& [file, title] : all)
    if (listed(r, file)) images.emplace_back(file, title);
  if (images.empty()) return {};
  std::ostringstream md;
  for (const auto& im : images) md << "| " << im.second << " ";
  md << "|\n";
  for (std::size_t i = 0; i < images.size(); ++i) md << "|---";
  md << "|\n";
  for (const auto& im : images) md << "| ![" << im.second << "](" << im.first << ") ";
  md << "|\n\n";
  return md.str();
}

// "light 1 diffuse" → "light 1 (key) diffuse" where the scene names light 1 "key".
std::string comparison_label(const json& c) {
  const std::string name = text(c, "name"), light_name = text(c, "light_name");
  const long long light = integer(c, "light", -1);
  const std::string prefix = "light " + std::to_string(light);
  if (light < 0 || light_name.empty() || name.rfind(prefix, 0) != 0) return name;
  return prefix + " (" + light_name + ")" + name.substr(prefix.size());
}

std::string light_label(const json& f) {
  const long long light = integer(f, "light", -1);
  if (light < 0) return "–";
  const std::string n = text(f, "light_name");
  return "light " + std::to_string(light) + (n.empty() ? "" : " (" + n + ")");
}

std::string joined(const json& list, const std::string& sep) {
  std::string s;
  for (const json& v : list)
    if (v.is_string()) s += (s.empty() ? "" : sep) + v.get<std::string>();
  return s;
}

// Display labels of the scene's objects, materials or lights: the name, or its JSON pointer.
std::vector<std::string> labels(const json& r, const char* kind) {
  std::vector<std::string> out;
  const auto all = r.find("names");
  if (all == r.end() || !all->is_object()) return out;
  const json& names = array(*all, kind);
  const json& kinds = array(*all, std::string(kind) == "objects" ? "object_kinds" : "");
  for (std::size_t k = 0; k < names.size(); ++k) {
    const std::string n = names[k].is_string() ? names[k].get<std::string>() : std::string();
    std::string fallback = std::string(kind) + "/" + std::to_string(k);
    if (k < kinds.size() && kinds[k].is_string()) fallback += " (" + kinds[k].get<std::string>() + ")";
    out.push_back(n.empty() ? fallback : n);
  }
  return out;
}

struct Worst {
  std::string name;
  double max = 0;
  bool found = false;
};

// The whole image's largest error.
double image_max(const json& r) {
  for (const json& c : array(r, "comparisons"))
    if (text(c, "name") == "image") return number(c.value("interior", json::object()), "max_lsb");
  return 0;
}

// The single layer (ambient, one light, one term) with the largest error; the image where it is
// the only comparison.
Worst worst_layer(const json& r) {
  Worst w;
  for (const json& c : array(r, "comparisons")) {
    const double m = number(c.value("interior", json::object()), "max_lsb");
    if (text(c, "name") == "image" && array(r, "comparisons").size() > 1) continue;
    if (!w.found || m > w.max) w = {comparison_label(c), m, true};
  }
  return w;
}

// The classes of the heatmap, with their colours (from the report, or today's if it has none).
json heatmap_of(const json& r) {
  const auto it = r.find("heatmap");
  return it != r.end() && it->is_object() ? *it : heatmap_json();
}

std::string colour_of(const json& heatmap, const std::string& pixel_class) {
  for (const json& c : array(heatmap, "classes"))
    if (text(c, "pixel_class") == pixel_class) return text(c, "colour");
  return "#808080";
}

std::vector<std::string> class_names() {
  std::vector<std::string> names;
  for (int k = 1; k < kPixelClassCount; ++k) names.push_back(to_string(static_cast<PixelClass>(k)));
  return names;
}

const json* class_count(const json& r, const std::string& pixel_class) {
  for (const json& c : array(r, "classes"))
    if (text(c, "pixel_class") == pixel_class) return &c;
  return nullptr;
}

// Why a scene failed, in one line per reason.
std::vector<std::string> failure_reasons(const json& r) {
  std::vector<std::string> why;
  for (const json& c : array(r, "comparisons"))
    if (!flag(c, "passed"))
      why.push_back(comparison_label(c) + ": max " + fixed(number(c.value("interior", json::object()), "max_lsb"), 3) +
                    " LSB > tolerance " + fixed(number(c, "tolerance_lsb"), 2) + " LSB");
  for (const json& c : array(r, "classes"))
    if (!flag(c, "passed"))
      why.push_back(text(c, "pixel_class") + " pixels: " + percent(number(c, "fraction")) + " of the image > limit " +
                    percent(number(c, "limit")));
  if (array(r, "classes").empty() && number(r, "silhouette_fraction") > number(r, "max_silhouette_fraction", 1))
    why.push_back("silhouette pixels: " + percent(number(r, "silhouette_fraction")) + " of the image > limit " +
                  percent(number(r, "max_silhouette_fraction")));
  return why;
}

// "(x, y)" of a comparison's largest error.
std::string max_at(const json& stats) {
  const auto it = stats.find("max_at");
  if (it == stats.end() || !it->is_array() || it->size() < 2 || !(*it)[0].is_number() || !(*it)[1].is_number())
    return "–";
  if ((*it)[0].get<long long>() < 0) return "–";  // no error anywhere
  return "(" + std::to_string((*it)[0].get<long long>()) + ", " + std::to_string((*it)[1].get<long long>()) + ")";
}

// Where each tolerance comes from: once for all comparisons if they share a reason, else at
// every comparison whose reason differs from the one before.
std::string tolerances_text(const json& r) {
  const json& comparisons = array(r, "comparisons");
  bool shared = true;
  for (const json& c : comparisons) shared = shared && text(c, "tolerance_reason") == text(comparisons[0], "tolerance_reason");
  if (comparisons.empty()) return "";
  if (shared) return "Tolerance of every comparison: " + text(comparisons[0], "tolerance_reason") + ".";
  std::string out = "Tolerances: ", last;
  bool first = true;
  for (const json& c : comparisons) {
    const std::string reason = text(c, "tolerance_reason");
    if (!first && reason == last) continue;
    out += (first ? "" : "; ") + comparison_label(c) + ": " + reason;
    last = reason;
    first = false;
  }
  return out + ".";
}

bool any_explain(const json& r) {
  for (const json& c : array(r, "comparisons"))
    if (!text(c, "explain").empty()) return true;
  return false;
}

// An error's gist for a summary: its first line, and the next one where the first announces it.
std::string error_summary(const std::string& s) {
  const std::size_t end = s.find('\n');
  std::string line = s.substr(0, end);
  if (end != std::string::npos && !line.empty() && line.back() == ':') {
    const std::size_t next = s.find('\n', end + 1);
    line += " " + s.substr(end + 1, next == std::string::npos ? std::string::npos : next - end - 1);
  }
  return line;
}

// A relative URL of a file in the report folder (each path segment percent-encoded).
std::string url(const std::string& path) {
  std::string out;
  for (unsigned char c : path) {
    if (std::isalnum(c) || std::string_view("/._-~").find(static_cast<char>(c)) != std::string_view::npos) {
      out += static_cast<char>(c);
    } else {
      char hex[4];
      std::snprintf(hex, sizeof hex, "%%%02X", c);
      out += hex;
    }
  }
  return out;
}

// ---- report.md ---------------------------------------------------------------------------------

// Markdown text in a table cell: no line breaks, no bare pipes, no HTML tags.
std::string cell(const std::string& s) {
  std::string out;
  for (char c : s) switch (c) {
      case '|': out += "\\|"; break;
      case '\n': out += " "; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      default: out += c;
    }
  return out;
}

// A value in scene units, to enough digits to show a difference of one LSB.
std::string value_text(double v) {
  std::ostringstream s;
  s.precision(8);
  s << v;
  return s.str();
}

std::string md_heatmap_legend(const json& heatmap) {
  std::ostringstream md;
  const double full = number(heatmap, "full_scale_lsb", kHeatmapFullScaleLsb);
  md << "Heatmap: " << text(heatmap, "value") << ", through the " << text(heatmap, "colour_map")
     << " colour map from black (0) to yellow (≥ " << fixed(full, 0) << " LSB); the strip below the image shows the ramp "
     << "with a tick every " << fixed(full / 4, 0) << " LSB. Pixels left out of the comparison are drawn in their "
     << "class's colour: ";
  bool first = true;
  for (const json& c : array(heatmap, "classes")) {
    md << (first ? "" : ", ") << text(c, "pixel_class") << " " << text(c, "colour");
    first = false;
  }
  md << ".\n";
  return md.str();
}

std::string markdown(const json& r, const fs::path& dir) {
  std::ostringstream md;
  const std::string status = status_of(r);
  const std::string scene = text(r, "scene");
  md << "# " << text(r, "name") << ": " << status << "\n\n";
  md << "Scene `" << scene << "`";
  if (integer(r, "width") > 0)
    md << ", " << integer(r, "width") << "×" << integer(r, "height") << " pixels, " << integer(r, "samples") << "×"
       << integer(r, "samples") << " samples per pixel";
  md << ".\n\n";
  if (status == "ERROR") {
    md << "The scene could not be validated:\n\n```\n" << text(r, "error");
    if (text(r, "error").empty() || text(r, "error").back() != '\n') md << "\n";
    md << "```\n\n";
  } else if (status == "FAIL") {
    md << "Failed:\n\n";
    for (const std::string& why : failure_reasons(r)) md << "* " << why << "\n";
    md << "\n";
  } else {
    md << "Every comparison is within its tolerance on interior pixels, and every class of excluded pixels within "
          "its limit.\n\n";
  }

  md << md_image_row(r, kImages);
  if (listed(r, "heatmap.png")) md << md_heatmap_legend(heatmap_of(r)) << "\n";
  if (status == "ERROR") {
    const json& files = array(r, "files");
    md << "Files written:";
    for (const json& f : files)
      if (f.is_string()) md << " [" << f.get<std::string>() << "](" << f.get<std::string>() << ")";
    md << "\n";
    return md.str();
  }

  md << "Values compared as 16-bit samples of value/" << number(r, "range", 1) << " (1 LSB = " << number(r, "lsb")
     << "); POV-Ray scene scaled by " << number(r, "export_scale", 1) << " for export. "
     << kPixelOriginSentence << "\n\n";

  md << "## Pixel classes\n\n| class | pixels | % of image | limit | result | meaning |\n|---|---|---|---|---|---|\n";
  long long excluded = 0;
  for (const json& c : array(r, "classes")) excluded += integer(c, "pixels");
  const long long pixels = integer(r, "pixels");
  md << "| interior | " << pixels - excluded << " | "
     << percent(pixels > 0 ? static_cast<double>(pixels - excluded) / static_cast<double>(pixels) : 0) << " | – | "
     << "compared | " << cell(describe(PixelClass::interior)) << " |\n";
  for (const json& c : array(r, "classes"))
    md << "| " << text(c, "pixel_class") << " | " << integer(c, "pixels") << " | " << percent(number(c, "fraction"))
       << " | " << percent(number(c, "limit")) << " | " << (flag(c, "passed") ? "pass" : "**FAIL**") << " | "
       << cell(text(c, "meaning")) << " |\n";
  if (array(r, "classes").empty())
    md << "| silhouette | " << integer(r, "silhouette_pixels") << " | " << percent(number(r, "silhouette_fraction"))
       << " | " << percent(number(r, "max_silhouette_fraction")) << " | – | " << cell(describe(PixelClass::silhouette))
       << " |\n";

  const bool inspect = any_explain(r);
  md << "\n## Comparisons\n\nInterior pixels only; errors in LSB.\n\n"
     << "| comparison | result | max (LSB) | at (x, y) | mean | RMS | PSNR dB | > 0.5 | > 1 | > 2 | tolerance |"
     << (inspect ? " inspect |" : "") << "\n|---|---|---|---|---|---|---|---|---|---|---|" << (inspect ? "---|" : "")
     << "\n";
  for (const json& c : array(r, "comparisons")) {
    const json s = c.value("interior", json::object());
    const json over = s.value("pixels_over_lsb", json::object());
    md << "| " << cell(comparison_label(c)) << " | " << (flag(c, "passed") ? "pass" : "**FAIL**") << " | "
       << fixed(number(s, "max_lsb"), 3) << " | " << max_at(s) << " | "
       << fixed(number(s, "mean_lsb"), 4) << " | " << fixed(number(s, "rms_lsb"), 4) << " | "
       << (s.value("psnr_db", json()).is_number() ? fixed(number(s, "psnr_db"), 1) : "∞");
    for (const char* t : {"0.5", "1", "2"}) md << " | " << integer(over, t);
    md << " | " << fixed(number(c, "tolerance_lsb"), 2) << " |";
    if (inspect) md << " " << (text(c, "explain").empty() ? "" : "`" + text(c, "explain") + "`") << " |";
    md << "\n";
  }
  md << "\n" << tolerances_text(r) << "\n";

  const json& findings = array(r, "findings");
  if (!findings.empty()) {
    md << "\n## Failing pixels\n\nThe worst first. " << kPixelOriginSentence << " Values in scene units; inspect a pixel with "
       << "the command beside it.\n\n"
       << "| comparison | class | pixel (x, y) | channel | phong | POV-Ray | error (LSB) | light | objects | inspect |\n"
       << "|---|---|---|---|---|---|---|---|---|---|\n";
    for (std::size_t i = 0; i < findings.size() && i < kFindingsShown; ++i) {
      const json& f = findings[i];
      md << "| " << cell(text(f, "comparison")) << " | " << text(f, "pixel_class") << " | (" << integer(f, "x") << ", "
         << integer(f, "y") << ") | " << text(f, "channel_name") << " | " << value_text(number(f, "phong")) << " | "
         << value_text(number(f, "povray")) << " | " << fixed(number(f, "error_lsb"), 3) << " | " << cell(light_label(f)) << " | "
         << cell(joined(array(f, "objects"), ", ")) << " | `" << text(f, "explain") << "` |\n";
    }
    if (findings.size() > kFindingsShown)
      md << "\n" << findings.size() - kFindingsShown << " more in report.json.\n";
  }

  const std::vector<std::string> objects = labels(r, "objects"), materials = labels(r, "materials"),
                                 lights = labels(r, "lights");
  if (!objects.empty() || !lights.empty()) {
    md << "\n## Scene\n\n";
    const auto list = [&](const char* title, const std::vector<std::string>& l) {
      if (l.empty()) return;
      md << "* " << title << ":";
      for (std::size_t k = 0; k < l.size(); ++k) md << (k ? ", " : " ") << k << " " << cell(l[k]);
      md << "\n";
    };
    list("objects", objects);
    list("materials", materials);
    list("lights", lights);
  }
  if (!array(r, "approximations").empty()) {
    md << "\n## Approximations in the export\n\n";
    for (const json& a : array(r, "approximations")) md << "* " << a.get<std::string>() << "\n";
  }
  md << "\n## Files\n\n";
  for (const json& f : array(r, "files")) {
    if (!f.is_string()) continue;
    const std::string file = f.get<std::string>();
    const bool own = file == "report.md" || file == "report.json";  // being written
    md << "[" << file << "](" << url(file) << ")" << (own || fs::exists(dir / file) ? "" : " (missing)") << " ";
  }
  md << "\n\nphong " << fixed(number(r, "phong_seconds"), 2) << " s, POV-Ray " << fixed(number(r, "povray_seconds"), 2)
     << " s";
  if (integer(r, "povray_runs") > 0) md << " (" << integer(r, "povray_runs") << " runs)";
  md << ".\n";
  return md.str();
}

// ---- index.html --------------------------------------------------------------------------------

std::string esc(const std::string& s) {
  std::string out;
  for (char c : s) switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  return out;
}

std::string anchor(const std::string& name) { return "scene-" + url(name); }

std::string badge(const std::string& status) {
  return "<span class=\"badge " + esc(status) + "\">" + esc(status) + "</span>";
}

constexpr const char* kCss = R"(
body { font: 14px/1.45 system-ui, -apple-system, "Segoe UI", "DejaVu Sans", sans-serif; color: #1d1d1f;
       margin: 0 auto; padding: 1em 2em 4em; max-width: 1280px; background: #fff; }
h1 { font-size: 1.6em; margin: 0.4em 0; } h2 { font-size: 1.3em; margin: 0; }
h3 { font-size: 1.05em; margin: 1.2em 0 0.4em; }
code, pre { font: 12px/1.4 "DejaVu Sans Mono", ui-monospace, monospace; }
pre { background: #f6f6f6; border: 1px solid #ddd; padding: 0.6em 0.8em; overflow-x: auto; white-space: pre-wrap; }
table { border-collapse: collapse; margin: 0.3em 0 0.8em; }
th, td { border: 1px solid #d6d6d6; padding: 0.2em 0.55em; text-align: left; vertical-align: top; }
th { background: #f1f1f3; font-weight: 600; }
td.num { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; }
tr.bad td { background: #fff1f0; }
.badge { display: inline-block; min-width: 3.6em; text-align: center; border-radius: 3px; padding: 0 0.4em;
         font-weight: 700; font-size: 0.85em; color: #fff; }
.badge.PASS { background: #1f7a3a; } .badge.FAIL { background: #c62828; } .badge.ERROR { background: #8e44ad; }
.note { color: #555; }
.totals { font-size: 1.1em; font-weight: 600; }
section.scene { border-top: 2px solid #e3e3e6; margin-top: 2em; padding-top: 1em; }
section.scene > header { display: flex; gap: 0.8em; align-items: baseline; flex-wrap: wrap; }
.images { display: flex; gap: 14px; flex-wrap: wrap; align-items: flex-start; margin: 0.8em 0; }
.images figure { margin: 0; }
.images img { display: block; image-rendering: pixelated; border: 1px solid #ccc; background: #222; }
.images figcaption { font-size: 0.9em; color: #444; margin-top: 0.2em; }
.missing { border: 1px dashed #c62828; color: #c62828; padding: 1em; font-size: 0.9em; }
.legend { display: flex; gap: 2em; flex-wrap: wrap; align-items: flex-start; margin: 0.5em 0 1em; }
.ramp { width: 340px; }
.ramp .bar { height: 16px; border: 1px solid #666; }
.ramp .ticks { display: flex; justify-content: space-between; font-size: 0.85em; }
.swatch { display: inline-block; width: 0.95em; height: 0.95em; border: 1px solid #666; vertical-align: -0.12em;
          margin-right: 0.35em; }
ul.classes { margin: 0; padding: 0; list-style: none; } ul.classes li { margin: 0.1em 0; }
td.class, td.nw, th { white-space: nowrap; }
td.cmd { min-width: 16em; }
div.scroll { overflow-x: auto; }
)";

std::string html_ramp(const json& heatmap) {
  std::ostringstream h;
  const double full = number(heatmap, "full_scale_lsb", kHeatmapFullScaleLsb);
  h << "<div class=\"ramp\"><div class=\"bar\" style=\"background: linear-gradient(to right";
  for (const char* c : kInferno) h << ", " << c;
  h << ")\"></div><div class=\"ticks\">";
  for (int q = 0; q <= 4; ++q) h << "<span>" << (q == 4 ? "≥ " : "") << fixed(full * q / 4, full < 4 ? 1 : 0) << "</span>";
  h << "</div><div class=\"note\">LSB: the largest channel difference</div></div>";
  return h.str();
}

// The heatmap's classes; with `only` set, those of its names alone.
std::string html_class_list(const json& heatmap, bool meanings, const std::vector<std::string>* only = nullptr) {
  std::ostringstream h;
  h << "<ul class=\"classes\">";
  for (const json& c : array(heatmap, "classes")) {
    if (only && std::find(only->begin(), only->end(), text(c, "pixel_class")) == only->end()) continue;
    h << "<li><span class=\"swatch\" style=\"background: " << esc(text(c, "colour")) << "\"></span><b>"
      << esc(text(c, "pixel_class")) << "</b>";
    if (meanings) h << ": " << esc(text(c, "meaning"));
    h << "</li>";
  }
  h << "</ul>";
  return h.str();
}

std::string html_legend(const json& heatmap, bool meanings, const std::vector<std::string>* only = nullptr) {
  return "<div class=\"legend\">" + html_ramp(heatmap) + html_class_list(heatmap, meanings, only) + "</div>";
}

// The classes a scene's heatmap shows (those with pixels), or null where the report does not say.
std::optional<std::vector<std::string>> classes_shown(const json& r) {
  if (array(r, "classes").empty()) return std::nullopt;
  std::vector<std::string> shown;
  for (const json& c : array(r, "classes"))
    if (integer(c, "pixels") > 0) shown.push_back(text(c, "pixel_class"));
  return shown;
}

std::string td(const std::string& s, bool num = false) {
  return std::string(num ? "<td class=\"num\">" : "<td>") + s + "</td>";
}

std::string html_scene(const json& r, const std::string& name, const fs::path& dir) {
  std::ostringstream h;
  const std::string status = status_of(r), base = url(name) + "/";
  h << "<section class=\"scene\" id=\"" << anchor(name) << "\">\n<header><h2>" << esc(name) << "</h2>" << badge(status)
    << "<span class=\"note\"><code>" << esc(text(r, "scene")) << "</code>";
  if (integer(r, "width") > 0)
    h << ", " << integer(r, "width") << "×" << integer(r, "height") << " pixels, " << integer(r, "samples") << "×"
      << integer(r, "samples") << " samples per pixel";
  h << "</span></header>\n";
  if (status == "ERROR") {
    h << "<p>The scene could not be validated:</p><pre>" << esc(text(r, "error")) << "</pre>\n";
  } else if (status == "FAIL") {
    h << "<p>Failed:</p><ul>";
    for (const std::string& why : failure_reasons(r)) h << "<li>" << esc(why) << "</li>";
    h << "</ul>\n";
  }

  // The images at one integer zoom, so their pixels line up (the heatmap is taller by its legend strip).
  const long long w = integer(r, "width");
  const long long zoom = w > 0 ? std::clamp<long long>(360 / w, 1, 16) : 1;
  bool any_image = false;
  std::ostringstream images;
  for (const auto& [file, title] : kImages) {
    if (!listed(r, file)) continue;
    any_image = true;
    images << "<figure>";
    if (fs::exists(dir / file)) {
      images << "<a href=\"" << base << file << "\"><img src=\"" << base << file << "\" alt=\"" << title << ", " << esc(name)
             << "\"" << (w > 0 ? " width=\"" + std::to_string(w * zoom) + "\"" : "") << "></a>";
    } else {
      images << "<div class=\"missing\">" << file << " is listed in report.json but missing</div>";
    }
    images << "<figcaption>" << title << (zoom > 1 ? " (×" + std::to_string(zoom) + ")" : "") << "</figcaption></figure>";
  }
  if (any_image) h << "<div class=\"images\">" << images.str() << "</div>\n";
  if (listed(r, "heatmap.png")) {
    const auto shown = classes_shown(r);
    h << html_legend(heatmap_of(r), false, shown ? &*shown : nullptr) << "\n";
  }

  if (status != "ERROR") {
    h << "<p class=\"note\">Values compared as 16-bit samples of value/" << number(r, "range", 1) << " (1 LSB = "
      << number(r, "lsb") << "); POV-Ray scene scaled by " << number(r, "export_scale", 1) << " for export. "
      << kPixelOriginSentence << "</p>\n";
    h << "<h3>Pixel classes</h3><div class=\"scroll\"><table><tr><th>class</th><th>pixels</th><th>% of image</th><th>limit</th>"
      << "<th>result</th><th>meaning</th></tr>\n";
    const json heatmap = heatmap_of(r);
    long long excluded = 0;
    for (const json& c : array(r, "classes")) excluded += integer(c, "pixels");
    const long long pixels = integer(r, "pixels");
    h << "<tr>" << td("interior") << td(std::to_string(pixels - excluded), true)
      << td(percent(pixels > 0 ? static_cast<double>(pixels - excluded) / static_cast<double>(pixels) : 0), true)
      << td("–", true) << td("compared") << td(esc(describe(PixelClass::interior))) << "</tr>\n";
    for (const json& c : array(r, "classes")) {
      const bool ok = flag(c, "passed");
      h << "<tr" << (ok ? "" : " class=\"bad\"") << ">"
        << "<td class=\"class\"><span class=\"swatch\" style=\"background: "
        << esc(colour_of(heatmap, text(c, "pixel_class"))) << "\"></span>" << esc(text(c, "pixel_class")) << "</td>"
        << td(std::to_string(integer(c, "pixels")), true) << td(percent(number(c, "fraction")), true)
        << td(percent(number(c, "limit")), true) << td(ok ? "pass" : "<b>FAIL</b>") << td(esc(text(c, "meaning")))
        << "</tr>\n";
    }
    h << "</table></div>\n";

    const bool inspect = any_explain(r);
    h << "<h3>Comparisons</h3><p class=\"note\">Interior pixels only; errors in LSB.</p><div class=\"scroll\"><table><tr><th>comparison</th>"
      << "<th>result</th><th>max</th><th>at (x, y)</th><th>mean</th><th>RMS</th><th>PSNR dB</th><th>&gt; 0.5</th>"
      << "<th>&gt; 1</th><th>&gt; 2</th><th>tolerance</th>" << (inspect ? "<th>inspect</th>" : "") << "</tr>\n";
    for (const json& c : array(r, "comparisons")) {
      const json s = c.value("interior", json::object());
      const json over = s.value("pixels_over_lsb", json::object());
      const bool ok = flag(c, "passed");
      h << "<tr" << (ok ? "" : " class=\"bad\"") << "><td class=\"nw\">" << esc(comparison_label(c)) << "</td>"
        << td(ok ? "pass" : "<b>FAIL</b>") << td(fixed(number(s, "max_lsb"), 3), true) << td(max_at(s), true)
        << td(fixed(number(s, "mean_lsb"), 4), true) << td(fixed(number(s, "rms_lsb"), 4), true)
        << td(s.value("psnr_db", json()).is_number() ? fixed(number(s, "psnr_db"), 1) : "∞", true);
      for (const char* t : {"0.5", "1", "2"}) h << td(std::to_string(integer(over, t)), true);
      h << td(fixed(number(c, "tolerance_lsb"), 2), true);
      if (inspect)
        h << "<td class=\"cmd\">" << (text(c, "explain").empty() ? "" : "<code>" + esc(text(c, "explain")) + "</code>")
          << "</td>";
      h << "</tr>\n";
    }
    h << "</table></div>\n<p class=\"note\">" << esc(tolerances_text(r)) << "</p>\n";

    const json& findings = array(r, "findings");
    if (!findings.empty()) {
      h << "<h3>Failing pixels</h3><p class=\"note\">The worst first. " << kPixelOriginSentence
        << " Values in scene units; inspect a pixel with the command beside it.</p>"
        << "<div class=\"scroll\"><table><tr><th>comparison</th><th>class</th><th>pixel (x, y)</th><th>channel</th><th>phong</th>"
        << "<th>POV-Ray</th><th>error (LSB)</th><th>light</th><th>objects</th><th>inspect</th></tr>\n";
      for (std::size_t i = 0; i < findings.size() && i < kFindingsShown; ++i) {
        const json& f = findings[i];
        h << "<tr><td class=\"nw\">" << esc(text(f, "comparison")) << "</td>" << td(esc(text(f, "pixel_class")))
          << td("(" + std::to_string(integer(f, "x")) + ", " + std::to_string(integer(f, "y")) + ")", true)
          << td(esc(text(f, "channel_name"))) << td(value_text(number(f, "phong")), true) << td(value_text(number(f, "povray")), true)
          << td(fixed(number(f, "error_lsb"), 3), true) << "<td class=\"nw\">" << esc(light_label(f)) << "</td>"
          << td(esc(joined(array(f, "objects"), ", "))) << "<td class=\"cmd\"><code>" << esc(text(f, "explain"))
          << "</code></td></tr>\n";
      }
      h << "</table></div>\n";
      if (findings.size() > kFindingsShown)
        h << "<p class=\"note\">" << findings.size() - kFindingsShown << " more in report.json.</p>\n";
    }

    const std::vector<std::string> objects = labels(r, "objects"), materials = labels(r, "materials"),
                                   lights = labels(r, "lights");
    if (!objects.empty() || !lights.empty()) {
      h << "<h3>Scene</h3><table>";
      const auto row = [&](const char* title, const std::vector<std::string>& l) {
        if (l.empty()) return;
        h << "<tr><th>" << title << "</th><td>";
        for (std::size_t k = 0; k < l.size(); ++k) h << (k ? ", " : "") << k << "&nbsp;" << esc(l[k]);
        h << "</td></tr>";
      };
      row("objects", objects);
      row("materials", materials);
      row("lights", lights);
      h << "</table>\n";
    }
    if (!array(r, "approximations").empty()) {
      h << "<h3>Approximations in the export</h3><ul>";
      for (const json& a : array(r, "approximations")) h << "<li>" << esc(a.get<std::string>()) << "</li>";
      h << "</ul>\n";
    }
  }

  h << "<p class=\"note\">Files:";
  for (const json& f : array(r, "files")) {
    if (!f.is_string()) continue;
    const std::string file = f.get<std::string>();
    if (fs::exists(dir / file)) h << " <a href=\"" << base << url(file) << "\">" << esc(file) << "</a>";
    else h << " " << esc(file) << " (missing)";
  }
  h << ". phong " << fixed(number(r, "phong_seconds"), 2) << " s, POV-Ray " << fixed(number(r, "povray_seconds"), 2)
    << " s";
  if (integer(r, "povray_runs") > 0) h << " (" << integer(r, "povray_runs") << " runs)";
  h << ".</p>\n</section>\n";
  return h.str();
}

// ---- the folder's index ------------------------------------------------------------------------

struct Loaded {
  std::string name;  // the scene's folder
  fs::path dir;
  json report;
};

std::vector<Loaded> load_reports(const fs::path& report_dir) {
  std::vector<Loaded> out;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(report_dir, ec)) {
    const fs::path p = entry.path() / "report.json";
    if (!fs::exists(p)) continue;
    std::ifstream in(p);
    json r = json::parse(in, nullptr, false);
    if (r.is_discarded() || !r.is_object()) continue;
    out.push_back({entry.path().filename().string(), entry.path(), std::move(r)});
  }
  std::sort(out.begin(), out.end(), [](const Loaded& a, const Loaded& b) { return a.name < b.name; });
  return out;
}

struct Totals {
  int passed = 0, failed = 0, errors = 0;
};

Totals totals(const std::vector<Loaded>& reports) {
  Totals t;
  for (const Loaded& l : reports) {
    const std::string s = status_of(l.report);
    (s == "PASS" ? t.passed : s == "ERROR" ? t.errors : t.failed)++;
  }
  return t;
}

std::string totals_line(const Totals& t) {
  return std::to_string(t.passed) + " passed, " + std::to_string(t.failed) + " failed, " + std::to_string(t.errors) +
         (t.errors == 1 ? " error" : " errors");
}

// A class's count in the summary: pixels, flagged when over its limit.
std::string class_cell(const json& r, const std::string& c, bool html) {
  const json* count = class_count(r, c);
  if (!count && c == "silhouette" && r.contains("silhouette_pixels") && status_of(r) != "ERROR")
    return std::to_string(integer(r, "silhouette_pixels"));
  if (!count) return "–";
  const std::string n = std::to_string(integer(*count, "pixels"));
  if (flag(*count, "passed")) return n;
  return html ? "<b>" + n + " &gt; limit</b>" : "**" + n + " > limit**";
}

std::string index_markdown(const std::vector<Loaded>& reports) {
  std::ostringstream md;
  md << "# phong vs POV-Ray 3.7 validation\n\n"
     << "Also as [index.html](index.html), with every scene's images. " << kPixelOriginSentence << "\n\n";
  const std::vector<std::string> classes = class_names();
  md << "| scene | status | image max (LSB) | worst layer max (LSB) |";
  for (const std::string& c : classes) md << " " << c << " |";
  md << "\n|---|---|---|---|";
  for (std::size_t i = 0; i < classes.size(); ++i) md << "---|";
  md << "\n";
  for (const Loaded& l : reports) {
    const json& r = l.report;
    const std::string status = status_of(r);
    const Worst worst = worst_layer(r);
    md << "| [" << l.name << "](" << url(l.name) << "/report.md) | " << (status == "PASS" ? status : "**" + status + "**")
       << " | " << (status == "ERROR" ? "–" : fixed(image_max(r), 3)) << " | "
       << (worst.found ? cell(worst.name) + ": " + fixed(worst.max, 3) : "–") << " |";
    for (const std::string& c : classes) md << " " << class_cell(r, c, false) << " |";
    md << "\n";
  }
  bool any_error = false;
  for (const Loaded& l : reports)
    if (status_of(l.report) == "ERROR") {
      if (!any_error) md << "\nErrors:\n\n";
      any_error = true;
      md << "* " << l.name << ": " << error_summary(text(l.report, "error")) << "\n";
    }
  md << "\n" << md_heatmap_legend(reports.empty() ? heatmap_json() : heatmap_of(reports.front().report));
  md << "\n" << totals_line(totals(reports)) << "\n";
  return md.str();
}

std::string index_html(const std::vector<Loaded>& reports) {
  std::ostringstream h;
  const Totals t = totals(reports);
  const json heatmap = reports.empty() ? heatmap_json() : heatmap_of(reports.front().report);
  h << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
    << "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
    << "<title>phong vs POV-Ray 3.7 validation: " << esc(totals_line(t)) << "</title>\n<style>" << kCss
    << "</style>\n</head>\n<body>\n<h1>phong vs POV-Ray 3.7 validation</h1>\n"
    << "<p class=\"totals\">" << esc(totals_line(t)) << "</p>\n"
    << "<p class=\"note\">Each scene rendered by phong and by POV-Ray 3.7 and compared layer by layer (ambient term, "
    << "each light, its diffuse and specular terms, the whole image) on interior pixels; pixels of the classes "
    << "below are left out, each class within its limit. " << kPixelOriginSentence << "</p>\n";

  const std::vector<std::string> classes = class_names();
  h << "<div class=\"scroll\"><table class=\"summary\"><tr><th>scene</th><th>status</th><th>image max (LSB)</th><th>worst layer max (LSB)</th>";
  for (const std::string& c : classes)
    h << "<th><span class=\"swatch\" style=\"background: " << esc(colour_of(heatmap, c)) << "\"></span>" << esc(c)
      << "</th>";
  h << "</tr>\n";
  for (const Loaded& l : reports) {
    const json& r = l.report;
    const std::string status = status_of(r);
    const Worst worst = worst_layer(r);
    h << "<tr" << (status == "PASS" ? "" : " class=\"bad\"") << "><td class=\"nw\"><a href=\"#" << anchor(l.name) << "\">" << esc(l.name) << "</a></td>"
      << td(badge(status));
    if (status == "ERROR") {
      h << "<td colspan=\"" << 2 + classes.size() << "\">" << esc(error_summary(text(r, "error"))) << "</td></tr>\n";
      continue;
    }
    h << td(fixed(image_max(r), 3), true) << td(worst.found ? esc(worst.name) + ": " + fixed(worst.max, 3) : std::string("–"));
    for (const std::string& c : classes) h << td(class_cell(r, c, true), true);
    h << "</tr>\n";
  }
  h << "</table></div>\n";
  h << "<h3>Heatmap legend</h3>" << html_legend(heatmap, true)
    << "<p class=\"note\">The heatmap's strip below each image (where the image is at least 96 pixels wide) repeats "
       "the ramp, with a tick every quarter of full scale, and the colours of the classes the image shows.</p>\n";
  for (const Loaded& l : reports) h << html_scene(l.report, l.name, l.dir);
  h << "</body>\n</html>\n";
  return h.str();
}

Diagnostics write_text(const fs::path& path, const std::string& content) { return replace_file(text_file(path, content)); }

Diagnostics write_index(const fs::path& report_dir) {
  const std::vector<Loaded> reports = load_reports(report_dir);
  Diagnostics errors = write_text(report_dir / "index.md", index_markdown(reports));
  for (const Diagnostic& d : write_text(report_dir / "index.html", index_html(reports))) errors.push_back(d);
  return errors;
}

}  // namespace

Diagnostics report_folder_problem(const fs::path& dir) {
  const std::string where = dir.string();
  std::error_code ec;
  const fs::file_status status = fs::status(dir, ec);
  if (fs::exists(status)) {
    if (!fs::is_directory(status))
      return {{where, "cannot write the report into it: it is not a folder (move it away, or give --report another "
                      "folder)"}};
    if (::access(dir.c_str(), W_OK | X_OK) != 0)
      return {{where, "cannot write the report into it: no new file can be made in it (" +
                          std::string(std::strerror(errno)) + ")"}};
    return {};
  }
  if (fs::is_symlink(fs::symlink_status(dir, ec)))
    return {{where, "cannot make the report folder: it is a symbolic link to nothing (to " +
                        fs::read_symlink(dir, ec).string() + ")"}};
  // create_directories makes every missing folder from the nearest one that exists, which
  // decides. An absolute path, so that a relative one ends at the current folder, not at "".
  fs::path existing = fs::absolute(dir, ec);
  while (existing.has_relative_path() && !fs::exists(fs::status(existing, ec))) existing = existing.parent_path();
  const fs::file_status above = fs::status(existing, ec);
  if (!fs::is_directory(above))
    return {{where, "cannot make the report folder: " + existing.string() + " is not a folder"}};
  if (::access(existing.c_str(), W_OK | X_OK) != 0)
    return {{where, "cannot make the report folder: no new folder can be made in " + existing.string() + " (" +
                        std::strerror(errno) + ")"}};
  return {};
}

Diagnostics write_reports(const std::vector<SceneReport>& reports, const ValidateOptions& options) {
  Diagnostics errors;
  for (const SceneReport& r : reports) {
    const fs::path dir = options.report_dir / r.name;
    std::error_code ec;
    fs::create_directories(dir, ec);
    const json j = to_json(r);
    for (const Diagnostic& d : write_text(dir / "report.json", j.dump(2, ' ', false, json::error_handler_t::replace) + "\n")) errors.push_back(d);
    for (const Diagnostic& d : write_text(dir / "report.md", markdown(j, dir))) errors.push_back(d);
  }
  for (const Diagnostic& d : write_index(options.report_dir)) errors.push_back(d);
  return errors;
}

// ---- phong compare's report (validation/compare_image.h) ----------------------------------------
// One folder per comparison: report.json (everything), report.md and a self-contained
// report.html, sharing validate's formatting helpers, styles and colour ramp.

namespace {

constexpr const char* kCompareFormat = "phong-compare-report";
constexpr int kCompareVersion = 1;
const char* const kCompareImages[][2] = {{"phong.png", "phong"}, {"image.png", "the image"}, {"heatmap.png", "error"}};
constexpr const char* kEdgeRule =
    "an edge pixel is one where phong's samples in the pixel or in one of its 8 neighbours see different objects "
    "(or the background): other renderers antialias and filter edges their own way, so edge pixels are counted "
    "and left out; every other (interior) pixel is held to the thresholds";

json compare_heatmap_json(const CompareReport& r) {
  return {{"file", "heatmap.png"},
          {"value", "the largest channel error of each pixel, in LSB of the image's format"},
          {"colour_map", "inferno"},
          {"full_scale_lsb", 4 * std::max(r.fail_lsb, 0.25)},
          {"classes", json::array({{{"pixel_class", "edge"}, {"colour", "#808080"}, {"meaning", kEdgeRule}}})}};
}

json compare_json(const CompareReport& r) {
  static const char* const channel_names[] = {"R", "G", "B"};
  json worst = json::array();
  for (const ComparePixel& f : r.worst)
    worst.push_back({{"x", f.x}, {"y", f.y}, {"channel", f.channel},
                     {"channel_name", f.channel >= 0 && f.channel < 3 ? channel_names[f.channel] : ""},
                     {"phong", f.phong}, {"image", f.image}, {"error_lsb", f.error_lsb}, {"over_fail", f.over_fail},
                     {"objects", f.objects}, {"explain", compare_explain_command(r, f.x, f.y)}});
  json diagnosis = json::array();
  for (const DiagnosisFinding& d : r.diagnosis)
    diagnosis.push_back({{"code", d.code}, {"message", d.message}, {"light", d.light},
                         {"light_name", name_at(r.light_names, d.light)}, {"residual_before", d.residual_before},
                         {"residual_after", d.residual_after}, {"parameter", d.parameter}});
  std::vector<std::string> files = r.files;
  for (const char* own : {"report.json", "report.md", "report.html"})
    if (std::find(files.begin(), files.end(), own) == files.end()) files.push_back(own);
  json stats = to_json(r.stats);
  stats["max_linear"] = r.max_linear;
  stats["pixels_over_warn"] = r.over_warn;
  stats["pixels_over_fail"] = r.over_fail;
  return {{"format", kCompareFormat}, {"version", kCompareVersion}, {"status", to_string(r.status)},
          {"exit_status", static_cast<int>(r.status)}, {"scene", r.scene.string()}, {"image", r.image.string()},
          {"width", r.width}, {"height", r.height}, {"samples", r.samples}, {"scene_width", r.scene_width},
          {"scene_height", r.scene_height},
          {"image_format", {{"file_format", r.file_format}, {"data_type", r.data_type}, {"bits", r.bits},
                            {"float", r.float_format}}},
          {"encoding", {{"decoded_as", to_string(r.encoding)}, {"reason", r.encoding_reason}}},
          {"thresholds", {{"lsb", r.lsb}, {"lsb_floor", r.lsb_floor}, {"lsb_meaning", r.lsb_meaning},
                          {"fail_lsb", r.fail_lsb}, {"warn_lsb", r.warn_lsb}, {"fail_percent", r.fail_percent},
                          {"reason", r.threshold_reason}}},
          {"pixel_origin", kPixelOrigin}, {"pixels", r.pixels}, {"edge_pixels", r.edge_pixels},
          {"interior_pixels", r.interior_pixels}, {"edge_rule", kEdgeRule}, {"stats", stats}, {"worst", worst},
          {"explain", r.worst.empty() ? std::string() : compare_explain_command(r, r.worst.front().x, r.worst.front().y)},
          {"diagnosis", diagnosis}, {"names", {{"objects", r.object_names}, {"lights", r.light_names}}},
          {"files", files}, {"heatmap", compare_heatmap_json(r)}, {"phong_seconds", r.phong_seconds},
          {"diagnose_seconds", r.diagnose_seconds}};
}

std::string compare_verdict(const json& j) {
  const json& t = j["thresholds"];
  const json& s = j["stats"];
  std::ostringstream o;
  o << integer(s, "pixels_over_fail") << " of " << integer(j, "interior_pixels") << " interior pixels over --fail "
    << fixed(number(t, "fail_lsb"), 2) << " LSB (allowed: " << fixed(number(t, "fail_percent"), 3) << " %), "
    << integer(s, "pixels_over_warn") << " over --warn " << fixed(number(t, "warn_lsb"), 2) << " LSB; max "
    << fixed(number(s, "max_lsb"), 3) << " LSB at " << max_at(s) << "; " << integer(j, "edge_pixels")
    << " edge pixels excluded";
  return o.str();
}

std::string compare_markdown(const json& j, const fs::path& dir) {
  std::ostringstream md;
  const json& t = j["thresholds"];
  const json& s = j["stats"];
  const json& f = j["image_format"];
  md << "# " << text(j, "image") << " against phong: " << text(j, "status") << "\n\n"
     << "Scene `" << text(j, "scene") << "` rendered by phong at the image's size, " << integer(j, "width") << "×"
     << integer(j, "height") << " pixels, " << integer(j, "samples") << "×" << integer(j, "samples")
     << " samples per pixel. " << compare_verdict(j) << ".\n\n";
  // Why, first: the diagnosis is what a failing report is read for.
  const json& diagnosis = array(j, "diagnosis");
  if (!diagnosis.empty()) {
    md << "## Diagnosis\n\nHypotheses that explain the difference, the most explaining first (RMS over the "
          "interior, linear, before and after applying each).\n\n"
       << "| code | finding | light | parameter | residual before | after |\n|---|---|---|---|---|---|\n";
    for (const json& d : diagnosis)
      md << "| `" << text(d, "code") << "` | " << cell(text(d, "message")) << " | " << cell(light_label(d)) << " | "
         << cell(text(d, "parameter")) << " | " << value_text(number(d, "residual_before")) << " | "
         << value_text(number(d, "residual_after")) << " |\n";
    md << "\n";
  } else if (text(j, "status") != "PASS") {
    md << "## Diagnosis\n\nNo hypothesis explains the difference.\n\n";
  }
  md << md_image_row(j, kCompareImages);
  if (listed(j, "heatmap.png"))
    md << "Heatmap: " << text(j["heatmap"], "value") << ", black (0) to yellow (≥ "
       << fixed(number(j["heatmap"], "full_scale_lsb"), 2) << " LSB); edge pixels grey.\n\n";
  md << "## Thresholds\n\n"
     << "* image: " << text(f, "file_format") << ", " << text(f, "data_type") << "; decoded as "
     << text(j["encoding"], "decoded_as") << " (" << cell(text(j["encoding"], "reason")) << ")\n"
     << "* " << cell(text(t, "lsb_meaning")) << "\n"
     << "* --fail " << fixed(number(t, "fail_lsb"), 2) << " LSB, --warn " << fixed(number(t, "warn_lsb"), 2)
     << " LSB, --fail-percent " << fixed(number(t, "fail_percent"), 3) << ": " << cell(text(t, "reason")) << "\n"
     << "* edges: " << kEdgeRule << "\n\n";
  md << "## Statistics\n\nInterior pixels only; errors in LSB. " << kPixelOriginSentence << "\n\n"
     << "| pixels | interior | edge | max (LSB) | at (x, y) | mean | RMS | PSNR dB | > warn | > fail | > 0.5 | > 1 | > 2 | > 4 |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  const json over = s.value("pixels_over_lsb", json::object());
  md << "| " << integer(j, "pixels") << " | " << integer(j, "interior_pixels") << " | " << integer(j, "edge_pixels")
     << " | " << fixed(number(s, "max_lsb"), 3) << " | " << max_at(s) << " | " << fixed(number(s, "mean_lsb"), 4)
     << " | " << fixed(number(s, "rms_lsb"), 4) << " | "
     << (s.value("psnr_db", json()).is_number() ? fixed(number(s, "psnr_db"), 1) : "∞") << " | "
     << integer(s, "pixels_over_warn") << " | " << integer(s, "pixels_over_fail");
  for (const char* th : {"0.5", "1", "2", "4"}) md << " | " << integer(over, th);
  md << " |\n\nLargest interior difference in linear values: " << value_text(number(s, "max_linear")) << ".\n";

  const json& worst = array(j, "worst");
  if (!worst.empty()) {
    md << "\n## Worst pixels\n\nOver --warn, the worst first; values linear (the image decoded). Inspect a pixel "
          "with the command beside it.\n\n"
       << "| pixel (x, y) | channel | phong | image | error (LSB) | over --fail | objects | inspect |\n"
       << "|---|---|---|---|---|---|---|---|\n";
    for (const json& w : worst)
      md << "| (" << integer(w, "x") << ", " << integer(w, "y") << ") | " << text(w, "channel_name") << " | "
         << value_text(number(w, "phong")) << " | " << value_text(number(w, "image")) << " | "
         << fixed(number(w, "error_lsb"), 3) << " | " << (flag(w, "over_fail") ? "yes" : "no") << " | "
         << cell(joined(array(w, "objects"), ", ")) << " | `" << text(w, "explain") << "` |\n";
  }
  md << "\n## Files\n\n";
  for (const json& file : array(j, "files")) {
    if (!file.is_string()) continue;
    const std::string name = file.get<std::string>();
    const bool own = name.rfind("report.", 0) == 0;
    md << "[" << name << "](" << url(name) << ")" << (own || fs::exists(dir / name) ? "" : " (missing)") << " ";
  }
  md << "\n\nphong " << fixed(number(j, "phong_seconds"), 2) << " s, diagnosis " << fixed(number(j, "diagnose_seconds"), 2)
     << " s.\n";
  return md.str();
}

std::string compare_html(const json& j, const fs::path& dir) {
  std::ostringstream h;
  const json& t = j["thresholds"];
  const json& s = j["stats"];
  const json& f = j["image_format"];
  const std::string status = text(j, "status");
  const std::string badge_class = status == "PASS" ? "PASS" : status == "WARNING" ? "ERROR" : "FAIL";
  h << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
    << "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n<title>" << esc(text(j, "image"))
    << " against phong: " << esc(status) << "</title>\n<style>" << kCss << "</style>\n</head>\n<body>\n<h1>"
    << esc(text(j, "image")) << " against phong <span class=\"badge " << badge_class << "\">" << esc(status)
    << "</span></h1>\n<p class=\"note\">Scene <code>" << esc(text(j, "scene")) << "</code> rendered by phong at "
    << integer(j, "width") << "×" << integer(j, "height") << " pixels, " << integer(j, "samples") << "×"
    << integer(j, "samples") << " samples per pixel.</p>\n<p class=\"totals\">" << esc(compare_verdict(j)) << "</p>\n";
  // Why, first: the diagnosis is what a failing report is read for.
  const json& diagnosis = array(j, "diagnosis");
  if (!diagnosis.empty()) {
    h << "<h3>Diagnosis</h3><div class=\"scroll\"><table><tr><th>code</th><th>finding</th><th>light</th>"
      << "<th>parameter</th><th>residual before</th><th>after</th></tr>\n";
    for (const json& d : diagnosis)
      h << "<tr><td class=\"nw\"><code>" << esc(text(d, "code")) << "</code></td>" << td(esc(text(d, "message")))
        << "<td class=\"nw\">" << esc(light_label(d)) << "</td>" << td(esc(text(d, "parameter")))
        << td(value_text(number(d, "residual_before")), true) << td(value_text(number(d, "residual_after")), true)
        << "</tr>\n";
    h << "</table></div>\n";
  } else if (status != "PASS") {
    h << "<h3>Diagnosis</h3><p>No hypothesis explains the difference.</p>\n";
  }
  const long long w = integer(j, "width");
  const long long zoom = w > 0 ? std::clamp<long long>(360 / w, 1, 16) : 1;
  h << "<div class=\"images\">";
  for (const auto& [file, title] : kCompareImages) {
    if (!listed(j, file)) continue;
    h << "<figure>";
    if (fs::exists(dir / file))
      h << "<a href=\"" << file << "\"><img src=\"" << file << "\" alt=\"" << title << "\" width=\"" << w * zoom
        << "\"></a>";
    else
      h << "<div class=\"missing\">" << file << " is listed in report.json but missing</div>";
    h << "<figcaption>" << title << (zoom > 1 ? " (×" + std::to_string(zoom) + ")" : "") << "</figcaption></figure>";
  }
  h << "</div>\n";
  if (listed(j, "heatmap.png"))
    h << "<div class=\"legend\">" << html_ramp(j["heatmap"]) << "<ul class=\"classes\"><li><span class=\"swatch\" "
      << "style=\"background: #808080\"></span><b>edge</b>: excluded</li></ul></div>\n";
  h << "<h3>Thresholds</h3><ul><li>image: " << esc(text(f, "file_format")) << ", " << esc(text(f, "data_type"))
    << "; decoded as " << esc(text(j["encoding"], "decoded_as")) << " (" << esc(text(j["encoding"], "reason"))
    << ")</li><li>" << esc(text(t, "lsb_meaning")) << "</li><li>--fail " << fixed(number(t, "fail_lsb"), 2)
    << " LSB, --warn " << fixed(number(t, "warn_lsb"), 2) << " LSB, --fail-percent " << fixed(number(t, "fail_percent"), 3)
    << ": " << esc(text(t, "reason")) << "</li><li>edges: " << esc(kEdgeRule) << "</li></ul>\n";
  h << "<h3>Statistics</h3><p class=\"note\">Interior pixels only; errors in LSB. " << kPixelOriginSentence
    << "</p><div class=\"scroll\"><table><tr><th>pixels</th><th>interior</th><th>edge</th><th>max</th><th>at (x, y)</th>"
    << "<th>mean</th><th>RMS</th><th>PSNR dB</th><th>&gt; warn</th><th>&gt; fail</th><th>&gt; 0.5</th><th>&gt; 1</th>"
    << "<th>&gt; 2</th><th>&gt; 4</th></tr>\n<tr>";
  const json over = s.value("pixels_over_lsb", json::object());
  h << td(std::to_string(integer(j, "pixels")), true) << td(std::to_string(integer(j, "interior_pixels")), true)
    << td(std::to_string(integer(j, "edge_pixels")), true) << td(fixed(number(s, "max_lsb"), 3), true)
    << td(max_at(s), true) << td(fixed(number(s, "mean_lsb"), 4), true) << td(fixed(number(s, "rms_lsb"), 4), true)
    << td(s.value("psnr_db", json()).is_number() ? fixed(number(s, "psnr_db"), 1) : "∞", true)
    << td(std::to_string(integer(s, "pixels_over_warn")), true) << td(std::to_string(integer(s, "pixels_over_fail")), true);
  for (const char* th : {"0.5", "1", "2", "4"}) h << td(std::to_string(integer(over, th)), true);
  h << "</tr></table></div>\n";
  const json& worst = array(j, "worst");
  if (!worst.empty()) {
    h << "<h3>Worst pixels</h3><p class=\"note\">Over --warn, the worst first; values linear.</p><div class=\"scroll\">"
      << "<table><tr><th>pixel (x, y)</th><th>channel</th><th>phong</th><th>image</th><th>error (LSB)</th>"
      << "<th>over --fail</th><th>objects</th><th>inspect</th></tr>\n";
    for (const json& p : worst)
      h << "<tr" << (flag(p, "over_fail") ? " class=\"bad\"" : "") << ">"
        << td("(" + std::to_string(integer(p, "x")) + ", " + std::to_string(integer(p, "y")) + ")", true)
        << td(esc(text(p, "channel_name"))) << td(value_text(number(p, "phong")), true)
        << td(value_text(number(p, "image")), true) << td(fixed(number(p, "error_lsb"), 3), true)
        << td(flag(p, "over_fail") ? "yes" : "no") << td(esc(joined(array(p, "objects"), ", ")))
        << "<td class=\"cmd\"><code>" << esc(text(p, "explain")) << "</code></td></tr>\n";
    h << "</table></div>\n";
  }
  h << "<p class=\"note\">Files:";
  for (const json& file : array(j, "files"))
    if (file.is_string()) h << " <a href=\"" << url(file.get<std::string>()) << "\">" << esc(file.get<std::string>()) << "</a>";
  h << ".</p>\n</body>\n</html>\n";
  return h.str();
}

}  // namespace

std::string compare_report_json(const CompareReport& report) {
  return compare_json(report).dump(-1, ' ', false, json::error_handler_t::replace);
}

std::string scene_report_json(const SceneReport& report) {
  return to_json(report).dump(-1, ' ', false, json::error_handler_t::replace);
}

Diagnostics write_compare_report(CompareReport& report, const fs::path& dir) {
  for (const char* own : {"report.json", "report.md", "report.html"})
    if (std::find(report.files.begin(), report.files.end(), own) == report.files.end()) report.files.push_back(own);
  const json j = compare_json(report);
  Diagnostics errors = write_text(dir / "report.json", j.dump(2, ' ', false, json::error_handler_t::replace) + "\n");
  for (const Diagnostic& d : write_text(dir / "report.md", compare_markdown(j, dir))) errors.push_back(d);
  for (const Diagnostic& d : write_text(dir / "report.html", compare_html(j, dir))) errors.push_back(d);
  return errors;
}

}  // namespace phong
