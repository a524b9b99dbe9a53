// The exporter's public API: chooses the passes, builds each pass's POV model and SDL, declares
// the meshes once for every pass, collects the fidelity report, and writes everything (passes,
// driver, includes, script, report) to disk atomically.
#include "povexport/exporter.h"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <system_error>


#include "povexport/attenuation.h"
#include "povexport/sdl_writer.h"
#include "scene/file_io.h"
#include "scene/text.h"

namespace phong::pov {

namespace {

std::vector<std::string> command_line(int width, int height, int threads) {
  return {"+I{input}", "+O{output}", "+FN16", "+W" + std::to_string(width), "+H" + std::to_string(height),
          "-D",        "-V",         "+Q9",   "-A",
          "-UA",       "File_Gamma=1.0", "+WT" + std::to_string(threads), "+L{input_dir}"};
}

// Markdown table cells: no pipes or newlines.
std::string cell(const std::string& s) {
  std::string out;
  for (char c : s) out += (c == '|' || c == '\n' || c == '\r') ? ' ' : c;
  return out;
}

std::string report(const Scene& scene, const Export& e) {
  std::string md = "# POV-Ray export of " + sanitize_comment(scene.source.filename().string()) + "\n\n";
  md += "* scale: " + format_number(e.scale) + " (every length is multiplied by it for POV-Ray; a power of two, the image is unchanged)\n";
  md += "* range: " + format_number(e.range) + " (light colours, ambient_light and background are divided by it)\n";
  md += "* beauty image = range x sum over the beauty passes of box_average(pass / 65535, downsample)\n";
  md += "* id pass: id = R16 + 65536*G16 - 1 per sample (-1 = background); never averaged\n";
  if (e.passes.size() > 1)
    md += "* to run: OUT.sh renders every pass in one POV-Ray process (frame k of the driver OUT.pov is pass k, "
          "written to OUT.frame<k>.png) and writes the beauty image OUT.final.exr\n";
  else
    md += "* to run: OUT.sh renders OUT.pov to OUT.png and writes the beauty image OUT.final.exr\n";
  for (const SdlFile& f : e.includes) md += "* shared include: " + f.name + " (declared once, used by every pass)\n";
  md += "\n";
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

// An include file is named after its text's hash, so that exports of different scenes written
// into one folder never replace each other's includes.
std::string text_hash(const std::string& text) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(fnv1a_64(text)));
  return buf;
}

}  // namespace

Export export_scene(const Scene& scene, const ExportOptions& options) {
  Export e;
  e.range = options.range;
  const std::string src = scene.source.empty() ? std::string("scene") : scene.source.string();
  if (!(options.range > 0) || !std::isfinite(options.range))
    e.errors.push_back({"export options", "range must be a finite number > 0, got " + format_number(options.range)});
  if (options.threads < 1) e.errors.push_back({"export options", "threads must be >= 1"});

  ScenePlan plan = plan_scene(scene);
  e.errors.insert(e.errors.end(), plan.errors.begin(), plan.errors.end());
  e.scale = plan.scale;
  const long long w = static_cast<long long>(scene.output.width) * scene.output.samples;
  const long long h = static_cast<long long>(scene.output.height) * scene.output.samples;
  if (w > 1 << 20 || h > 1 << 20) e.errors.push_back({src + "#/output", "render size beyond POV-Ray's reach"});
  for (std::size_t i = 0; i < scene.lights.size(); ++i) {
    const Light& l = scene.lights[i];
    if (l.type == LightType::point)
      check_attenuation(l, static_cast<int>(i), plan.scale,
                        [&](const std::string& where, const std::string& message) { e.errors.push_back({src + "#/" + where, message}); });
  }
  if (!e.errors.empty()) return e;

  // Every mesh once, in an include file that each pass #includes.
  std::vector<std::string> include_names;
  for (const PovMeshDeclaration& d : declare_meshes(scene, plan)) {
    SdlText text = write_declaration(d, src);
    e.errors.insert(e.errors.end(), text.errors.begin(), text.errors.end());
    const std::string name = "phong-mesh" + std::to_string(d.objects.front()) + "-" + text_hash(text.text) + ".inc";
    include_names.push_back(name);
    e.includes.push_back({name, std::move(text.text)});
  }
  if (!e.errors.empty()) {
    e.includes.clear();
    return e;
  }

  bool split = options.per_light || options.terms != TermSelection::all;
  for (const Light& l : scene.lights) {
    split = split || (l.type == LightType::point && needs_own_pass(l.attenuation));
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
    PovScene pov = build_pass(scene, plan, p.content);
    pov.includes = include_names;
    SdlText sdl = write_sdl(pov);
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
    e.includes.clear();
    return e;
  }

  Fidelity fid = describe_fidelity(scene, plan, options.range);
  e.exact = std::move(fid.exact);
  e.approximations = std::move(fid.approximations);
  if (const auto beauty = static_cast<int>(e.passes.size()) - (options.id_pass ? 1 : 0); beauty > 1)
    e.approximations.push_back({"the beauty image is the sum of " + std::to_string(beauty) + " separately quantised passes",
                                "rounding error <= " + format_number(beauty * 0.5) + " LSB16 x range (one pass: 0.5)"});
  if (options.terms != TermSelection::all)
    e.exact.push_back(std::string("terms: light passes carry only the ") +
                      (options.terms == TermSelection::diffuse ? "diffuse" : "specular") + " term");
  e.report_markdown = report(scene, e);
  return e;
}

