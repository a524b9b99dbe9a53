// The mesh construction both OBJ parsers end in (internal to phong_scene): corners to vertices,
// polygons to triangles, normals normalised and repaired.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include <glm/vec3.hpp>

#include "scene/huge_pages.h"
#include "scene/obj_triangulate.h"
#include "scene/scene.h"

namespace phong::obj_detail {

// push_back for arrays that may grow to tens of megabytes: when full, the elements move to a
// block of twice the size that was advised before the move wrote to it (vector's own growth
// would write first).
template <class T>
void push_back_fresh(std::vector<T>& v, const T& value) {
  if (v.size() == v.capacity()) {
    std::vector<T> bigger;
    reserve_huge(bigger, std::max<std::size_t>(1024, 2 * v.size()));
    bigger.insert(bigger.end(), v.begin(), v.end());
    v.swap(bigger);
  }
  v.push_back(value);
}


struct ObjCorner {
  int position = 0;  // 0-based index of a "v" in file order, relative indices resolved
  int normal = -1;   // 0-based index of a "vn"; < 0: this corner has none
};

// Builds the mesh face by face: a vertex per distinct (v, vn) pair, or per v alone when not
// every corner of the file has a normal, numbered in order of first use; each face triangulated
// as it comes (see triangulate); at the end the normals normalised, zero ones repaired.
class MeshBuilder {
 public:
  // `positions` and `normals` are the file's "v" and "vn" in file order; they may grow between
  // faces (the fast parser adds lines as it reads them). The counts only size the arrays.
  MeshBuilder(const std::vector<Vec3>& positions, const std::vector<Vec3>& normals,
              bool with_normals, Mesh& mesh, std::size_t expected_vertices,
              std::size_t expected_triangles)
      : positions_(positions), normals_(normals), with_normals_(with_normals), mesh_(mesh) {
    reserve_huge(first_use_, expected_vertices);
    reserve_huge(mesh_.positions, expected_vertices);
    if (with_normals_) reserve_huge(mesh_.normals, expected_vertices);
    reserve_huge(mesh_.indices, expected_triangles);
  }

  bool with_normals() const { return with_normals_; }

  // Every corner's position (and normal, with normals) must index the arrays as they are now.
  void add_face(const ObjCorner* corners, std::size_t count) {
    face_vertices_.clear();
    for (std::size_t k = 0; k < count; ++k) face_vertices_.push_back(vertex_of(corners[k]));
    triangulate(face_vertices_, mesh_.positions, mesh_.indices, triangulation_budget_);
  }

  // Normalises; a zero "vn" becomes the area-weighted normal of the triangles around the vertex
  // (the cross products of their edges are twice their areas times their unit normals), or
  // +z if those are all degenerate, where no ray can hit them and the value is never used.
  void finish();

 private:
  // Nearly every position is used with one normal only, so the first pair of each position is
  // kept in a flat table; only a second normal at the same position needs the hash map.
  struct FirstUse {
    int vertex = -1;  // the vertex of the first pair with this position, or -1
    int normal = -1;  // that pair's normal
  };

  int vertex_of(const ObjCorner& corner) {
    const int n = with_normals_ ? corner.normal : -1;
    const auto position = static_cast<std::size_t>(corner.position);
    if (position >= first_use_.size()) first_use_.resize(positions_.size());
    FirstUse& first = first_use_[position];
    if (first.vertex >= 0 && first.normal == n) return first.vertex;
    const int next = static_cast<int>(mesh_.positions.size());
    if (first.vertex < 0) {
      first = {next, n};
    } else {
      const std::uint64_t key = (std::uint64_t{static_cast<std::uint32_t>(corner.position)} << 32) |
                                static_cast<std::uint32_t>(n);
      const auto [it, inserted] = other_pairs_.try_emplace(key, next);
      if (!inserted) return it->second;
    }
    push_back_fresh(mesh_.positions, positions_[position]);
    if (n >= 0) push_back_fresh(mesh_.normals, normals_[static_cast<std::size_t>(n)]);
    return next;
  }

  const std::vector<Vec3>& positions_;
  const std::vector<Vec3>& normals_;
  const bool with_normals_;
  Mesh& mesh_;
  std::vector<FirstUse> first_use_;  // per position
  std::unordered_map<std::uint64_t, int> other_pairs_;
  std::vector<int> face_vertices_;
  std::size_t triangulation_budget_ = kTriangulationBudget;
};

}  // namespace phong::obj_detail
