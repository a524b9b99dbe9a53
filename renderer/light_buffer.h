// The light buffer (Haines and Greenberg, "The Light Buffer: A Shadow-Testing Accelerator",
// 1986): for a point light, a cube of direction cells around it, each listing the BVH subtrees
// whose box some direction of the cell meets. A shadow ray runs from its point straight at the
// light, so every point of it lies in one direction from the light: only the subtrees of that
// direction's cell can hold its occluder, and they are walked instead of the tree from the
// root. For a directional light, the same over a grid across its direction: a shadow ray lies
// on one line along it, and the cell its origin projects into lists every subtree whose box the
// cell's lines meet. The subtrees are found top-down: a node whose box covers more than a few
// cells is listed through its children, so a cell lists leaves where the objects are large
// against it, and small subtrees of a mesh's triangles where they are not.
//
// Exact: the answer is the walk's. The walk finds an occluder only in a leaf whose box the ray
// passes (the widened slab test), and every such box is under a subtree listed in the ray's
// cell: the cells' ranges are padded far beyond the rounding of the lookup and of the slab test
// for any ray whose origin lies within the cells' reach (a distance from the light, or from the
// scene for a directional light; a ray from farther away walks the whole tree), a subtree's box
// holds its leaves' boxes, so its cells hold theirs, and a box within a small distance of a
// point light, where directions are ill-conditioned, is listed everywhere. Each listed subtree
// is walked as the whole walk would walk it, with the ray's own slab test; as the ancestors'
// boxes hold the subtree's and the slab test is monotone in the box, the whole walk reaches
// every leaf that passes. A cell that would list more than a few subtrees lists the root
// instead, i.e. its rays walk the whole tree.
#pragma once

#include <cmath>
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include <glm/geometric.hpp>

#include "renderer/bvh.h"
#include "scene/vector_math.h"

namespace phong {

class LightBuffer {
 public:
  LightBuffer() = default;
  // How a light buffer is cut.
  struct Sizes {
    int side = 96;  // cells along a face's side
    // The scene's size (RenderPlan::scene_size, which spans the objects, the camera and the
    // point lights): the cells hold for rays from within 100 sizes of the light.
    double scene = 1;
    std::size_t subtree_cells = 4;  // a subtree covering more cells is listed through its children
    std::size_t max_subtrees = 8;   // a cell of more lists the root instead
    // Left empty (every ray walks the tree) where the subtrees' cells add up to more.
    std::size_t max_entries = std::size_t{1} << 20;
  };
  // A point light at `centre`: side × side cells on each face of the cube, over the tree `bvh`.
  static LightBuffer around_point(const Bvh& bvh, const Vec3& centre, const Sizes& sizes);
  // A directional light whose shadow rays run along `to_light` (unit): side × side cells over
  // the root box's projection on the plane across it, for rays from within 100 sizes of the
  // root box's middle.
  static LightBuffer along_direction(const Bvh& bvh, const Vec3& to_light, const Sizes& sizes);

  bool empty() const { return side_ == 0; }
  std::size_t cells() const { return first_.empty() ? 0 : first_.size() - 1; }

  // The subtrees (node indices) to walk for a shadow ray toward the light (its direction the
  // unit vector toward it, t up to t_max): its cell's, or the root alone where its origin lies
  // beyond the cells' reach (for a point light, where the ray is longer than that).
  std::span<const std::int32_t> subtrees_for(const Ray& ray, double t_max) const {
    if (!parallel_) {
      if (!(t_max <= reach_)) return {&kRoot, 1};
      return subtrees_of(cell_of(-ray.direction));
    }
    if (!(max_abs_component(ray.origin - anchor_) <= reach_)) return {&kRoot, 1};
    return subtrees_of(cell_at(ray.origin));
  }
  std::span<const std::int32_t> subtrees_of(std::size_t cell) const {
    return {nodes_.data() + first_[cell], nodes_.data() + first_[cell + 1]};
  }
  // Around a point light, the cell of a direction from the light (not zero, finite): the face
  // of its largest component (the first of equal ones), then its position on that face, the
  // other two components over that one's magnitude.
  std::size_t cell_of(const Vec3& d) const {
    const double ax = std::abs(d.x), ay = std::abs(d.y), az = std::abs(d.z);
    int face;
    double u, v, major;
    if (ax >= ay && ax >= az) {
      face = d.x < 0;
      major = ax;
      u = d.y;
      v = d.z;
    } else if (ay >= az) {
      face = 2 + (d.y < 0);
      major = ay;
      u = d.z;
      v = d.x;
    } else {
      face = 4 + (d.z < 0);
      major = az;
      u = d.x;
      v = d.y;
    }
    const double scale = 1 / major;
    return cell(face, index(u * scale, 0), index(v * scale, 1));
  }
  // Along a directional light, the cell of a point: where it projects on the plane across the
  // light's direction.
  std::size_t cell_at(const Vec3& p) const {
    return cell(0, index(glm::dot(p, u_axis_), 0), index(glm::dot(p, v_axis_), 1));
  }
  // Memory held, for --stats.
  std::size_t bytes() const { return first_.size() * sizeof(std::uint32_t) + nodes_.size() * sizeof(std::int32_t); }

 private:
  static constexpr std::int32_t kRoot = 0;
  struct CellRange;  // a node's cells on one face (light_buffer.cpp)

  std::size_t cell(int face, int u, int v) const {
    const auto side = static_cast<std::size_t>(side_);
    return (static_cast<std::size_t>(face) * side + static_cast<std::size_t>(v)) * side + static_cast<std::size_t>(u);
  }
  // The cell column (axis 0) or row (axis 1) of a face coordinate (any value, NaN too, maps to
  // one): monotone in it, so a range of coordinates maps to a range of cells.
  int index(double x, int axis) const {
    double c = (x - origin_[axis]) * per_unit_[axis];
    c = c > -1 ? (c < side_ ? c : side_) : -1;
    const int i = static_cast<int>(c);
    return i < 0 ? 0 : (i < side_ ? i : side_ - 1);
  }
  // The cells, from the tree's nodes' face ranges (`faces` of them, filled by ranges_of(box)):
  // false where they would add up to more than max_entries.
  bool build(const Bvh& bvh, int faces, const std::function<void(const Aabb&, CellRange*)>& ranges_of,
             const Sizes& sizes);
  // The cells from the listed subtrees' face ranges (`faces` per subtree, in their order).
  void fill(const std::vector<std::int32_t>& subtrees, const std::vector<CellRange>& ranges, int faces,
            std::size_t max_subtrees);

  bool parallel_ = false;
  int side_ = 0;
  // A face coordinate's cell is (x − origin) · per_unit; around a point light x is in [−1, 1].
  double origin_[2] = {0, 0}, per_unit_[2] = {0, 0};
  Vec3 u_axis_{0}, v_axis_{0};  // a directional light's plane: two unit vectors across it
  Vec3 anchor_{0};              // the light, or the middle of the scene for a directional one
  double reach_ = 0;  // the cells hold for rays from within this of anchor_ (max-norm; a point light's: length)
  std::vector<std::uint32_t> first_;  // cell c lists nodes_[first_[c], first_[c + 1])
  std::vector<std::int32_t> nodes_;
};

}  // namespace phong
