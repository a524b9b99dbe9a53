// Diagnostics that library code returns instead of printing or exiting. Each names where the
// problem is (file:line:col for syntax errors, file#/json/pointer for semantic ones) and what
// was expected. Only main() turns them into output and exit codes.
#pragma once

#include <string>
#include <vector>

namespace phong {

struct Diagnostic {
  std::string location;  // "scene.json:3:14" or "scene.json#/objects/2/radius"
  std::string message;   // "expected a number > 0, got -1"

  std::string format() const { return location + ": error: " + message; }
};

using Diagnostics = std::vector<Diagnostic>;

inline std::string format(const Diagnostics& diagnostics) {
  std::string text;
  for (const Diagnostic& d : diagnostics) text += d.format() + "\n";
  return text;
}

}  // namespace phong