namespace {

namespace fs = std::filesystem;

fs::path without_extension(const fs::path& out_pov) {
  fs::path base = out_pov;
  base.replace_extension();
  return base;
}

std::size_t pass_index(const Export& e, const Pass& pass) {
  for (std::size_t i = 0; i < e.passes.size(); ++i)
    if (&e.passes[i] == &pass) return i;
  for (std::size_t i = 0; i < e.passes.size(); ++i)
    if (e.passes[i].name == pass.name) return i;
  return 0;
}

// POV-Ray names animation frames by inserting the frame number, zero-padded to the digits of
// the final frame, before the output's extension: X.frame.png → X.frame1.png … X.frame12.png as
// X.frame01.png … X.frame12.png.
std::string frame_number(std::size_t frame, std::size_t frames) {
  std::string k = std::to_string(frame);
  const std::size_t digits = std::to_string(frames).size();
  return std::string(digits > k.size() ? digits - k.size() : 0, '0') + k;
}

// POV-Ray joins its arguments into one command line and splits it again at white space; a
// path with a space survives only inside double quotes (a path holding '"' cannot be given).
std::string pov_path(const fs::path& p) {
  const std::string s = p.string();
  return s.find_first_of(" \t") == std::string::npos ? s : "\"" + s + "\"";
}

// The driver names its pass files inside SDL strings: printable ASCII without '"' and '\'
// (POV-Ray replaces any other byte and cannot open the file).
bool is_sdl_string_safe(const std::string& s) {
  for (unsigned char c : s)
    if (c < 0x20 || c > 0x7E || c == '"' || c == '\\') return false;
  return true;
}

// Text for a shell comment: never a line break (which would end the comment).
std::string comment_safe(const std::string& s) {
  std::string out;
  for (unsigned char c : s) out += (c < 0x20 || c == 0x7F) ? '?' : static_cast<char>(c);
  return out;
}

std::string pass_kind(const Pass& p) { return p.kind == PassKind::id ? "id" : "beauty"; }

std::string driver_text(const Export& e, const fs::path& out_pov) {
  const std::string stem = without_extension(out_pov).filename().string();
  const std::string n = std::to_string(e.passes.size());
  std::string t = "// phong POV-Ray export: the driver of its " + n + " passes, animation frame k rendering pass k, so that\n"
                  "//   povray +I" + stem + ".pov +O" + stem + ".frame.png +KFI1 +KFF" + n + " (and the passes' options)\n"
                  "// renders them all in one process, frame k to " + stem + ".frame<k>.png; " + stem +
                  ".sh does that and sums them.\n"
                  "// Each pass file also renders alone.\n"
                  "#version 3.7;\n"
                  "#switch (frame_number)\n";
  for (std::size_t i = 0; i < e.passes.size(); ++i)
    t += "  #case (" + std::to_string(i + 1) + ")  // " + e.passes[i].name + " (" + pass_kind(e.passes[i]) + ")\n    #include \"" +
         pass_files(e, e.passes[i], out_pov).sdl.filename().string() + "\"\n  #break\n";
  t += "  #else\n    #error \"this export has " + std::to_string(e.passes.size()) + " passes: render frames 1 to " +
       std::to_string(e.passes.size()) + " (+KFI1 +KFF" + std::to_string(e.passes.size()) + ")\"\n#end\n";
  return t;
}

std::string quoted_command(const std::string& program, const std::vector<std::string>& args) {
  std::string line = program;
  for (const std::string& a : args) {
    line += ' ';  // appended piecewise: GCC 12 warns falsely (-Wrestrict) on " " + std::string
    line += shell_quote(a);
  }
  return line + "\n";
}

std::string script_text(const Export& e, const fs::path& out_pov) {
  const fs::path local = out_pov.filename();  // the script runs in its own folder
  const std::string stem = without_extension(local).string();
  const Pass& first = e.passes.front();
  const int n = first.downsample;
  std::string s = "#!/bin/sh\n"
                  "# Renders the POV-Ray 3.7 passes of a phong export and combines them into phong's image.\n"
                  "# Written by `phong export-pov`; " + comment_safe(stem) + ".export.md says what is exact and what is approximated.\n#\n";
  if (e.passes.size() > 1) {
    s += "# 1. povray renders the driver " + comment_safe(local.string()) + " as an animation, one process for every pass:\n";
    for (std::size_t i = 0; i < e.passes.size(); ++i) {
      const PassFiles f = pass_files(e, e.passes[i], local);
      s += "#      frame " + std::to_string(i + 1) + ": " + comment_safe(f.sdl.string()) + " -> " + comment_safe(f.image.string()) + " (" +
           pass_kind(e.passes[i]) + ")\n";
    }
  } else {
    s += "# 1. povray renders " + comment_safe(local.string()) + " -> " + comment_safe(pass_files(e, first, local).image.string()) + "\n";
  }
  s += "#    as 16-bit linear PNG at the sample grid's resolution, " + std::to_string(first.width) + "x" + std::to_string(first.height) +
       " (clipped at 1, i.e. at range in scene units).\n"
       "# 2. oiiotool computes, per pixel and channel,\n"
       "#      final = range * box_N( sum over the beauty images of sample / 65535 )\n"
       "#    range = " + sdl_number(e.range) + " (the export divided every light, ambient_light and background by it),\n"
       "#    box_N = the mean of each N x N block, N = " + std::to_string(n) +
       (n > 1 ? ": the N x N samples of one output pixel, " : " (one sample per pixel: nothing to average), ") +
       std::to_string(first.width / n) + "x" + std::to_string(first.height / n) + " pixels;\n"
       "#    an id image (object ids) is not part of the sum. It writes\n"
       "#      " + comment_safe(stem) + ".final.exr  32-bit float, linear, unclipped: phong's image\n"
       "#      " + comment_safe(stem) + ".final.png  8-bit sRGB, clipped at 1: for display\n"
       "# Needs povray (POV-Ray 3.7) and oiiotool (OpenImageIO) on PATH.\n"
       "set -e\n"
       "cd \"$(dirname \"$0\")\"\n"
       "for tool in povray oiiotool; do\n"
       "  command -v \"$tool\" > /dev/null 2>&1 || { echo \"$0: $tool not found on PATH\" >&2; exit 1; }\n"
       "done\n";
  const fs::path first_image = pass_files(e, first, local).image;
  const fs::path output = e.passes.size() > 1 ? fs::path(stem + ".frame.png") : first_image;
  s += quoted_command("povray", driver_arguments(e, local, output));
  s += quoted_command("oiiotool", oiiotool_arguments(e, local));
  return s;
}

Diagnostics write_files(const Export& e, const fs::path& out_pov, const std::vector<fs::path>& inputs) {
  if (e.passes.empty()) return {{out_pov.string(), "nothing to write: the export has no passes"}};
  const fs::path base = without_extension(out_pov);
  // Every file's name is OUT's: an out.txt would have been written as out.pov, beside out.sh.
  if (out_pov.extension() != ".pov")
    return {{out_pov.string(), "is not a .pov file: the export writes OUT.pov, with OUT.sh and OUT.export.md beside "
                               "it, so name it " + base.filename().string() + ".pov"}};
  const fs::path driver = base.string() + ".pov";
  if (e.passes.size() > 1) {
    if (!is_sdl_string_safe(base.filename().string()))
      return {{out_pov.string(), "the name of a multi-pass export must be printable ASCII without '\"' or '\\': its driver " +
                                     driver.filename().string() + " #includes the pass files by name"}};
    for (const Pass& p : e.passes)
      if (p.povray_args != e.passes.front().povray_args)
        return {{out_pov.string(), "the passes differ in their POV-Ray arguments: one driver cannot render them"}};
  }
  const std::string script = script_text(e, driver);
  const std::string driver_sdl = e.passes.size() > 1 ? driver_text(e, driver) : std::string();

  std::vector<FileWrite> files;
  for (const Pass& p : e.passes) files.push_back(text_file(pass_files(e, p, driver).sdl, p.sdl));
  if (e.passes.size() > 1) files.push_back(text_file(driver, driver_sdl));
  for (const SdlFile& f : e.includes) files.push_back(text_file(driver.parent_path() / f.name, f.text));
  files.push_back(text_file(base.string() + ".sh", script, true));
  files.push_back(text_file(base.string() + ".export.md", e.report_markdown));
  for (const FileWrite& f : files)
    for (const fs::path& input : inputs)
      if (same_file(f.path, input))
        return {{f.path.string(), "is the export's input " + input.string() +
                                      ": export to another name (-o), whose files are NAME.pov, NAME.sh and "
                                      "NAME.export.md"}};
  return replace_files(files);
}

}  // namespace

