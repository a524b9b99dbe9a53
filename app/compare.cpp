// phong compare: options, terminal output and exit status (app/compare.h).
#include "app/compare.h"
#include "app/cli.h"
#include "app/progress.h"
#include "app/warnings.h"

#include <atomic>
#include <cstdio>
#include <optional>
#include <string>

#include "image/image_library.h"
#include "scene/loader.h"
#include "validation/compare_image.h"

namespace phong {

struct CompareCommand {
  CLI::App* cmd = nullptr;
  std::string scene, image, encoding;
  std::optional<double> fail, warn;
  double fail_percent = 0;
  std::string report;
  std::optional<int> samples;
  int threads = 0;
  bool no_warnings = false;
  ProgressOptions progress;
};

std::shared_ptr<CompareCommand> add_compare_command(CLI::App& app) {
  auto c = std::make_shared<CompareCommand>();
  c->cmd = app.add_subcommand("compare", "compare another renderer's image of a scene with phong's (idiff's exit status)");
  c->cmd->add_option("scene", c->scene, "scene file (JSON)")->required();
  c->cmd->add_option("image", c->image, "the image to test (PNG, JPEG, TIFF, EXR, HDR, PFM, ...)")->required();
  c->cmd->add_option("--encoding", c->encoding, "how IMAGE's values are encoded (default: 8-bit sRGB, else linear)")
      ->check(CLI::IsMember({"linear", "srgb"}));
  c->cmd->add_option("--fail", c->fail, "fail above this many LSB of the image's format (default 1)")
      ->check(CLI::NonNegativeNumber);
  c->cmd->add_option("--warn", c->warn, "warn above this many LSB (default min(1, --fail))")->check(CLI::NonNegativeNumber);
  c->cmd->add_option("--fail-percent", c->fail_percent, "fail only if more than P % of interior pixels exceed --fail")
      ->check(CLI::Range(0.0, 100.0));
  c->cmd->add_option("--report", c->report, "write report.json, report.md, report.html and images into this folder");
  c->cmd->add_option("--samples", c->samples, "override output.samples (N×N per pixel)")->check(whole_number_in(1, kMaxSamples));
  c->cmd->add_option("--threads", c->threads, "phong render threads (0: all)")->check(whole_number_in(0, 1024));
  add_no_warnings_flag(c->cmd, c->no_warnings);
  add_progress_options(*c->cmd, c->progress);
  return c;
}

bool parsed(const CompareCommand& command) { return command.cmd->parsed(); }

int run_compare(const CompareCommand& c) {
  // Before the scene is even loaded; no status line, as nothing was compared.
  if (!c.report.empty())
    if (const Diagnostics e = compare_report_problem(c.report, c.scene, c.image); !e.empty()) {
      std::fputs(format(e).c_str(), stderr);
      return static_cast<int>(CompareStatus::unreadable);
    }
  if (const Diagnostics missing = image_library_ready(); !missing.empty()) {
    std::fputs(format(missing).c_str(), stderr);
    return static_cast<int>(CompareStatus::unreadable);
  }
  WarningPrinter(!c.no_warnings && !c.progress.quiet).print_file(c.scene, [&](Scene& s) {
    if (c.samples) s.output.samples = *c.samples;
  });
  CompareOptions o;
  o.encoding = c.encoding == "srgb" ? ImageEncoding::srgb : c.encoding == "linear" ? ImageEncoding::linear
                                                                                   : ImageEncoding::automatic;
  o.fail_lsb = c.fail;
  o.warn_lsb = c.warn;
  o.fail_percent = c.fail_percent;
  o.samples = c.samples;
  o.threads = c.threads;
  o.report_dir = c.report;
  // Progress: the tiles of phong's reference render, then, for an image that warns or fails,
  // the steps of its diagnosis (a few renders' worth), as an item of its own.
  Progress progress(c.progress, "compare");
  progress.begin(c.image);
  std::atomic<int> tiles{0};  // set by the render threads
  o.tile_done = [&](int done, int total) {
    tiles = total;
    progress.update({{"tiles", done, total}});
  };
  int steps = 0;  // of the diagnosis, once it has begun
  o.diagnosis_step_done = [&](int done, int total) {
    if (steps == 0) {
      progress.finish({{"tiles", tiles, tiles}});
      progress.begin(c.image + " (diagnosis)");
      steps = total;
    }
    progress.update({{"steps", done, total}});
  };
  const CompareReport r = compare_image(c.scene, c.image, o);
  if (steps > 0)
    progress.finish({{"steps", steps, steps}});
  else
    progress.finish({{"tiles", tiles, tiles}});
  if (r.status == CompareStatus::unreadable || r.status == CompareStatus::sizes_differ) {
    std::fputs(format(r.errors).c_str(), stderr);
    std::printf("%s\n", to_string(r.status));
    return static_cast<int>(r.status);
  }
  static const char* const channel[] = {"R", "G", "B"};
  std::printf("compare: %s against phong's %s at %dx%d, %dx%d samples\n", r.image.c_str(), r.scene.c_str(), r.width,
              r.height, r.samples, r.samples);
  std::printf("image: %s %s, decoded as %s (%s)\n", r.data_type.c_str(), r.file_format.c_str(), to_string(r.encoding),
              r.encoding_reason.c_str());
  std::printf("thresholds: --fail %g LSB, --warn %g LSB, --fail-percent %g; %s; %s\n", r.fail_lsb, r.warn_lsb,
              r.fail_percent, r.lsb_meaning.c_str(), r.threshold_reason.c_str());
  std::printf("pixels: %lld interior, %lld edge (excluded: phong's samples there or beside see different objects)\n",
              static_cast<long long>(r.interior_pixels), static_cast<long long>(r.edge_pixels));
  if (r.stats.max_x >= 0)
    std::printf("interior: max %.3f LSB at (%d, %d) %s, mean %.4f, RMS %.4f LSB; %lld pixels over --warn, %lld over --fail\n",
                r.stats.max, r.stats.max_x, r.stats.max_y, channel[r.stats.max_channel], r.stats.mean, r.stats.rms,
                static_cast<long long>(r.over_warn), static_cast<long long>(r.over_fail));
  else
    std::printf("interior: identical (max 0 LSB)\n");
  constexpr std::size_t kPrinted = 5;
  for (std::size_t k = 0; k < r.worst.size() && k < kPrinted; ++k) {
    const ComparePixel& f = r.worst[k];
    std::string objects;
    for (const std::string& name : f.objects) objects += (objects.empty() ? "" : ", ") + name;
    std::printf("  pixel (%d, %d) %s: phong %.6g, image %.6g (linear), %.3f LSB%s, sees %s (inspect: %s)\n", f.x, f.y,
                channel[f.channel], f.phong, f.image, f.error_lsb, f.over_fail ? " > --fail" : "", objects.c_str(),
                compare_explain_command(r, f.x, f.y).c_str());
  }
  for (const DiagnosisFinding& d : r.diagnosis) std::printf("diagnosis: %s: %s\n", d.code.c_str(), d.message.c_str());
  if (!r.errors.empty()) {  // the report could not be written
    std::fputs(format(r.errors).c_str(), stderr);
    std::printf("%s\n", to_string(r.status));
    return static_cast<int>(CompareStatus::unreadable);
  }
  if (!c.report.empty()) std::printf("report: %s\n", (std::filesystem::path(c.report) / "report.html").c_str());
  std::printf("%s\n", to_string(r.status));
  return static_cast<int>(r.status);
}

}  // namespace phong
