// glTF 2.0 (.gltf with external or embedded buffers, .glb) → Mesh, through tinygltf (Debian's
// libtinygltf 2.7) for the document and its buffers; the accessors, primitives and node
// hierarchy are read here (mesh_file.h, gltf_document.h). A file is parsed once
// (read_gltf_file) and any number of meshes picked from it (load_gltf_mesh): its default scene,
// one mesh by name or index, or one primitive of that mesh.
//
// Why not assimp, which reads the other formats: assimp 5.2's glTF reader (a) stores meshes in
// the order it first meets them while walking the nodes, not in file order, so a mesh cannot be
// found by its index or name (its aiMesh names are renamed per primitive); (b) drops triangles
// with an index out of range, logging a warning only (the package's IndexOutOfRange.gltf loads
// with 11 of its 12 triangles); (c) loads a Draco-compressed primitive without decoding it and
// says nothing. Here each of those is an error at its JSON pointer.
//
// Primitives: modes 4 (triangles), 5 (strip) and 6 (fan), as the specification numbers their
// triangles (strip: {i, i+1+i%2, i+2−i%2}; fan: {i+1, i+2, 0}); points and lines, morph
// targets, sparse accessors, Draco and meshopt compression, GPU instancing and non-float
// POSITION/NORMAL (KHR_mesh_quantization) are errors. Images are not decoded.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/matrix.hpp>
#include <nlohmann/json.hpp>
#include <tiny_gltf.h>

#include "scene/gltf_document.h"
#include "scene/mesh_file.h"
#include "scene/mesh_normals.h"

namespace phong::mesh_detail {
namespace {

using DMat4 = glm::dmat4;

bool skip_image(tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int,
                void*) {
  return true;  // geometry only: images are neither decoded nor required
}

std::string trim(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  for (std::size_t at = s.find('\n'); at != std::string::npos; at = s.find('\n', at)) s.replace(at, 1, "; ");
  return s;
}

std::string in_quotes(const std::string& s) { return "\"" + s + "\""; }

class GltfReader {
 public:
  GltfReader(const tinygltf::Model& model, const std::string& file, Mesh& mesh, CappedDiagnostics& errors)
      : model_(model), file_(file), mesh_(mesh), errors_(errors) {}

  bool error(const std::string& pointer, const std::string& message) {
    return errors_.add({file_ + "#" + pointer, message});
  }
  bool full() const { return errors_.full(); }

  // The file's mesh named `name`, or -1 with an error.
  int mesh_named(const std::string& name) {
    std::vector<int> named;
    std::string names;
    for (std::size_t i = 0; i < model_.meshes.size(); ++i) {
      const std::string& n = model_.meshes[i].name;
      if (n == name) named.push_back(static_cast<int>(i));
      if (!n.empty() && names.size() < 200) names += (names.empty() ? "" : ", ") + in_quotes(n);
    }
    if (named.empty()) {
      error("/meshes", "no mesh is named " + in_quotes(name) + " (the file's named meshes: " +
                           (names.empty() ? "none" : names) + ")");
      return -1;
    }
    if (named.size() > 1) {
      error("/meshes", std::to_string(named.size()) + " meshes are named " + in_quotes(name) + " (#/meshes/" +
                           std::to_string(named[0]) + " and #/meshes/" + std::to_string(named[1]) +
                           "); the name must pick one");
      return -1;
    }
    return named[0];
  }

  // The mesh at `index`, or at the index of the one mesh named `name`; -1 with an error.
  int mesh_index(const GltfPick& pick) {
    if (pick.index < 0) return mesh_named(pick.name);
    if (static_cast<std::size_t>(pick.index) >= model_.meshes.size()) {
      error("/meshes", "mesh " + std::to_string(pick.index) + " does not exist (the file has " +
                           std::to_string(model_.meshes.size()) + " meshes)");
      return -1;
    }
    return pick.index;
  }