PassFiles pass_files(const Export& e, const Pass& pass, const std::filesystem::path& out_pov) {
  const std::string base = without_extension(out_pov).string();
  if (e.passes.size() <= 1) return PassFiles{base + ".pov", base + ".png"};
  const std::size_t i = pass_index(e, pass);
  return PassFiles{base + "." + pass.name + ".pov", base + ".frame" + frame_number(i + 1, e.passes.size()) + ".png"};
}

std::vector<std::string> povray_arguments(const Pass& pass, const std::filesystem::path& input,
                                          const std::filesystem::path& output) {
  std::vector<std::string> args = pass.povray_args;
  const fs::path dir = input.parent_path().empty() ? fs::path(".") : input.parent_path();
  for (std::string& a : args) {
    replace_all(a, "{input_dir}", pov_path(dir));
    replace_all(a, "{input}", pov_path(input));
    replace_all(a, "{output}", pov_path(output));
  }
  return args;
}

std::vector<std::string> driver_arguments(const Export& e, const std::filesystem::path& input,
                                          const std::filesystem::path& output) {
  if (e.passes.empty()) return {};
  std::vector<std::string> args = povray_arguments(e.passes.front(), input, output);
  if (e.passes.size() > 1) {
    args.push_back("+KFI1");
    args.push_back("+KFF" + std::to_string(e.passes.size()));
  }
  return args;
}

