// `phong render` of many scenes at many sizes in one process (reference-image generation: the
// process start-up, ~0.35 s of it loading OpenImageIO's shared libraries, is paid once). Turns
// the scene list, the --size list and the -o pattern into one job per image, and names each
// job's output file by expanding the pattern's placeholders.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "scene/diagnostics.h"

namespace phong {

struct ImageSize {
  int width = 0, height = 0;
};

// "640x360" (or "640X360"); nullopt for anything else, or sides outside 1…16384.
std::optional<ImageSize> parse_image_size(const std::string& text);

// The -o pattern. Placeholders: {scene} (the scene file's name without its extension),
// {width}, {height}, {samples}; "{{" and "}}" stand for literal braces.
class OutputPattern {
 public:
  // Checks the placeholders; with several scenes the pattern must hold {scene}, with several
  // sizes {width} and {height}, or two images would be written to one file.
  static std::optional<OutputPattern> parse(const std::string& text, std::size_t scenes, std::size_t sizes,
                                            Diagnostics& errors);

  std::string expand(const std::string& scene_path, int width, int height, int samples) const;

 private:
  struct Piece {
    enum Kind { text, scene, width, height, samples } kind = text;
    std::string literal;
  };
  std::vector<Piece> pieces_;
};

}  // namespace phong
