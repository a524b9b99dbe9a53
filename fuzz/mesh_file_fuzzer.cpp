// libFuzzer target: the mesh-file readers behind load_mesh_file (mesh_file.h): PLY, STL and OFF
// through assimp, glTF and .glb through tinygltf, each with phong's own triangulation, normal
// repair and checks. The first byte of an input picks the format (byte % 5: PLY, STL, OFF, glTF,
// glb); the rest is the file. The readers take a path, as load_mesh_file does, so the bytes are
// written to one file per process in $TMPDIR (default /tmp) first. Any input must give a mesh
// or diagnostics that name a location, never a crash, a hang or undefined behaviour; a mesh it
// accepts must be well-formed (finite positions and normals, one normal per position or none,
// indices in range).
#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "fuzz/mesh_checks.h"
#include "scene/mesh_file.h"

namespace {

constexpr phong::MeshFormat kFormats[] = {phong::MeshFormat::ply, phong::MeshFormat::stl, phong::MeshFormat::off,
                                          phong::MeshFormat::gltf, phong::MeshFormat::glb};
constexpr const char* kExtensions[] = {".ply", ".stl", ".off", ".gltf", ".glb"};

std::filesystem::path input_path(std::size_t format) {
  const char* dir = std::getenv("TMPDIR");
  return std::filesystem::path(dir && *dir ? dir : "/tmp") /
         ("phong-mesh-fuzz-" + std::to_string(getpid()) + kExtensions[format]);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::size_t format = data[0] % 5;
  const std::filesystem::path path = input_path(format);
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data + 1), static_cast<std::streamsize>(size - 1));
    if (!out) __builtin_trap();  // the harness, not the loader: a full TMPDIR
  }
  const phong::MeshLoadResult result = phong::load_mesh_file(path, kFormats[format]);
  std::filesystem::remove(path);
  if (!result.ok()) {
    for (const phong::Diagnostic& d : result.errors)
      if (d.location.empty() || d.message.empty()) __builtin_trap();
    return 0;
  }
  phong::fuzz::check_mesh(result.mesh);
  return 0;
}
