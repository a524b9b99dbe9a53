// PLY, STL, OFF and glTF 2.0 → Mesh through assimp (mesh_file.h), and the choice of reader by
// extension.
//
// assimp is called with no post-processing flags at all (pFlags = 0): no JoinIdenticalVertices,
// no GenNormals/GenSmoothNormals, no ImproveCacheLocality, no SortByPType, and no Triangulate:
// assimp's Triangulate fans quads from a concave corner and ear-clips larger polygons in its own
// order, which is not the OBJ loader's triangulation, so polygons are triangulated here by the
// OBJ loader's own function (obj_triangulate.h): a convex polygon becomes the fan from its first
// corner, whichever file it came from. Only assimp's always-on ScenePreprocessor runs, which
// touches no geometry.
//
// glTF is not read here but by gltf_loader.cpp (tinygltf), which says why.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include <assimp/Importer.hpp>
#include <assimp/mesh.h>
#include <assimp/scene.h>
#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

#include "scene/mesh_file.h"
#include "scene/mesh_normals.h"
#include "scene/obj_triangulate.h"
#include "scene/text.h"

namespace phong {

std::optional<MeshFormat> mesh_format_of(const std::filesystem::path& path) {
  const std::string ext = lower_extension(path);
  if (ext == ".obj") return MeshFormat::obj;
  if (ext == ".ply") return MeshFormat::ply;
  if (ext == ".stl") return MeshFormat::stl;
  if (ext == ".off") return MeshFormat::off;
  if (ext == ".gltf") return MeshFormat::gltf;
  if (ext == ".glb") return MeshFormat::glb;
  return std::nullopt;
}

std::string_view mesh_format_name(MeshFormat format) {
  switch (format) {
    case MeshFormat::obj: return "OBJ";
    case MeshFormat::ply: return "PLY";
    case MeshFormat::stl: return "STL";
    case MeshFormat::off: return "OFF";
    case MeshFormat::gltf: return "glTF";
    case MeshFormat::glb: return "glTF binary (.glb)";
  }
  return "?";
}

std::string_view mesh_file_extensions() { return ".obj, .ply, .stl, .off, .gltf, .glb"; }

MeshLoadResult load_mesh_file(const std::filesystem::path& path, MeshFormat format,
                              const std::string& mesh_name) {
  if (format == MeshFormat::obj) return load_obj_file(path);
  if (format == MeshFormat::gltf || format == MeshFormat::glb) return mesh_detail::load_gltf(path, format, mesh_name);
  return mesh_detail::load_with_assimp(path, format, mesh_name);
}

namespace mesh_detail {
namespace {

std::string quoted(const std::string& s) { return "\"" + s + "\""; }

using DMat4 = glm::dmat4;

DMat4 to_glm(const aiMatrix4x4& m) {
  // aiMatrix4x4 is row-major (a1..a4 is the first row); glm is column-major.
  const float rows[4][4] = {{m.a1, m.a2, m.a3, m.a4},
                            {m.b1, m.b2, m.b3, m.b4},
                            {m.c1, m.c2, m.c3, m.c4},
                            {m.d1, m.d2, m.d3, m.d4}};
  DMat4 g(1.0);
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) g[c][r] = static_cast<double>(rows[r][c]);
  return g;
}

std::string mesh_label(const aiMesh& m, unsigned index) {
  const std::string name(m.mName.C_Str());
  return name.empty() ? "mesh " + std::to_string(index) : "mesh " + std::to_string(index) + " (" + quoted(name) + ")";
}

class Builder {
 public:
  Builder(const aiScene& scene, MeshFormat format, std::string file, Mesh& mesh, CappedDiagnostics& errors)
      : scene_(scene), format_(format), file_(std::move(file)), mesh_(mesh), errors_(errors) {}

