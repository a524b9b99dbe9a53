// The exporter's public API: chooses the passes, builds each pass's POV model and SDL, collects
// the fidelity report, and writes everything to disk atomically.
#include "povexport/exporter.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <system_error>

#include <unistd.h>

#include "povexport/sdl_writer.h"

namespace phong::pov {

namespace {

std::string num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::vector<std::string> command_line(int width, int height, int threads) {
  return {"+I{input}", "+O{output}", "+FN16", "+W" + std::to_string(width), "+H" + std::to_string(height),
          "-D",        "-V",         "+Q9",   "-A",
          "-UA",       "File_Gamma=1.0", "+WT" + std::to_string(threads)};
}

// Markdown table cells: no pipes or newlines.
std::string cell(const std::string& s) {
  std::string out;
  for (char c : s) out += (c == '|' || c == '\n' || c == '\r') ? ' ' : c;
  return out;
}

std::string report(const Scene& scene, const Export& e) {
  std::string md = "# POV-Ray export of " + sanitize_comment(scene.source.filename().string()) + "\n\n";
  md += "* scale: " + num(e.scale) + " (every length is multiplied by it for POV-Ray; a power of two, the image is unchanged)\n";
  md += "* range: " + num(e.range) + " (light colours, ambient_light and background are divided by it)\n";
  md += "* beauty image = range x sum over the beauty passes of box_average(pass / 65535, downsample)\n";
  md += "* id pass: id = R16 + 65536*G16 - 1 per sample (-1 = background); never averaged\n\n";
  md += "## Passes\n\n| pass | kind | light | render size | downsample | povray arguments |\n|---|---|---|---|---|---|\n";
  for (const Pass& p : e.passes) {
    std::string args;
    for (const std::string& a : p.povray_args) args += (args.empty() ? "" : " ") + a;
    md += "| " + p.name + " | " + (p.kind == PassKind::id ? "id" : "beauty") + " | " +
          (p.light < 0 ? std::string("-") : std::to_string(p.light)) + " | " + std::to_string(p.width) + "x" +
          std::to_string(p.height) + " | " + std::to_string(p.downsample) + " | `" + args + "` |\n";
  }
  md += "\n## Exact\n\n";
  for (const std::string& x : e.exact) md += "* " + x + "\n";
  md += "\n## Approximated\n\n| what | bound |\n|---|---|\n";
  for (const Approximation& a : e.approximations) md += "| " + cell(a.what) + " | " + cell(a.bound) + " |\n";
  return md;
}

std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

void replace_all(std::string& s, const std::string& from, const std::string& to) {
  for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size())) s.replace(at, from.size(), to);
}

}  // namespace

Export export_scene(const Scene& scene, const ExportOptions& options) {
  Export e;
  e.range = options.range;
  const std::string src = scene.source.empty() ? std::string("scene") : scene.source.string();
  if (!(options.range > 0) || !std::isfinite(options.range))
    e.errors.push_back({"export options", "range must be a finite number > 0, got " + num(options.range)});
  if (options.threads < 1) e.errors.push_back({"export options", "threads must be >= 1"});

  ScenePlan plan = plan_scene(scene);
  e.errors.insert(e.errors.end(), plan.errors.begin(), plan.errors.end());
  e.scale = plan.scale;
  const long long w = static_cast<long long>(scene.output.width) * scene.output.samples;
  const long long h = static_cast<long long>(scene.output.height) * scene.output.samples;
  if (w > 1 << 20 || h > 1 << 20) e.errors.push_back({src + "#/output", "render size beyond POV-Ray's reach"});
  for (std::size_t i = 0; i < scene.lights.size(); ++i) {
    const Light& l = scene.lights[i];
    if (l.type == LightType::point && l.attenuation.model == AttenuationModel::pov_fade && l.attenuation.power > 0 &&
        !(l.attenuation.distance * plan.scale > 1e-10))
      e.errors.push_back({src + "#/lights/" + std::to_string(i) + "/attenuation",
                          "pov_fade distance is at most 1e-10 POV units, which POV-Ray treats as no fade"});
  }
  if (!e.errors.empty()) return e;

  bool split = options.per_light || options.terms != TermSelection::all;
  for (const Light& l : scene.lights) {
    split = split || (l.type == LightType::point && l.attenuation.model == AttenuationModel::windowed);
    split = split || l.shadows != scene.lights.front().shadows;
  }

  struct Planned {
    std::string name;
    PassKind kind;
    PassContent content;
  };
  std::vector<Planned> planned;
  if (!split) {
    planned.push_back({"scene", PassKind::beauty, {PassContent::Kind::scene, -1, options.terms, options.range}});
  } else {
    planned.push_back({"ambient", PassKind::beauty, {PassContent::Kind::ambient, -1, options.terms, options.range}});
    for (std::size_t i = 0; i < scene.lights.size(); ++i)
      planned.push_back({"light" + std::to_string(i), PassKind::beauty,
                         {PassContent::Kind::light, static_cast<int>(i), options.terms, options.range}});
  }
  if (options.id_pass) planned.push_back({"id", PassKind::id, {PassContent::Kind::id, -1, options.terms, 1.0}});

  for (const Planned& p : planned) {
    SdlText sdl = write_sdl(build_pass(scene, plan, p.content));
    for (Diagnostic& d : sdl.errors) {
      bool seen = false;
      for (const Diagnostic& x : e.errors) seen = seen || (x.location == d.location && x.message == d.message);
      if (!seen) e.errors.push_back(std::move(d));
    }
    Pass pass;
    pass.name = p.name;
    pass.kind = p.kind;
    pass.light = p.content.kind == PassContent::Kind::light ? p.content.light : -1;
    pass.sdl = std::move(sdl.text);
    pass.width = static_cast<int>(w);
    pass.height = static_cast<int>(h);
    pass.downsample = scene.output.samples;
    pass.povray_args = command_line(pass.width, pass.height, options.threads);
    e.passes.push_back(std::move(pass));
  }
  if (!e.errors.empty()) {
    e.passes.clear();
    return e;
  }

  Fidelity fid = describe_fidelity(scene, plan, options.range);
  e.exact = std::move(fid.exact);
  e.approximations = std::move(fid.approximations);
  if (const auto beauty = static_cast<int>(e.passes.size()) - (options.id_pass ? 1 : 0); beauty > 1)
    e.approximations.push_back({"the beauty image is the sum of " + std::to_string(beauty) + " separately quantised passes",
                                "rounding error <= " + num(beauty * 0.5) + " LSB16 x range (one pass: 0.5)"});
  if (options.terms != TermSelection::all)
    e.exact.push_back(std::string("terms: light passes carry only the ") +
                      (options.terms == TermSelection::diffuse ? "diffuse" : "specular") + " term");
  e.report_markdown = report(scene, e);
  return e;
}

