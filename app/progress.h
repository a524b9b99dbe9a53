// Progress of long commands (render, validate, compare) on stderr. On a terminal, one line
// rewritten in place:  render out.png [#########...........] 45% 120/256 tiles, 1/3 images, 1.2 s, ~1.5 s left
// With --progress json, one JSON object per line, for programs:
//   {"progress":"render","item":"out.png","tiles":120,"tiles_total":256,"images":1,"images_total":3,
//    "elapsed_s":1.2,"remaining_s":1.5}
// The default (--progress auto) is the bar when stderr is a terminal and nothing otherwise, so
// logs and pipes get nothing extra unless asked. --quiet shows neither progress nor warnings.
#pragma once

#include <atomic>
#include <chrono>
#include <mutex>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace phong {

struct ProgressOptions {
  std::string mode = "auto";  // auto, bar, json, none
  bool quiet = false;
};

// Registers --progress and --quiet on a subcommand.
void add_progress_options(CLI::App& cmd, ProgressOptions& options);

// One counter: `done` of `total` `unit`s ("tiles", "scenes", "passes", …).
struct ProgressCount {
  const char* unit;
  long long done, total;
};

class Progress {
 public:
  enum class Mode { none, bar, json };

  Progress(const ProgressOptions& options, const char* command);
  ~Progress() { clear(); }
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  Mode mode() const { return mode_; }
  bool quiet() const { return quiet_; }

  // A new item (an image, a scene): its elapsed time starts now.
  void begin(std::string item);
  // The counts so far; the first drives the bar and the estimate of the time left. Shown at
  // most every 0.1 s (bar) or 0.5 s (json); cheap otherwise, and callable from any thread.
  void update(const std::vector<ProgressCount>& counts);
  // The item's last counts: always shown (json: a last line; the bar: cleared after).
  void finish(const std::vector<ProgressCount>& counts);
  // Erases the bar so other lines can be printed; the next update draws it again.
  void clear();

 private:
  using Clock = std::chrono::steady_clock;
  void show(const std::vector<ProgressCount>& counts);  // with mutex_ held

  Mode mode_;
  bool quiet_;
  const char* command_;
  std::mutex mutex_;
  std::string item_;
  Clock::time_point start_ = Clock::now();
  std::atomic<Clock::rep> next_{0};  // no update is shown before this time
  bool drawn_ = false;                // the bar is on the terminal's current line
};

}  // namespace phong