  // Adds one aiMesh moved by `world`.
  void add(unsigned index, const DMat4& world) {
    const aiMesh& m = *scene_.mMeshes[index];
    const std::size_t base = mesh_.positions.size();
    if (base + m.mNumVertices > static_cast<std::size_t>(INT32_MAX)) {
      error(mesh_label(m, index) + ": more than 2^31 vertices in all");
      return;
    }
    const bool normals = m.HasNormals() && format_ != MeshFormat::stl;
    if (!normals) all_have_normals_ = false;
    const glm::dmat3 linear(world);
    // The cofactor matrix det · M^-T (columns: the rows of M^-1 times det), defined for any M;
    // with the sign of det removed it maps normals as M^-T does, up to length.
    glm::dmat3 normal_map(glm::cross(linear[1], linear[2]), glm::cross(linear[2], linear[0]),
                          glm::cross(linear[0], linear[1]));
    if (glm::determinant(linear) < 0) normal_map = -normal_map;
    for (unsigned v = 0; v < m.mNumVertices; ++v) {
      const aiVector3D& p = m.mVertices[v];
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
        if (!error(mesh_label(m, index) + ": vertex " + std::to_string(v) +
                   " has a position that is not a finite number")) return;
        continue;
      }
      mesh_.positions.push_back(Vec3(world * glm::dvec4(p.x, p.y, p.z, 1.0)));
      if (normals) {
        const aiVector3D& n = m.mNormals[v];
        mesh_.normals.push_back(normal_map * Vec3(n.x, n.y, n.z));  // repaired if not finite
      }
    }
    if (mesh_.positions.size() != base + m.mNumVertices) return;
    unsigned points = 0, lines = 0;
    for (unsigned f = 0; f < m.mNumFaces; ++f) {
      const aiFace& face = m.mFaces[f];
      if (face.mNumIndices < 3) {
        if (points + lines == 0) first_bad_ = f;
        (face.mNumIndices == 2 ? lines : points) += 1;
        continue;
      }
      corners_.clear();
      for (unsigned k = 0; k < face.mNumIndices; ++k) {
        if (face.mIndices[k] >= m.mNumVertices) {
          if (!error(mesh_label(m, index) + ": face " + std::to_string(f) + " refers to vertex " +
                     std::to_string(face.mIndices[k]) + ", but the mesh has " +
                     std::to_string(m.mNumVertices) + " vertices")) return;
          corners_.clear();
          break;
        }
        corners_.push_back(static_cast<int>(base + face.mIndices[k]));
      }
      if (corners_.size() >= 3) obj_detail::triangulate(corners_, mesh_.positions, mesh_.indices, budget_);
    }
    points_ += points;
    lines_ += lines;
    if (points + lines > 0 && m.mNumFaces > points + lines)
      error(mesh_label(m, index) + ": " + count(points, "point") + " and " + count(lines, "line") +
            " among its faces (the first is face " + std::to_string(first_bad_) +
            "); phong renders triangles and polygons only: remove them or make them faces");
  }

  void finish() {
    if (!errors_.empty()) return;
    if (mesh_.indices.empty()) {
      std::string what;
      if (points_ + lines_ > 0)
        what = "it holds " + count(points_, "point") + " and " + count(lines_, "line") +
               " and no faces, and phong renders triangles only";
      else if (mesh_.positions.empty())
        what = scene_.mNumMeshes == 0 ? "it holds no mesh" : "its meshes have no vertices";
      else
        what = "it holds " + count(static_cast<unsigned>(mesh_.positions.size()), "vertex") +
               " and no faces (a point cloud), and phong renders triangles only";
      error("the " + std::string(mesh_format_name(format_)) + " file has no triangles: " + what);
      return;
    }
    if (!all_have_normals_) mesh_.normals.clear();
    repair_normals(mesh_);
  }

 private:
  static std::string count(unsigned n, const std::string& what) {
    const std::string plural = what == "vertex" ? "vertices" : what + "s";
    return std::to_string(n) + " " + (n == 1 ? what : plural);
  }
  bool error(std::string message) { return errors_.add({file_, std::move(message)}); }