PassFiles pass_files(const Export& e, const Pass& pass, const std::filesystem::path& out_pov) {
  std::filesystem::path base = out_pov;
  base.replace_extension();
  const std::string stem = e.passes.size() == 1 ? base.string() : base.string() + "." + pass.name;
  return PassFiles{stem + ".pov", stem + ".png"};
}

std::vector<std::string> povray_arguments(const Pass& pass, const std::filesystem::path& input,
                                          const std::filesystem::path& output) {
  std::vector<std::string> args = pass.povray_args;
  for (std::string& a : args) {
    replace_all(a, "{input}", input.string());
    replace_all(a, "{output}", output.string());
  }
  return args;
}

namespace {

Diagnostics write_files(const Export& e, const std::filesystem::path& out_pov) {
  Diagnostics errors;
  if (e.passes.empty()) return {{out_pov.string(), "nothing to write: the export has no passes"}};

  std::filesystem::path base = out_pov;
  base.replace_extension();
  std::vector<std::pair<std::filesystem::path, std::string>> files;
  std::string script = "#!/bin/sh\n# POV-Ray passes of this export (phong povexport); see " +
                       shell_quote(base.filename().string() + ".export.md") +
                       ".\n# beauty image = range x sum over the beauty passes of box_average(pass, downsample)\nset -e\n"
                       "cd \"$(dirname \"$0\")\"\n";
  for (const Pass& p : e.passes) {
    const PassFiles f = pass_files(e, p, out_pov);
    files.emplace_back(f.sdl, p.sdl);
    script += "povray";
    for (const std::string& a : povray_arguments(p, f.sdl.filename(), f.image.filename())) {
      script += ' ';
      script += shell_quote(a);
    }
    script += "\n";
  }
  const std::filesystem::path script_path = base.string() + ".sh";
  files.emplace_back(script_path, script);
  files.emplace_back(base.string() + ".export.md", e.report_markdown);

  const std::string suffix = ".tmp" + std::to_string(static_cast<long>(::getpid()));
  std::vector<std::filesystem::path> temps;
  const auto remove_temps = [&] {
    std::error_code ec;
    for (const auto& t : temps) std::filesystem::remove(t, ec);
  };
  for (const auto& [path, text] : files) {
    const std::filesystem::path tmp = path.string() + suffix;
    temps.push_back(tmp);
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    out.close();
    if (!out) {
      errors.push_back({path.string(), "cannot write file"});
      remove_temps();
      return errors;
    }
  }
  std::error_code ec;
  std::filesystem::permissions(temps[temps.size() - 2],
                               std::filesystem::perms::owner_exec | std::filesystem::perms::group_exec |
                                   std::filesystem::perms::others_exec,
                               std::filesystem::perm_options::add, ec);
  for (std::size_t i = 0; i < files.size(); ++i) {
    std::filesystem::rename(temps[i], files[i].first, ec);
    if (ec) {
      errors.push_back({files[i].first.string(), "cannot rename temporary file: " + ec.message()});
      remove_temps();
      return errors;
    }
  }
  return errors;
}

}  // namespace

Diagnostics write_export(const Export& e, const std::filesystem::path& out_pov) {
  if (!e.errors.empty()) return e.errors;
  try {
    return write_files(e, out_pov);
  } catch (const std::exception& ex) {
    return {{out_pov.string(), std::string("cannot write the export: ") + ex.what()}};
  }
}

}  // namespace phong::pov
