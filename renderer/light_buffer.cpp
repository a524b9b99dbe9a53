// Building the light buffer's cells (see light_buffer.h for why testing a cell's leaves gives
// the tree walk's answer).
#include "renderer/light_buffer.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace phong {

namespace {

// A face of the cube: directions whose largest component (by magnitude) is on `axis`, with
// that component's sign `negative`; positions on it are u = d[axis + 1] / |d[axis]| and
// v = d[axis + 2] / |d[axis]| (axes mod 3), in [−1, 1].
struct Face {
  int axis;
  bool negative;
};
constexpr std::array<Face, 6> kFaces{{{0, false}, {0, true}, {1, false}, {1, true}, {2, false}, {2, true}}};

// A box's cells on one face, both ends included; none where lo > hi.
struct CellRange {
  int u_lo = 0, u_hi = -1, v_lo = 0, v_hi = -1;
  bool empty() const { return u_lo > u_hi || v_lo > v_hi; }
  std::size_t count() const {
    return empty() ? 0 : static_cast<std::size_t>(u_hi - u_lo + 1) * static_cast<std::size_t>(v_hi - v_lo + 1);
  }
};

}  // namespace

LightBuffer::LightBuffer(const Bvh& bvh, const Vec3& centre, int side, double scale, std::size_t max_leaves,
                         std::size_t max_entries) {
  if (bvh.empty() || side <= 0) return;
  side_ = side;
  half_side_ = 0.5 * side;
  // Where the directions of a box's points are well-conditioned: a box that comes within
  // `near` of the light is listed in every cell. Beyond it, the direction a shadow ray looks up
  // and the directions of the points where its line meets the box (within the slab test's
  // widening) differ by at most ~8ε·scale / near ≈ 1e-9 (ε the double's epsilon): the cells'
  // ranges are padded by ten times that. A direction of face F has |d[axis]| ≥ |d| / √3, so the
  // points of a box that are farther than `near` from the light and lie in F's directions have
  // their face coordinate above near / 2: only those count.
  const double near = 1e-6 * scale;
  constexpr double kPad = 1e-8;

  // The cells of leaf node n's box, per face (all of them where the box is near the light).
  auto ranges_of = [&](const BvhNode& n, std::array<CellRange, 6>& out) {
    const Aabb b = n.bounds();
    const bool near_light = centre.x >= b.lo.x - near && centre.x <= b.hi.x + near && centre.y >= b.lo.y - near &&
                            centre.y <= b.hi.y + near && centre.z >= b.lo.z - near && centre.z <= b.hi.z + near;
    for (std::size_t f = 0; f < kFaces.size(); ++f) {
      CellRange& r = out[f];
      r = CellRange{};
      if (near_light) {
        r = {0, side_ - 1, 0, side_ - 1};
        continue;
      }
      const int a = kFaces[f].axis, ua = (a + 1) % 3, va = (a + 2) % 3;
      double x0 = kFaces[f].negative ? centre[a] - b.hi[a] : b.lo[a] - centre[a];
      const double x1 = kFaces[f].negative ? centre[a] - b.lo[a] : b.hi[a] - centre[a];
      if (!(x1 >= near / 2)) continue;  // none of the box's points is in this face's directions
      x0 = std::max(x0, near / 2);
      // Over x in [x0, x1] and y in [y0, y1], y / x is least at y0 / x0 or y0 / x1, greatest at
      // y1 / x0 or y1 / x1.
      auto range = [&](int axis, int& lo, int& hi) {
        const double y0 = b.lo[axis] - centre[axis], y1 = b.hi[axis] - centre[axis];
        const double r0 = std::min(y0 / x0, y0 / x1) - kPad, r1 = std::max(y1 / x0, y1 / x1) + kPad;
        if (r0 > 1 || r1 < -1) return false;
        lo = index(r0);
        hi = index(r1);
        return true;
      };
      CellRange c;
      if (range(ua, c.u_lo, c.u_hi) && range(va, c.v_lo, c.v_hi)) r = c;
    }
  };

  const std::size_t cells = kFaces.size() * static_cast<std::size_t>(side) * static_cast<std::size_t>(side);
  std::vector<std::int32_t> leaves;
  std::vector<std::array<CellRange, 6>> ranges;
  std::size_t entries = 0;
  for (std::size_t i = 0; i < bvh.nodes.size(); ++i) {
    if (bvh.nodes[i].count <= 0) continue;
    leaves.push_back(static_cast<std::int32_t>(i));
    ranges_of(bvh.nodes[i], ranges.emplace_back());
    for (const CellRange& r : ranges.back()) entries += r.count();
    if (entries > max_entries) {
      side_ = 0;
      half_side_ = 0;
      return;
    }
  }
  std::vector<std::uint32_t> count(cells, 0);
  auto for_each_cell = [&](const std::array<CellRange, 6>& rs, auto&& f) {
    for (std::size_t face = 0; face < rs.size(); ++face) {
      const CellRange& r = rs[face];
      for (int v = r.v_lo; v <= r.v_hi; ++v)
        for (int u = r.u_lo; u <= r.u_hi; ++u)
          f((face * static_cast<std::size_t>(side) + static_cast<std::size_t>(v)) * static_cast<std::size_t>(side) +
            static_cast<std::size_t>(u));
    }
  };
  for (const auto& rs : ranges) for_each_cell(rs, [&](std::size_t c) { ++count[c]; });
  // A cell of too many leaves lists the root alone.
  first_.assign(cells + 1, 0);
  for (std::size_t c = 0; c < cells; ++c) first_[c + 1] = first_[c] + (count[c] > max_leaves ? 1u : count[c]);
  nodes_.resize(first_[cells]);
  std::vector<std::uint32_t> next(first_.begin(), first_.end() - 1);
  for (std::size_t c = 0; c < cells; ++c)
    if (count[c] > max_leaves) nodes_[next[c]++] = 0;
  for (std::size_t i = 0; i < leaves.size(); ++i)
    for_each_cell(ranges[i], [&](std::size_t c) {
      if (count[c] <= max_leaves) nodes_[next[c]++] = leaves[i];
    });
}

}  // namespace phong