  const aiScene& scene_;
  MeshFormat format_;
  std::string file_;
  Mesh& mesh_;
  CappedDiagnostics& errors_;
  bool all_have_normals_ = true;
  unsigned points_ = 0, lines_ = 0, first_bad_ = 0;
  std::vector<int> corners_;
  std::size_t budget_ = obj_detail::kTriangulationBudget;
};

// assimp 5.2's PLY reader never returns on a header without its "end_header" line (found by
// mesh_file_fuzzer: three vertices and a face under "end_head" looped for minutes), so that line
// is looked for here first. Real headers hold lines of no keyword (Wuson.ply's third line is
// "Created by Blender3D 247 …"), which assimp skips, so only the first line and the last are
// checked: "ply" and "end_header".
void check_ply_header(const std::string& text, const std::string& file, CappedDiagnostics& errors) {
  std::size_t at = 0;
  for (std::size_t line = 1; at < text.size(); ++line) {
    const std::size_t end = std::min(text.find('\n', at), text.size());
    std::string_view l(text.data() + at, end - at);
    at = end + 1;
    if (!l.empty() && l.back() == '\r') l.remove_suffix(1);
    if (line == 1 && l != "ply") {
      errors.add({file + ":1", "a PLY file starts with the line \"ply\""});
      return;
    }
    if (l == "end_header") return;
  }
  errors.add({file, "the PLY header has no \"end_header\" line (a PLY file is the line \"ply\", header lines, "
                    "\"end_header\", then the data)"});
}

// assimp 5.2's OFF reader clamps a vertex index out of range to the last vertex (logging only),
// which would change the triangles silently: the face lines are checked here first. OFF is
// lines of text: an optional header word ending in "OFF", the counts "V F E", V vertex lines,
// then F face lines "n i1 … in" ('#' starts a comment). Errors name the line.
void check_off_indices(const std::string& text, const std::string& file, CappedDiagnostics& errors) {
  std::size_t at = 0, line = 0;
  auto next_line = [&](std::string& out) {
    while (at < text.size()) {
      const std::size_t end = std::min(text.find('\n', at), text.size());
      out = text.substr(at, end - at);
      at = end + 1;
      ++line;
      const std::size_t hash = out.find('#');
      if (hash != std::string::npos) out.resize(hash);
      if (out.find_first_not_of(" \t\r") != std::string::npos) return true;
    }
    return false;
  };
  std::string l;
  if (!next_line(l)) return;
  {
    std::istringstream first(l);
    std::string word;
    first >> word;
    if (word.size() >= 3 && word.compare(word.size() - 3, 3, "OFF") == 0) {
      if (!(first >> word) && !next_line(l)) return;  // counts on the next line, or this one
      if (first) l = l.substr(l.find(word));
    }
  }
  long long vertices = 0, faces = 0;
  if (!(std::istringstream(l) >> vertices >> faces) || vertices < 0 || faces < 0) return;  // assimp reports it
  for (long long v = 0; v < vertices; ++v)
    if (!next_line(l)) return;
  for (long long f = 0; f < faces && next_line(l); ++f) {
    std::istringstream in(l);
    long long n = 0, index = 0;
    if (!(in >> n)) return;
    for (long long k = 0; k < n && in >> index; ++k) {
      if (index < 0 || index >= vertices) {
        if (!errors.add({file + ":" + std::to_string(line),
                         "face " + std::to_string(f) + " refers to vertex " + std::to_string(index) +
                             ", but the file has " + std::to_string(vertices) + " vertices"}))
          return;
        break;
      }
    }
  }
}

}  // namespace

MeshLoadResult load_with_assimp(const std::filesystem::path& path, MeshFormat format,
                                const std::string&) {
  MeshLoadResult result;
  result.mesh.file = path;
  const std::string file = path.string();
  std::string bytes, reason;
  if (!read_text_file(path, bytes, reason)) {
    result.errors.push_back(cannot_read_file(path, reason));
    return result;
  }
  if (bytes.empty()) {
    result.errors.push_back(empty_mesh_file(path, format));
    return result;
  }
  CappedDiagnostics errors(file);
  if (format == MeshFormat::ply) check_ply_header(bytes, file, errors);
  if (format == MeshFormat::off) check_off_indices(bytes, file, errors);
  if (!errors.empty()) {
    result.errors = errors.finish();
    return result;
  }
  // No post-processing (see the top of this file), from the bytes already read (and size-checked).
  Assimp::Importer importer;
  const std::string hint = lower_extension(path).substr(1);
  const aiScene* scene = importer.ReadFileFromMemory(bytes.data(), bytes.size(), 0u, hint.c_str());
  bytes.clear();
  bytes.shrink_to_fit();
  const std::string format_name(mesh_format_name(format));
  if (scene == nullptr) {
    std::string why = importer.GetErrorString();
    if (why.empty()) why = "no reason given";
    // It read the bytes under a made-up name: the message names the file instead.
    const std::string magic = std::string("$$$___magic___$$$.") + hint;
    for (std::size_t at = why.find(magic); at != std::string::npos; at = why.find(magic))
      why.replace(at, magic.size(), path.filename().string());
    result.errors.push_back({file, "assimp's " + format_name + " reader cannot read it: " + why});
    return result;
  }
  Builder builder(*scene, format, file, result.mesh, errors);
  if (scene->mRootNode != nullptr) {
    struct Item {
      const aiNode* node;
      DMat4 parent;
      int depth;
    };
    std::vector<Item> stack{{scene->mRootNode, DMat4(1.0), 0}};
    while (!stack.empty()) {
      const Item item = stack.back();
      stack.pop_back();
      if (item.depth > 1000) {
        errors.add({file, "the node hierarchy is deeper than 1000 levels"});
        break;
      }
      const DMat4 world = item.parent * to_glm(item.node->mTransformation);
      for (unsigned k = 0; k < item.node->mNumMeshes && !errors.full(); ++k)
        if (item.node->mMeshes[k] < scene->mNumMeshes) builder.add(item.node->mMeshes[k], world);
      if (errors.full()) break;
      // Children pushed in reverse so they are visited in file order.
      for (unsigned c = item.node->mNumChildren; c-- > 0;)
        stack.push_back({item.node->mChildren[c], world, item.depth + 1});
    }
  }
  builder.finish();
  result.errors = errors.finish();
  if (!result.errors.empty()) result.mesh = Mesh{{}, {}, {}, path};
  return result;
}

}  // namespace mesh_detail
}  // namespace phong
