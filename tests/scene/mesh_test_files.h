// What the mesh-file and glTF import tests share: the real models of Debian's
// assimp-testmodels, and base64 for glTF buffers embedded as data URIs in generated files.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

#include "../support/requirements.h"

namespace phong::test {

// The package's models (PLY/, STL/, OFF/, OBJ/, glTF2/, …).
inline const std::filesystem::path kAssimpModels = "/usr/share/assimp/models";

// RFC 4648 base64 with padding.
inline std::string base64(const std::string& bytes) {
  static const char* t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    std::uint32_t v = static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[i])) << 16;
    if (i + 1 < bytes.size()) v |= static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[i + 1])) << 8;
    if (i + 2 < bytes.size()) v |= static_cast<unsigned char>(bytes[i + 2]);
    out += t[(v >> 18) & 63];
    out += t[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? t[(v >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? t[v & 63] : '=';
  }
  return out;
}

}  // namespace phong::test

// Skips (fails under CI=true) unless a file of assimp-testmodels is there.
#define REQUIRE_DEBIAN_MODEL(path) PHONG_REQUIRE(std::filesystem::exists(path), (path) << " (Debian package assimp-testmodels)")
