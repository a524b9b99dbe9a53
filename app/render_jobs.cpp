#include "app/render_jobs.h"

#include <charconv>
#include <filesystem>

#include "scene/loader.h"

namespace phong {

namespace {

std::optional<int> parse_side(std::string_view s) {
  int v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size() || v < 1 || v > kMaxImageSide) return std::nullopt;
  return v;
}

}  // namespace

std::optional<ImageSize> parse_image_size(const std::string& text) {
  const std::size_t x = text.find_first_of("xX");
  if (x == std::string::npos) return std::nullopt;
  const auto w = parse_side(std::string_view(text).substr(0, x));
  const auto h = parse_side(std::string_view(text).substr(x + 1));
  if (!w || !h) return std::nullopt;
  return ImageSize{*w, *h};
}

std::optional<OutputPattern> OutputPattern::parse(const std::string& text, std::size_t scenes, std::size_t sizes,
                                                  Diagnostics& errors) {
  const std::string where = "-o " + text;
  OutputPattern p;
  bool has[5] = {};
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if ((c == '{' || c == '}') && i + 1 < text.size() && text[i + 1] == c) {
      if (p.pieces_.empty() || p.pieces_.back().kind != Piece::text) p.pieces_.push_back({});
      p.pieces_.back().literal += c;
      ++i;
      continue;
    }
    if (c == '}') {
      errors.push_back({where, "unmatched '}' at character " + std::to_string(i + 1) + " (write }} for a brace)"});
      return std::nullopt;
    }
    if (c != '{') {
      if (p.pieces_.empty() || p.pieces_.back().kind != Piece::text) p.pieces_.push_back({});
      p.pieces_.back().literal += c;
      continue;
    }
    const std::size_t close = text.find('}', i);
    const std::string name = close == std::string::npos ? std::string() : text.substr(i + 1, close - i - 1);
    Piece::Kind kind;
    if (name == "scene") {
      kind = Piece::scene;
    } else if (name == "width") {
      kind = Piece::width;
    } else if (name == "height") {
      kind = Piece::height;
    } else if (name == "samples") {
      kind = Piece::samples;
    } else {
      errors.push_back({where, (close == std::string::npos ? std::string("unclosed '{'")
                                                           : "unknown placeholder {" + name + "}") +
                                   ": the placeholders are {scene}, {width}, {height} and {samples} ({{ for a brace)"});
      return std::nullopt;
    }
    has[kind] = true;
    p.pieces_.push_back({kind, {}});
    i = close;
  }
  if (scenes > 1 && !has[Piece::scene])
    errors.push_back({where, std::to_string(scenes) + " scenes would all be written to one file: put {scene} in the "
                             "output name, e.g. -o 'out/{scene}.png'"});
  if (sizes > 1 && !(has[Piece::width] && has[Piece::height]))
    errors.push_back({where, std::to_string(sizes) + " sizes would be written to one file: put {width} and {height} "
                             "in the output name, e.g. -o 'out/{scene}-{width}x{height}.png'"});
  if (!errors.empty()) return std::nullopt;
  return p;
}

std::string OutputPattern::expand(const std::string& scene_path, int width, int height, int samples) const {
  std::string out;
  for (const Piece& piece : pieces_) {
    switch (piece.kind) {
      case Piece::text: out += piece.literal; break;
      case Piece::scene: out += std::filesystem::path(scene_path).stem().string(); break;
      case Piece::width: out += std::to_string(width); break;
      case Piece::height: out += std::to_string(height); break;
      case Piece::samples: out += std::to_string(samples); break;
    }
  }
  return out;
}

}  // namespace phong