  // One primitive of mesh `index`; false with an error when it has no such primitive.
  bool add_primitive_of(int index, int primitive, const DMat4& world) {
    const tinygltf::Mesh& m = model_.meshes[static_cast<std::size_t>(index)];
    const std::string at = "/meshes/" + std::to_string(index);
    if (static_cast<std::size_t>(primitive) >= m.primitives.size())
      return error(at + "/primitives", "primitive " + std::to_string(primitive) + " does not exist (mesh " +
                                           std::to_string(index) + (m.name.empty() ? "" : " " + in_quotes(m.name)) +
                                           " has " + std::to_string(m.primitives.size()) + " primitives)"),
             false;
    add_primitive(m.primitives[static_cast<std::size_t>(primitive)], at + "/primitives/" + std::to_string(primitive),
                  world);
    return true;
  }

  // Every mesh of the default scene's nodes, each moved by its node's world transform.
  void scene() {
    const int s = gltf::default_scene(model_);
    if (s < 0 || static_cast<std::size_t>(s) >= model_.scenes.size()) {
      error("/scenes", model_.scenes.empty()
                           ? "the file has no scene, so nothing to render by default; pick a mesh with \"mesh\": \"name\""
                           : "\"scene\" " + std::to_string(s) + " is not one of the file's " +
                                 std::to_string(model_.scenes.size()) + " scenes");
      return;
    }
    gltf::walk_scene(
        model_, s,
        [&](int n, const DMat4& world, const std::string& at) {
          const tinygltf::Node& node = model_.nodes[static_cast<std::size_t>(n)];
          if (node.mesh < 0) return;
          if (static_cast<std::size_t>(node.mesh) >= model_.meshes.size())
            error(at + "/mesh", "mesh " + std::to_string(node.mesh) + " does not exist (the file has " +
                                    std::to_string(model_.meshes.size()) + " meshes)");
          else
            add_mesh(node.mesh, world);
        },
        [&](const std::string& at, const std::string& message) { return error(at, message) && !full(); });
  }

  void add_mesh(int index, const DMat4& world) {
    const tinygltf::Mesh& m = model_.meshes[static_cast<std::size_t>(index)];
    for (std::size_t p = 0; p < m.primitives.size() && !full(); ++p)
      add_primitive(m.primitives[p], "/meshes/" + std::to_string(index) + "/primitives/" + std::to_string(p), world);
  }

  void finish(const std::string& format_name) {
    if (!errors_.empty()) return;
    if (mesh_.indices.empty()) {
      errors_.add({file_, "the " + format_name + " file has no triangles: " +
                              (primitives_ == 0 ? std::string("its scene holds no mesh primitive")
                                                : "its primitives hold no triangle")});
      return;
    }
    if (!all_have_normals_) mesh_.normals.clear();
    repair_normals(mesh_);
  }