std::vector<std::string> oiiotool_arguments(const Export& e, const std::filesystem::path& out_pov) {
  if (e.passes.empty()) return {};
  const std::string base = without_extension(out_pov).string();
  // No frame-number wildcards ('#', '@') and no {expressions} in the file names.
  std::vector<std::string> args = {"--wildcardoff", "--evaloff"};
  int beauty = 0;
  for (const Pass& p : e.passes) {
    if (p.kind != PassKind::beauty) continue;
    args.push_back("-i");
    args.push_back(pass_files(e, p, out_pov).image.string());
    if (++beauty > 1) args.push_back("--add");
  }
  if (e.range != 1) {
    args.push_back("--mulc");
    args.push_back(sdl_number(e.range));
  }
  const Pass& first = e.passes.front();
  if (first.downsample > 1) {
    // An exact box average: for an integer factor the box filter one output pixel wide weighs
    // the factor x factor input pixels inside the output pixel equally (the same OIIO resize
    // as phong's own box_downsample).
    args.push_back("--resize:filter=box");
    args.push_back(std::to_string(first.width / first.downsample) + "x" + std::to_string(first.height / first.downsample));
  }
  for (const std::string& a : {std::string("-o:datatype=float"), base + ".final.exr", std::string("--colorconvert"),
                               std::string("linear"), std::string("sRGB"), std::string("-o:datatype=uint8"),
                               base + ".final.png"})
    args.push_back(a);
  return args;
}

Diagnostics write_export(const Export& e, const std::filesystem::path& out_pov,
                         const std::vector<std::filesystem::path>& inputs) {
  if (!e.errors.empty()) return e.errors;
  try {
    return write_files(e, out_pov, inputs);
  } catch (const std::exception& ex) {
    return {{out_pov.string(), std::string("cannot write the export: ") + ex.what()}};
  }
}

Diagnostics write_includes(const Export& e, const std::filesystem::path& dir) {
  if (!e.errors.empty()) return e.errors;
  try {
    std::vector<FileWrite> files;
    for (const SdlFile& f : e.includes) files.push_back(text_file(dir / f.name, f.text));
    return replace_files(files);
  } catch (const std::exception& ex) {
    return {{dir.string(), std::string("cannot write the export's include files: ") + ex.what()}};
  }
}

}  // namespace phong::pov
