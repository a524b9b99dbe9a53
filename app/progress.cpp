// The progress bar and JSON progress lines (app/progress.h).
#include "app/progress.h"

#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>

#include "app/json_text.h"

namespace phong {

void add_progress_options(CLI::App& cmd, ProgressOptions& options) {
  cmd.add_option("--progress", options.mode,
                 "progress on stderr: bar (on a terminal), json (one object per line), none; auto: bar if stderr is a "
                 "terminal")
      ->check(CLI::IsMember({"auto", "bar", "json", "none"}))
      ->capture_default_str();
  cmd.add_flag("--quiet,-q", options.quiet, "no progress and no warnings on stderr (errors still)");
}

Progress::Progress(const ProgressOptions& options, const char* command)
    : mode_(options.quiet || options.mode == "none" ? Mode::none
            : options.mode == "json"                ? Mode::json
            : options.mode == "bar" || isatty(STDERR_FILENO) != 0 ? Mode::bar
                                                                  : Mode::none),
      quiet_(options.quiet),
      command_(command) {}

void Progress::begin(std::string item) {
  if (mode_ == Mode::none) return;
  const std::lock_guard lock(mutex_);
  item_ = std::move(item);
  start_ = Clock::now();
  next_ = 0;
}

void Progress::update(const std::vector<ProgressCount>& counts) {
  if (mode_ == Mode::none || Clock::now().time_since_epoch().count() < next_) return;
  const std::unique_lock lock(mutex_, std::try_to_lock);  // another thread is showing it
  if (!lock.owns_lock()) return;
  const auto now = Clock::now();
  if (now.time_since_epoch().count() < next_) return;
  next_ = (now + (mode_ == Mode::bar ? std::chrono::milliseconds(100) : std::chrono::milliseconds(500)))
              .time_since_epoch()
              .count();
  show(counts);
}

void Progress::finish(const std::vector<ProgressCount>& counts) {
  if (mode_ == Mode::none) return;
  const std::lock_guard lock(mutex_);
  if (mode_ == Mode::json) show(counts);
  if (mode_ == Mode::bar && drawn_) std::fputs("\r\033[K", stderr);
  drawn_ = false;
}

void Progress::clear() {
  if (mode_ != Mode::bar) return;
  const std::lock_guard lock(mutex_);
  if (drawn_) std::fputs("\r\033[K", stderr);
  drawn_ = false;
}

void Progress::show(const std::vector<ProgressCount>& counts) {
  const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
  // The time left, by the first count's rate so far; unknown (null) before its first unit.
  const ProgressCount& lead = counts.front();
  const bool known = lead.done > 0;
  const double remaining = known ? elapsed * static_cast<double>(lead.total - lead.done) / static_cast<double>(lead.done) : 0;
  if (mode_ == Mode::json) {
    json_text::Json::Object o = {{"progress", command_}};
    if (!item_.empty()) o.emplace_back("item", item_);
    for (const ProgressCount& c : counts) {
      o.emplace_back(c.unit, c.done);
      o.emplace_back(std::string(c.unit) + "_total", c.total);
    }
    o.emplace_back("elapsed_s", elapsed);
    o.emplace_back("remaining_s", known ? json_text::Json(remaining) : json_text::Json(nullptr));
    std::fprintf(stderr, "%s\n", json_text::to_text(o, true).c_str());
    std::fflush(stderr);
    return;
  }
  constexpr int kBar = 20;
  const double fraction = lead.total > 0 ? static_cast<double>(lead.done) / static_cast<double>(lead.total) : 0;
  const int filled = std::clamp(static_cast<int>(fraction * kBar), 0, kBar);
  std::string line = "\r\033[K" + std::string(command_) + (item_.empty() ? "" : " " + item_) + " [" +
                     std::string(static_cast<std::size_t>(filled), '#') +
                     std::string(static_cast<std::size_t>(kBar - filled), '.') + "] " +
                     std::to_string(static_cast<int>(fraction * 100)) + "%";
  for (const ProgressCount& c : counts)
    line += (&c == &counts.front() ? " " : ", ") + std::to_string(c.done) + "/" + std::to_string(c.total) + " " + c.unit;
  char times[64];
  if (known) std::snprintf(times, sizeof times, ", %.1f s, ~%.1f s left", elapsed, remaining);
  else std::snprintf(times, sizeof times, ", %.1f s", elapsed);
  line += times;
  // One terminal line, or "\r" would not return to its start: cut to the terminal's width
  // (the text is ASCII but for the item's name, whose UTF-8 may then count a little short).
  winsize size{};
  const std::size_t control = 4;  // "\r\033[K"
  if (ioctl(STDERR_FILENO, TIOCGWINSZ, &size) == 0 && size.ws_col > 1 && line.size() - control >= size.ws_col)
    line.resize(control + size.ws_col - 1);
  std::fputs(line.c_str(), stderr);
  std::fflush(stderr);
  drawn_ = true;
}

}  // namespace phong