 private:
  // The bytes of an accessor's elements: pointer to element 0, stride; false with an error.
  bool view(int index, const std::string& at, int component, int type, const unsigned char*& data,
            std::size_t& stride, std::size_t& count, const char* what) {
    if (index < 0 || static_cast<std::size_t>(index) >= model_.accessors.size())
      return error(at, std::string(what) + " accessor " + std::to_string(index) + " does not exist"), false;
    const tinygltf::Accessor& a = model_.accessors[static_cast<std::size_t>(index)];
    const std::string aat = "/accessors/" + std::to_string(index);
    if (a.sparse.isSparse) return error(aat + "/sparse", "sparse accessors are not supported"), false;
    if (type != a.type || (component >= 0 && component != a.componentType))
      return error(aat, std::string(what) + " must be " +
                            (type == TINYGLTF_TYPE_VEC3 ? "VEC3 of FLOAT (5126)" : "SCALAR") +
                            " here (componentType " + std::to_string(a.componentType) + ")"),
             false;
    count = a.count;
    if (a.bufferView < 0 || static_cast<std::size_t>(a.bufferView) >= model_.bufferViews.size())
      return error(aat + "/bufferView", "an accessor without a buffer view (all zeros) is not supported"), false;
    const tinygltf::BufferView& v = model_.bufferViews[static_cast<std::size_t>(a.bufferView)];
    if (v.extensions.count("EXT_meshopt_compression"))
      return error("/bufferViews/" + std::to_string(a.bufferView) + "/extensions/EXT_meshopt_compression",
                   "buffer views compressed with EXT_meshopt_compression are not decoded"),
             false;
    if (v.buffer < 0 || static_cast<std::size_t>(v.buffer) >= model_.buffers.size())
      return error("/bufferViews/" + std::to_string(a.bufferView) + "/buffer", "the buffer does not exist"), false;
    const std::vector<unsigned char>& buffer = model_.buffers[static_cast<std::size_t>(v.buffer)].data;
    const int s = a.ByteStride(v);
    const std::size_t size = static_cast<std::size_t>(tinygltf::GetComponentSizeInBytes(static_cast<std::uint32_t>(a.componentType)) *
                                                      tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(a.type)));
    if (s <= 0 || size == 0) return error(aat, "invalid component type or byte stride"), false;
    stride = static_cast<std::size_t>(s);
    const std::size_t begin = v.byteOffset + a.byteOffset;
    const std::size_t need = count == 0 ? 0 : (count - 1) * stride + size;
    if (v.byteOffset > buffer.size() || v.byteLength > buffer.size() - v.byteOffset || a.byteOffset > v.byteLength ||
        need > v.byteLength - a.byteOffset)
      return error(aat, "its " + std::to_string(count) + " elements do not fit in buffer view " +
                            std::to_string(a.bufferView) + " (or the view in its buffer)"),
             false;
    data = buffer.data() + begin;
    return true;
  }

