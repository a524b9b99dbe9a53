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
// glTF files are first read as JSON here (nlohmann, .glb: its JSON chunk) for what assimp 5.2
// either loads silently wrong or reports without a place: Draco-compressed primitives (assimp
// loads the uncompressed accessors, if any, and says nothing), meshopt compression, GPU
// instancing, point and line primitives, morph targets, a version other than 2, and the mesh
// picked by "mesh": "name". Those errors carry the JSON pointer of the element.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <assimp/Importer.hpp>
#include <assimp/mesh.h>
#include <assimp/scene.h>
#include <glm/geometric.hpp>
#include <glm/matrix.hpp>
#include <nlohmann/json.hpp>

#include "scene/mesh_file.h"
#include "scene/mesh_normals.h"
#include "scene/obj_triangulate.h"

namespace phong {

std::optional<MeshFormat> mesh_format_of(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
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
  if (format == MeshFormat::obj && mesh_name.empty()) return load_obj_file(path);
  return mesh_detail::load_with_assimp(path, format, mesh_name);
}

namespace mesh_detail {
namespace {

using nlohmann::json;

std::string quoted(const std::string& s) { return "\"" + s + "\""; }

bool is_gltf(MeshFormat f) { return f == MeshFormat::gltf || f == MeshFormat::glb; }

// What the glTF pre-check found: errors (at "#/pointer"), and the primitives of the file's
// meshes in assimp's order (assimp makes one aiMesh per primitive, mesh by mesh).
struct GltfCheck {
  Diagnostics errors;
  std::vector<unsigned> first_primitive;  // per glTF mesh: index of its first aiMesh
  unsigned primitive_count = 0;
  int picked = -1;  // the glTF mesh "mesh": "name" picked
};

// The JSON of a .glb: its first chunk, which must be JSON (glTF 2.0 binary container).
bool glb_json(const std::string& bytes, std::string& text, std::string& why) {
  auto u32 = [&](std::size_t at) {
    std::uint32_t v = 0;
    for (int k = 3; k >= 0; --k) v = (v << 8) | static_cast<unsigned char>(bytes[at + static_cast<std::size_t>(k)]);
    return v;
  };
  if (bytes.size() < 20 || bytes.compare(0, 4, "glTF") != 0) {
    why = "not a glTF binary file (it does not start with the 12-byte header \"glTF\", version, length)";
    return false;
  }
  if (u32(4) != 2) {
    why = "glTF binary container version " + std::to_string(u32(4)) + "; phong reads glTF 2.0 (version 2)";
    return false;
  }
  const std::uint32_t length = u32(12), type = u32(16);
  if (type != 0x4E4F534Au || length > bytes.size() - 20) {
    why = "the first chunk of a glTF binary file must be its JSON, and it is not";
    return false;
  }
  text = bytes.substr(20, length);
  return true;
}

void check_gltf(const std::string& bytes, MeshFormat format, const std::string& file,
                const std::string& mesh_name, GltfCheck& out) {
  auto error = [&](const std::string& pointer, const std::string& message) {
    out.errors.push_back({file + (pointer.empty() ? "" : "#" + pointer), message});
  };
  std::string text = bytes, why;
  if (format == MeshFormat::glb && !glb_json(bytes, text, why)) return error("", why);
  json d = json::parse(text, nullptr, false);
  if (d.is_discarded() || !d.is_object())
    return error("", "not a glTF file: its JSON does not parse as an object");
  const json* asset = d.contains("asset") ? &d["asset"] : nullptr;
  if (asset == nullptr || !asset->is_object() || !asset->contains("version") ||
      !(*asset)["version"].is_string())
    return error("/asset", "missing \"asset\": {\"version\": \"2.0\"}, which every glTF file has");
  const std::string version = (*asset)["version"].get<std::string>();
  if (version.empty() || version[0] != '2')
    return error("/asset/version", "glTF version " + quoted(version) + "; phong reads glTF 2.0");

  const json empty = json::array();
  auto array_at = [&](const json& o, const char* key) -> const json& {
    return o.is_object() && o.contains(key) && o[key].is_array() ? o[key] : empty;
  };
  const json& meshes = array_at(d, "meshes");
  const json& nodes = array_at(d, "nodes");
  for (std::size_t i = 0; i < meshes.size(); ++i) {
    out.first_primitive.push_back(out.primitive_count);
    out.primitive_count += static_cast<unsigned>(array_at(meshes[i], "primitives").size());
  }

  // The meshes that will be read: the picked one, or those of the default scene's nodes.
  std::vector<bool> used(meshes.size(), false);
  if (!mesh_name.empty()) {
    std::vector<std::size_t> named;
    std::string names;
    for (std::size_t i = 0; i < meshes.size(); ++i) {
      const json& m = meshes[i];
      const std::string name =
          m.is_object() && m.contains("name") && m["name"].is_string() ? m["name"].get<std::string>() : "";
      if (name == mesh_name) named.push_back(i);
      if (!name.empty() && names.size() < 200) names += (names.empty() ? "" : ", ") + quoted(name);
    }
    if (named.empty())
      return error("/meshes", "no mesh is named " + quoted(mesh_name) + " (the file's named meshes: " +
                                  (names.empty() ? "none" : names) + ")");
    if (named.size() > 1)
      return error("/meshes", std::to_string(named.size()) + " meshes are named " + quoted(mesh_name) +
                                  " (#/meshes/" + std::to_string(named[0]) + " and #/meshes/" +
                                  std::to_string(named[1]) + "); the name must pick one");
    out.picked = static_cast<int>(named[0]);
    used[named[0]] = true;
  } else {
    const json& scenes = array_at(d, "scenes");
    std::size_t scene = 0;
    if (d.contains("scene") && d["scene"].is_number_unsigned()) scene = d["scene"].get<std::size_t>();
    std::vector<std::size_t> stack;
    if (scene < scenes.size())
      for (const json& n : array_at(scenes[scene], "nodes"))
        if (n.is_number_unsigned()) stack.push_back(n.get<std::size_t>());
    std::vector<bool> seen(nodes.size(), false);
    while (!stack.empty()) {
      const std::size_t n = stack.back();
      stack.pop_back();
      if (n >= nodes.size() || seen[n]) continue;  // assimp reports bad or cyclic hierarchies
      seen[n] = true;
      const json& node = nodes[n];
      if (!node.is_object()) continue;
      if (node.contains("mesh") && node["mesh"].is_number_unsigned() &&
          node["mesh"].get<std::size_t>() < meshes.size())
        used[node["mesh"].get<std::size_t>()] = true;
      if (node.contains("extensions") && node["extensions"].is_object() &&
          node["extensions"].contains("EXT_mesh_gpu_instancing"))
        error("/nodes/" + std::to_string(n) + "/extensions/EXT_mesh_gpu_instancing",
              "GPU instancing (EXT_mesh_gpu_instancing) is not supported: the node's instances "
              "would be missing");
      for (const json& c : array_at(node, "children"))
        if (c.is_number_unsigned()) stack.push_back(c.get<std::size_t>());
    }
  }

  static const char* const modes[] = {"points", "lines", "line loop", "line strip"};
  for (std::size_t i = 0; i < meshes.size(); ++i) {
    if (!used[i]) continue;
    const json& primitives = array_at(meshes[i], "primitives");
    for (std::size_t j = 0; j < primitives.size(); ++j) {
      const json& p = primitives[j];
      const std::string at = "/meshes/" + std::to_string(i) + "/primitives/" + std::to_string(j);
      if (!p.is_object()) continue;
      if (p.contains("extensions") && p["extensions"].is_object()) {
        for (const char* ext : {"KHR_draco_mesh_compression", "EXT_meshopt_compression"})
          if (p["extensions"].contains(ext))
            error(at + "/extensions/" + ext,
                  std::string("the primitive is compressed with ") + ext +
                      ", which phong's glTF reader (assimp 5.2) does not decode; "
                      "decompress the file first (e.g. gltf-transform copy)");
      }
      if (p.contains("mode") && p["mode"].is_number_unsigned() && p["mode"].get<unsigned>() < 4) {
        const unsigned mode = p["mode"].get<unsigned>();
        error(at + "/mode", "mode " + std::to_string(mode) + " (" + modes[mode] +
                                "): phong renders triangles only (modes 4, 5, 6: triangles, "
                                "strip, fan)");
      }
      if (p.contains("targets") && p["targets"].is_array() && !p["targets"].empty())
        error(at + "/targets", std::to_string(p["targets"].size()) +
                                   " morph target(s): morph targets are not supported (phong "
                                   "renders the base mesh only if they are removed)");
    }
  }
  for (const json& view : array_at(d, "bufferViews"))
    if (view.is_object() && view.contains("extensions") && view["extensions"].is_object() &&
        view["extensions"].contains("EXT_meshopt_compression") && out.errors.empty()) {
      error("/bufferViews", "buffer views compressed with EXT_meshopt_compression, which phong's "
                            "glTF reader (assimp 5.2) does not decode");
      break;
    }
}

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
  Builder(const aiScene& scene, MeshFormat format, std::string file, Mesh& mesh, Diagnostics& errors)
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
  bool error(std::string message) {
    if (errors_.size() >= kMaxReportedErrors) return false;
    errors_.push_back({file_, std::move(message)});
    if (errors_.size() == kMaxReportedErrors) {
      errors_.push_back({file_, "too many errors; stopping"});
      return false;
    }
    return true;
  }

