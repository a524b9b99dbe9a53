// The light buffer (Haines and Greenberg, "The Light Buffer: A Shadow-Testing Accelerator",
// 1986): a cube of direction cells around a point light, each listing the BVH leaves whose box
// some direction of the cell meets. A shadow ray runs from its point straight at the light, so
// every point of it lies in one direction from the light: only the leaves of that direction's
// cell can hold its occluder, and they are tested instead of walking the tree from the root.
//
// Exact: the answer is the walk's. The walk finds an occluder only in a leaf whose box the ray
// passes (the widened slab test), and every such box is listed in the ray's cell (the cells'
// ranges are padded far beyond the rounding of the ray's direction and of the slab test, and a
// box within a small distance of the light, where directions are ill-conditioned, is listed
// everywhere). Each listed leaf is tested as the walk tests it: its box with the ray's slab test
// first, then its items; as the ancestors' boxes hold the leaf's and the slab test is monotone
// in the box, the walk reaches every leaf that passes. A cell that would list more than a few
// leaves lists the root instead, i.e. its rays walk the whole tree.
#pragma once

#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include "renderer/bvh.h"

namespace phong {

class LightBuffer {
 public:
  LightBuffer() = default;
  // Cells of `side` × `side` on each cube face around `centre`, over the leaves of `bvh`.
  // `scale` bounds the magnitude of the coordinates the rays and boxes are computed at (the
  // scene's size plus the light's distance from the origin). A cell lists at most
  // `max_leaves` leaves, else the root. Left empty (every ray walks the tree) where the
  // leaves' cells would add up to more than `max_entries`.
  LightBuffer(const Bvh& bvh, const Vec3& centre, int side, double scale, std::size_t max_leaves,
              std::size_t max_entries);

  bool empty() const { return side_ == 0; }
  int side() const { return side_; }
  std::size_t cells() const { return first_.empty() ? 0 : first_.size() - 1; }
  // The subtrees (node indices) to test for a shadow ray whose direction, from its point toward
  // the light, is `to_light`: the cell of −to_light, the direction from the light to the ray.
  std::span<const std::int32_t> subtrees_toward(const Vec3& to_light) const { return subtrees_of(cell_of(-to_light)); }
  std::span<const std::int32_t> subtrees_of(std::size_t cell) const {
    return {nodes_.data() + first_[cell], nodes_.data() + first_[cell + 1]};
  }
  // The cell of a direction from the light (not zero, finite): the face of its largest
  // component (the first of equal ones), then its position on that face, the other two
  // components over that one's magnitude.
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
    const auto side = static_cast<std::size_t>(side_);
    return (static_cast<std::size_t>(face) * side + static_cast<std::size_t>(index(v * scale))) * side +
           static_cast<std::size_t>(index(u * scale));
  }
  // Memory held, for --stats.
  std::size_t bytes() const { return first_.size() * sizeof(std::uint32_t) + nodes_.size() * sizeof(std::int32_t); }

 private:
  // The cell row or column of a position u on a face (u in [−1, 1] for a direction of the face;
  // any u, NaN too, maps to some cell): monotone in u, so a range of u maps to a range of cells.
  int index(double u) const {
    u = u > -2 ? (u < 2 ? u : 2) : -2;
    const int i = static_cast<int>((u + 1) * half_side_);
    return i < 0 ? 0 : (i < side_ ? i : side_ - 1);
  }

  int side_ = 0;
  double half_side_ = 0;
  std::vector<std::uint32_t> first_;  // cell c lists nodes_[first_[c], first_[c + 1])
  std::vector<std::int32_t> nodes_;
};

}  // namespace phong