  void add_primitive(const tinygltf::Primitive& p, const std::string& at, const DMat4& world) {
    ++primitives_;
    static const char* const modes[] = {"points", "lines", "line loop", "line strip"};
    bool ok = true;
    for (const char* ext : {"KHR_draco_mesh_compression", "EXT_meshopt_compression"})
      if (p.extensions.count(ext))
        ok = error(at + "/extensions/" + ext, std::string("the primitive is compressed with ") + ext +
                                                  ", which phong does not decode; decompress the file first "
                                                  "(e.g. gltf-transform copy)") && false;
    if (p.mode >= 0 && p.mode < 4)
      { error(at + "/mode", "mode " + std::to_string(p.mode) + " (" + modes[p.mode] +
                                   "): phong renders triangles only (modes 4, 5, 6: triangles, strip, fan)"); ok = false; }
    else if (p.mode > 6)
      { error(at + "/mode", "mode " + std::to_string(p.mode) + " is not a glTF primitive mode"); ok = false; }
    if (!p.targets.empty())
      { error(at + "/targets", std::to_string(p.targets.size()) +
                                      " morph target(s): morph targets are not supported"); ok = false; }
    const auto position = p.attributes.find("POSITION");
    if (position == p.attributes.end())
      { error(at + "/attributes", "the primitive has no POSITION"); ok = false; }
    if (!ok) return;

    const unsigned char* pdata = nullptr;
    std::size_t pstride = 0, vertices = 0;
    if (!view(position->second, at + "/attributes/POSITION", TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3,
              pdata, pstride, vertices, "POSITION"))
      return;
    const unsigned char* ndata = nullptr;
    std::size_t nstride = 0, ncount = 0;
    const auto normal = p.attributes.find("NORMAL");
    if (normal != p.attributes.end()) {
      if (!view(normal->second, at + "/attributes/NORMAL", TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, ndata,
                nstride, ncount, "NORMAL"))
        return;
      if (ncount != vertices)
        return void(error(at + "/attributes/NORMAL", "NORMAL has " + std::to_string(ncount) +
                                                         " elements, POSITION " + std::to_string(vertices)));
    } else {
      all_have_normals_ = false;
    }
    const std::size_t base = mesh_.positions.size();
    if (base + vertices > static_cast<std::size_t>(INT32_MAX))
      return void(error(at, "more than 2^31 vertices in all"));

    // Indices, or 0..n-1.
    std::vector<std::uint32_t> idx;
    if (p.indices >= 0) {
      const unsigned char* idata = nullptr;
      std::size_t istride = 0, icount = 0;
      if (!view(p.indices, at + "/indices", -1, TINYGLTF_TYPE_SCALAR, idata, istride, icount, "indices")) return;
      const int ct = model_.accessors[static_cast<std::size_t>(p.indices)].componentType;
      if (ct != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && ct != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
          ct != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
        return void(error("/accessors/" + std::to_string(p.indices) + "/componentType",
                          "indices must be unsigned bytes, shorts or ints, got componentType " + std::to_string(ct)));
      idx.resize(icount);
      std::size_t bad = 0, first_bad = 0;
      for (std::size_t k = 0; k < icount; ++k) {
        const unsigned char* e = idata + k * istride;
        if (ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE) {
          idx[k] = *e;
        } else if (ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT) {
          std::uint16_t v;
          std::memcpy(&v, e, 2);
          idx[k] = v;
        } else {
          std::memcpy(&idx[k], e, 4);
        }
        if (idx[k] >= vertices && bad++ == 0) first_bad = k;
      }
      if (bad > 0)
        return void(error(at + "/indices", std::to_string(bad) + " of its " + std::to_string(icount) +
                                               " indices are out of range (the first: " + std::to_string(idx[first_bad]) +
                                               ", element " + std::to_string(first_bad) + "); POSITION has " +
                                               std::to_string(vertices) + " vertices"));
    } else {
      idx.resize(vertices);
      for (std::size_t k = 0; k < vertices; ++k) idx[k] = static_cast<std::uint32_t>(k);
    }

    const glm::dmat3 linear(world);
    glm::dmat3 normal_map(glm::cross(linear[1], linear[2]), glm::cross(linear[2], linear[0]),
                          glm::cross(linear[0], linear[1]));  // det · M^-T
    if (glm::determinant(linear) < 0) normal_map = -normal_map;
    std::size_t bad = 0, first_bad = 0;
    for (std::size_t v = 0; v < vertices; ++v) {
      float c[3];
      std::memcpy(c, pdata + v * pstride, sizeof c);
      if (!std::isfinite(c[0]) || !std::isfinite(c[1]) || !std::isfinite(c[2])) {
        if (bad++ == 0) first_bad = v;
        continue;
      }
      mesh_.positions.push_back(Vec3(world * glm::dvec4(c[0], c[1], c[2], 1.0)));
      if (ndata != nullptr) {
        std::memcpy(c, ndata + v * nstride, sizeof c);
        mesh_.normals.push_back(normal_map * Vec3(c[0], c[1], c[2]));  // repaired at the end if zero or not finite
      } else {
        mesh_.normals.push_back(Vec3(0, 0, 0));  // dropped in finish()
      }
    }
    if (bad > 0)
      return void(error("/accessors/" + std::to_string(position->second),
                        std::to_string(bad) + " of its " + std::to_string(vertices) +
                            " POSITION values are not finite numbers (the first: vertex " + std::to_string(first_bad) +
                            "), in " + at));
    const auto b = static_cast<int>(base);
    auto add = [&](std::uint32_t i, std::uint32_t j, std::uint32_t k) {
      mesh_.indices.emplace_back(b + static_cast<int>(i), b + static_cast<int>(j), b + static_cast<int>(k));
    };
    const int mode = p.mode < 0 ? 4 : p.mode;
    if (mode == 4) {
      for (std::size_t t = 0; t + 2 < idx.size(); t += 3) add(idx[t], idx[t + 1], idx[t + 2]);
    } else if (mode == 5) {
      for (std::size_t t = 0; t + 2 < idx.size(); ++t)
        add(idx[t], idx[t + 1 + t % 2], idx[t + 2 - t % 2]);
    } else {
      for (std::size_t t = 0; t + 2 < idx.size(); ++t) add(idx[t + 1], idx[t + 2], idx[0]);
    }
  }

  const tinygltf::Model& model_;
  const std::string& file_;
  Mesh& mesh_;
  CappedDiagnostics& errors_;
  bool all_have_normals_ = true;
  int primitives_ = 0;
};

// When tinygltf refuses a file: whether it requires an extension phong does not decode (its
// accessors then lack the data tinygltf insists on, e.g. Draco's "accessor[0] invalid
// bufferView"), as an error at that extension, or nothing.
std::optional<Diagnostic> required_extension(const std::string& bytes, MeshFormat format, const std::string& file) {
  std::string text = bytes;
  if (format == MeshFormat::glb) {
    if (bytes.size() < 20) return std::nullopt;
    std::uint32_t length = 0;
    std::memcpy(&length, bytes.data() + 12, 4);  // little-endian, as glTF is
    if (length > bytes.size() - 20) return std::nullopt;
    text = bytes.substr(20, length);
  }
  const nlohmann::json d = nlohmann::json::parse(text, nullptr, false);
  if (!d.is_object() || !d.contains("extensionsRequired") || !d["extensionsRequired"].is_array())
    return std::nullopt;
  const auto& required = d["extensionsRequired"];
  for (std::size_t k = 0; k < required.size(); ++k) {
    if (!required[k].is_string()) continue;
    const std::string ext = required[k].get<std::string>();
    if (ext == "KHR_draco_mesh_compression" || ext == "EXT_meshopt_compression")
      return Diagnostic{file + "#/extensionsRequired/" + std::to_string(k),
                        "the file requires " + ext + " (compressed meshes), which phong does not decode; "
                        "decompress the file first (e.g. gltf-transform copy)"};
  }
  return std::nullopt;
}

}  // namespace

MeshLoadResult load_gltf(const std::filesystem::path& path, MeshFormat format, const std::string& mesh_name) {
  const GltfFileResult read = read_gltf_file(path, format);
  if (!read.errors.empty()) {
    MeshLoadResult result;
    result.mesh.file = path;
    result.errors = read.errors;
    return result;
  }
  GltfPick pick;
  pick.name = mesh_name;
  return load_gltf_mesh(*read.file, path, format, pick);
}

}  // namespace phong::mesh_detail