  const aiScene& scene_;
  MeshFormat format_;
  std::string file_;
  Mesh& mesh_;
  Diagnostics& errors_;
  bool all_have_normals_ = true;
  unsigned points_ = 0, lines_ = 0, first_bad_ = 0;
  std::vector<int> corners_;
  std::size_t budget_ = obj_detail::kTriangulationBudget;
};

}  // namespace

MeshLoadResult load_with_assimp(const std::filesystem::path& path, MeshFormat format,
                                const std::string& mesh_name) {
  MeshLoadResult result;
  result.mesh.file = path;
  const std::string file = path.string();
  std::string bytes, reason;
  if (!read_text_file(path, bytes, reason)) {
    result.errors.push_back({file, "cannot read file: " + reason});
    return result;
  }
  GltfCheck gltf;
  if (is_gltf(format)) {
    check_gltf(bytes, format, file, mesh_name, gltf);
    if (!gltf.errors.empty()) {
      result.errors = std::move(gltf.errors);
      if (result.errors.size() > kMaxReportedErrors) {
        result.errors.resize(kMaxReportedErrors);
        result.errors.push_back({file, "too many errors; stopping"});
      }
      return result;
    }
  }

  Assimp::Importer importer;
  // No post-processing (see the top of this file). glTF reads its buffers relative to the file,
  // so it is read by path; the other formats from the bytes already read (and size-checked).
  const aiScene* scene = nullptr;
  const std::string hint = path.extension().string().substr(1);
  if (is_gltf(format)) {
    scene = importer.ReadFile(file, 0u);
  } else {
    std::string lower = hint;
    std::transform(lower.begin(), lower.end(), lower.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    scene = importer.ReadFileFromMemory(bytes.data(), bytes.size(), 0u, lower.c_str());
  }
  bytes.clear();
  bytes.shrink_to_fit();
  const std::string format_name(mesh_format_name(format));
  if (scene == nullptr) {
    std::string why = importer.GetErrorString();
    if (why.empty()) why = "no reason given";
    result.errors.push_back({file, "assimp's " + format_name + " reader cannot read it: " + why});
    return result;
  }
  if ((scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) != 0 && scene->mNumMeshes == 0) {
    result.errors.push_back({file, "the " + format_name + " file has no triangles: it holds no mesh"});
    return result;
  }
  if (is_gltf(format) && scene->mNumMeshes != gltf.primitive_count) {
    result.errors.push_back({file, "assimp read " + std::to_string(scene->mNumMeshes) +
                                       " meshes from the file's " + std::to_string(gltf.primitive_count) +
                                       " primitives, so phong cannot tell which is which"});
    return result;
  }

  Builder builder(*scene, format, file, result.mesh, result.errors);
  if (gltf.picked >= 0) {
    const auto first = gltf.first_primitive[static_cast<std::size_t>(gltf.picked)];
    const auto end = static_cast<std::size_t>(gltf.picked) + 1 < gltf.first_primitive.size()
                         ? gltf.first_primitive[static_cast<std::size_t>(gltf.picked) + 1]
                         : gltf.primitive_count;
    for (unsigned k = first; k < end; ++k) builder.add(k, DMat4(1.0));
  } else if (scene->mRootNode != nullptr) {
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
        result.errors.push_back({file, "the node hierarchy is deeper than 1000 levels"});
        return result;
      }
      const DMat4 world = item.parent * to_glm(item.node->mTransformation);
      for (unsigned k = 0; k < item.node->mNumMeshes; ++k) {
        if (item.node->mMeshes[k] < scene->mNumMeshes) builder.add(item.node->mMeshes[k], world);
        if (!result.errors.empty() && result.errors.back().message == "too many errors; stopping")
          return result;
      }
      // Children pushed in reverse so they are visited in file order.
      for (unsigned c = item.node->mNumChildren; c-- > 0;)
        stack.push_back({item.node->mChildren[c], world, item.depth + 1});
    }
  }
  builder.finish();
  if (!result.errors.empty()) result.mesh = Mesh{{}, {}, {}, path};
  return result;
}

}  // namespace mesh_detail
}  // namespace phong
