// Reports of a validation run: report.json (for machines) and report.md (with the images,
// for people) per scene, and index.md over all scenes.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "validation/harness.h"

namespace phong {

namespace fs = std::filesystem;

namespace {

nlohmann::json to_json(const ErrorStats& s) {
  nlohmann::json over = nlohmann::json::object();
  for (const ThresholdCount& t : s.over) {
    std::ostringstream key;
    key << t.threshold;
    over[key.str()] = t.pixels;
  }
  return {{"pixels", s.pixels}, {"mean_lsb", s.mean}, {"rms_lsb", s.rms}, {"max_lsb", s.max},
          {"max_at", {s.max_x, s.max_y, s.max_channel}}, {"psnr_db", std::isfinite(s.psnr) ? nlohmann::json(s.psnr) : nlohmann::json("inf")},
          {"pixels_over_lsb", over}};
}

nlohmann::json to_json(const SceneReport& r) {
  nlohmann::json comparisons = nlohmann::json::array();
  for (const Comparison& c : r.comparisons)
    comparisons.push_back({{"name", c.name}, {"passed", c.passed}, {"tolerance_lsb", c.tolerance},
                           {"tolerance_reason", c.tolerance_reason}, {"interior", to_json(c.stats)}});
  return {{"scene", r.scene.string()}, {"passed", r.passed}, {"error", r.error}, {"width", r.width},
          {"height", r.height}, {"samples", r.samples}, {"range", r.range}, {"lsb", r.range / 65535.0},
          {"export_scale", r.export_scale}, {"pixels", r.pixels}, {"silhouette_pixels", r.silhouette_pixels},
          {"silhouette_fraction", r.silhouette_fraction}, {"max_silhouette_fraction", kMaxSilhouetteFraction},
          {"comparisons", comparisons}, {"approximations", r.approximations},
          {"phong_seconds", r.phong_seconds}, {"povray_seconds", r.povray_seconds}};
}

std::string fixed(double v, int digits) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(digits);
  s << v;
  return s.str();
}

std::string markdown(const SceneReport& r) {
  std::ostringstream md;
  md << "# " << r.name << ": " << (r.passed ? "PASS" : "FAIL") << "\n\n";
  md << "Scene `" << r.scene.string() << "`, " << r.width << "×" << r.height << ", " << r.samples << "×" << r.samples
     << " samples.\n\n";
  if (!r.error.empty()) {
    md << "```\n" << r.error << "```\n";
    return md.str();
  }
  md << "| phong | POV-Ray 3.7 | difference (black 0, yellow ≥ 4 LSB, grey: silhouette) |\n|---|---|---|\n"
     << "| ![](phong.png) | ![](povray.png) | ![](heatmap.png) |\n\n";
  md << "Values compared as 16-bit samples of value/" << r.range << " (1 LSB = " << r.range / 65535.0
     << "); POV-Ray scene scaled by " << r.export_scale << " for export.\n\n";
  md << "Silhouette pixels (the renderers see different objects): " << r.silhouette_pixels << " of " << r.pixels << " ("
     << fixed(100 * r.silhouette_fraction, 3) << " %, limit " << 100 * kMaxSilhouetteFraction << " %).\n\n";
  md << "| comparison | result | max (LSB) | at | mean | RMS | PSNR dB | > 0.5 | > 1 | > 2 | tolerance |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const Comparison& c : r.comparisons) {
    md << "| " << c.name << " | " << (c.passed ? "pass" : "**FAIL**") << " | " << fixed(c.stats.max, 3) << " | ("
       << c.stats.max_x << ", " << c.stats.max_y << ") | " << fixed(c.stats.mean, 4) << " | " << fixed(c.stats.rms, 4)
       << " | " << (std::isfinite(c.stats.psnr) ? fixed(c.stats.psnr, 1) : "∞");
    for (std::size_t k = 0; k < 3 && k < c.stats.over.size(); ++k) md << " | " << c.stats.over[k].pixels;
    md << " | " << fixed(c.tolerance, 2) << " |\n";
  }
  md << "\nTolerances: ";
  for (std::size_t i = 0; i < r.comparisons.size(); ++i)
    if (i == 0 || r.comparisons[i].tolerance_reason != r.comparisons[i - 1].tolerance_reason)
      md << (i ? "; " : "") << r.comparisons[i].name << ": " << r.comparisons[i].tolerance_reason;
  md << ".\n";
  if (!r.approximations.empty()) {
    md << "\nApproximations in the export:\n\n";
    for (const std::string& a : r.approximations) md << "* " << a << "\n";
  }
  return md.str();
}

Diagnostics write_text(const fs::path& path, const std::string& text) {
  const fs::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp);
    out << text;
    if (!out) return {{path.string(), "cannot write"}};
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) return {{path.string(), "cannot write: " + ec.message()}};
  return {};
}

// index.md lists every scene report in the folder (read back from its report.json), so
// separate runs into one folder, such as ctest's one test per scene, share one index.
Diagnostics write_index(const fs::path& report_dir) {
  std::vector<fs::path> reports;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(report_dir, ec))
    if (fs::exists(entry.path() / "report.json")) reports.push_back(entry.path() / "report.json");
  std::sort(reports.begin(), reports.end());
  std::ostringstream index;
  index << "# phong vs POV-Ray 3.7 validation\n\n"
        << "| scene | result | image max (LSB) | worst layer max (LSB) | silhouette % |\n|---|---|---|---|---|\n";
  int passed = 0, failed = 0;
  for (const fs::path& p : reports) {
    std::ifstream in(p);
    const nlohmann::json r = nlohmann::json::parse(in, nullptr, false);
    if (r.is_discarded()) continue;
    const std::string name = p.parent_path().filename().string();
    double image_max = 0, worst = 0;
    for (const auto& c : r.value("comparisons", nlohmann::json::array())) {
      const double m = c["interior"].value("max_lsb", 0.0);
      if (c.value("name", "") == "image") image_max = m;
      worst = std::max(worst, m);
    }
    const bool ok = r.value("passed", false);
    (ok ? passed : failed)++;
    index << "| [" << name << "](" << name << "/report.md) | " << (ok ? "pass" : "**FAIL**") << " | "
          << fixed(image_max, 3) << " | " << fixed(worst, 3) << " | "
          << fixed(100 * r.value("silhouette_fraction", 0.0), 3) << " |\n";
  }
  index << "\n" << passed << " passed, " << failed << " failed\n";
  return write_text(report_dir / "index.md", index.str());
}

}  // namespace

Diagnostics write_reports(const std::vector<SceneReport>& reports, const ValidateOptions& options) {
  Diagnostics errors;
  for (const SceneReport& r : reports) {
    const fs::path dir = options.report_dir / r.name;
    std::error_code ec;
    fs::create_directories(dir, ec);
    for (const Diagnostic& d : write_text(dir / "report.json", to_json(r).dump(2) + "\n")) errors.push_back(d);
    for (const Diagnostic& d : write_text(dir / "report.md", markdown(r))) errors.push_back(d);
  }
  for (const Diagnostic& d : write_index(options.report_dir)) errors.push_back(d);
  return errors;
}

}  // namespace phong