namespace phong {

GltfFileResult read_gltf_file(const std::filesystem::path& path, MeshFormat format) {
  GltfFileResult result;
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
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(&mesh_detail::skip_image, nullptr);
  auto parsed = std::make_shared<GltfFile>();
  parsed->file = file;
  tinygltf::Model& model = parsed->model;
  std::string err, warn;
  const std::string base_dir = path.parent_path().string();
  const bool read =
      format == MeshFormat::glb
          ? loader.LoadBinaryFromMemory(&model, &err, &warn, reinterpret_cast<const unsigned char*>(bytes.data()),
                                        static_cast<unsigned int>(bytes.size()), base_dir)
          : loader.LoadASCIIFromString(&model, &err, &warn, bytes.data(), static_cast<unsigned int>(bytes.size()),
                                       base_dir);
  if (!read) {
    if (std::optional<Diagnostic> ext = mesh_detail::required_extension(bytes, format, file)) {
      result.errors.push_back(*ext);
      return result;
    }
  }
  bytes.clear();
  bytes.shrink_to_fit();
  if (!read) {
    result.errors.push_back({file, "the glTF reader (tinygltf) cannot read it: " +
                                       mesh_detail::trim(err.empty() ? "no reason given" : err)});
    return result;
  }
  if (!model.asset.version.empty() && model.asset.version[0] != '2') {
    result.errors.push_back({file + "#/asset/version", "glTF version " + mesh_detail::in_quotes(model.asset.version) +
                                                           "; phong reads glTF 2.0"});
    return result;
  }
  result.file = std::move(parsed);
  return result;
}

MeshLoadResult load_gltf_mesh(const GltfFile& file, const std::filesystem::path& path, MeshFormat format,
                              const GltfPick& pick) {
  MeshLoadResult result;
  result.mesh.file = path;
  CappedDiagnostics errors(file.file);
  mesh_detail::GltfReader reader(file.model, file.file, result.mesh, errors);
  if (pick.whole_scene()) {
    reader.scene();
  } else if (const int index = reader.mesh_index(pick); index >= 0) {
    if (pick.primitive >= 0)
      reader.add_primitive_of(index, pick.primitive, mesh_detail::DMat4(1.0));
    else
      reader.add_mesh(index, mesh_detail::DMat4(1.0));
  }
  reader.finish(std::string(mesh_format_name(format)));
  result.errors = errors.finish();
  if (!result.errors.empty()) result.mesh = Mesh{{}, {}, {}, path};
  return result;
}

namespace gltf {

Mat4 local_transform(const tinygltf::Node& node) {
  if (node.matrix.size() == 16) {
    Mat4 m;
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) m[c][r] = node.matrix[static_cast<std::size_t>(4 * c + r)];  // both column-major
    return m;
  }
  Mat4 m(1.0);
  if (node.translation.size() == 3)
    m = glm::translate(m, glm::dvec3(node.translation[0], node.translation[1], node.translation[2]));
  if (node.rotation.size() == 4)  // glTF stores (x, y, z, w); glm's constructor takes w first
    m = m * glm::mat4_cast(glm::dquat(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2]));
  if (node.scale.size() == 3) m = glm::scale(m, glm::dvec3(node.scale[0], node.scale[1], node.scale[2]));
  return m;
}

