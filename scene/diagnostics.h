// Diagnostics that library code returns instead of printing or exiting. Each names where the
// problem is (file:line:col for syntax errors, file#/json/pointer for semantic ones) and what
// was expected. Only main() turns them into output and exit codes.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace phong {

struct Diagnostic {
  std::string location;  // "scene.json:3:14" or "scene.json#/objects/2/radius"
  std::string message;   // "expected a number > 0, got -1"

  std::string format(const std::string& severity = "error") const { return location + ": " + severity + ": " + message; }
};

using Diagnostics = std::vector<Diagnostic>;

inline std::string format(const Diagnostics& diagnostics) {
  std::string text;
  for (const Diagnostic& d : diagnostics) text += d.format() + "\n";
  return text;
}

// How many errors a loader reports for one file before its one "too many errors; stopping".
inline constexpr std::size_t kMaxReportedErrors = 20;

// The one capped list of errors of one file, which both loaders fill: it reports at most
// `reported` of them, then one line "FILE: error: too many errors; stopping". It keeps up to
// `collected` (> reported) before it refuses more, so a loop over a huge input can stop early:
// the OBJ loader, which finds errors in file order, needs one more than it reports (to know
// there are more); the scene loader, which finds them out of document order and sorts them,
// collects many more so that the first `reported` in document order are among them.
// Each error may carry a sort key (the path of member and element ranks of its place); those
// with equal keys keep the order they were added in.
class CappedDiagnostics {
 public:
  // collected: at least reported + 1, which is also what 0 means.
  explicit CappedDiagnostics(std::string file, std::size_t reported = kMaxReportedErrors,
                             std::size_t collected = 0)
      : file_(std::move(file)), reported_(reported), collected_(std::max(collected, reported + 1)) {}

  // Adds an error unless the list is full; false once it is (this error may be the one that
  // filled it).
  bool add(Diagnostic diagnostic, std::vector<std::uint64_t> order = {}) {
    if (full()) return false;
    entries_.push_back({std::move(order), std::move(diagnostic)});
    return !full();
  }

  bool full() const { return entries_.size() >= collected_; }
  bool empty() const { return entries_.empty(); }
  const std::string& file() const { return file_; }

  // The errors in order of their keys, capped.
  Diagnostics finish() {
    std::stable_sort(entries_.begin(), entries_.end(),
                     [](const Entry& a, const Entry& b) { return a.order < b.order; });
    Diagnostics out;
    for (Entry& e : entries_) {
      if (out.size() == reported_) {
        out.push_back({file_, "too many errors; stopping"});
        break;
      }
      out.push_back(std::move(e.diagnostic));
    }
    entries_.clear();
    return out;
  }

 private:
  struct Entry {
    std::vector<std::uint64_t> order;
    Diagnostic diagnostic;
  };
  std::string file_;
  std::size_t reported_;
  std::size_t collected_;
  std::vector<Entry> entries_;
};

}  // namespace phong