int default_scene(const tinygltf::Model& model) {
  if (model.defaultScene >= 0) return model.defaultScene;
  return model.scenes.empty() ? -1 : 0;
}

void walk_scene(const tinygltf::Model& model, int scene,
                const std::function<void(int node, const Mat4& world, const std::string& pointer)>& visit,
                const std::function<bool(const std::string& pointer, const std::string& message)>& error) {
  std::vector<bool> seen(model.nodes.size(), false);
  struct Item {
    int node;
    Mat4 parent;
    std::string from;
  };
  std::vector<Item> stack;
  const auto& roots = model.scenes[static_cast<std::size_t>(scene)].nodes;
  for (std::size_t k = roots.size(); k-- > 0;)
    stack.push_back({roots[k], Mat4(1.0), "/scenes/" + std::to_string(scene) + "/nodes/" + std::to_string(k)});
  while (!stack.empty()) {
    const Item item = stack.back();
    stack.pop_back();
    if (item.node < 0 || static_cast<std::size_t>(item.node) >= model.nodes.size()) {
      if (!error(item.from, "node " + std::to_string(item.node) + " does not exist (the file has " +
                                std::to_string(model.nodes.size()) + " nodes)"))
        return;
      continue;
    }
    const std::string at = "/nodes/" + std::to_string(item.node);
    if (seen[static_cast<std::size_t>(item.node)]) {
      if (!error(item.from, "node " + std::to_string(item.node) +
                                " is reached twice (glTF nodes form trees: each has one parent at most)"))
        return;
      continue;
    }
    seen[static_cast<std::size_t>(item.node)] = true;
    const tinygltf::Node& node = model.nodes[static_cast<std::size_t>(item.node)];
    if (node.extensions.count("EXT_mesh_gpu_instancing") &&
        !error(at + "/extensions/EXT_mesh_gpu_instancing",
               "GPU instancing (EXT_mesh_gpu_instancing) is not supported: the node's instances would be missing"))
      return;
    const Mat4 world = item.parent * local_transform(node);
    visit(item.node, world, at);
    for (std::size_t c = node.children.size(); c-- > 0;)
      stack.push_back({node.children[c], world, at + "/children/" + std::to_string(c)});
  }
}

}  // namespace gltf

}  // namespace phong
