// Building the light buffer's cells (see light_buffer.h for why walking a cell's subtrees gives
// the tree walk's answer).
//
// The bounds the padding rests on, with ε the double's epsilon, S the scene's size and M the
// largest magnitude of the coordinates (the root box's and the light's). A shadow ray from
// within the reach R = 100·S of the anchor has t below √3·R (below R toward a point light,
// whose rays are looked up only up to that length), so where its line meets a leaf's
// box within the slab test's widening (4ε·t) it lies within ~ε·(11·R + 4·M) of the box, the
// rounding of its origin's coordinates included. Around a point light, a box farther than
// `near` = 2·10⁻⁴·S + 10⁻⁶·M from it then holds the ray's direction to within ~10⁻⁹ (at least
// ten times less than the 10⁻⁸ that would need): the face ranges are padded by 10⁻⁷. Along a
// directional light the projections are off by ~ε·(10³·S + 4·M) at most (the plane's axes are
// across the direction to a few ε): they are padded by 10⁻⁹·(S + M).
#include "renderer/light_buffer.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace phong {

namespace {

constexpr double kReach = 100;      // rays from within kReach·S of the anchor use the cells
constexpr double kPadFace = 1e-7;   // around a point light, on each face coordinate
constexpr double kPadPlane = 1e-9;  // along a directional light, times S + M

// M: the largest magnitude of the root box's and `point`'s coordinates.
double magnitude(const Bvh& bvh, const Vec3& point) {
  const Aabb root = bvh.nodes[0].bounds();
  return std::max({max_abs_component(root.lo), max_abs_component(root.hi), max_abs_component(point)});
}

// A face of the cube: directions whose largest component (by magnitude) is on `axis`, with
// that component's sign `negative`; positions on it are u = d[axis + 1] / |d[axis]| and
// v = d[axis + 2] / |d[axis]| (axes mod 3), in [−1, 1].
struct Face {
  int axis;
  bool negative;
};
constexpr std::array<Face, 6> kFaces{{{0, false}, {0, true}, {1, false}, {1, true}, {2, false}, {2, true}}};

}  // namespace

// Both ends included; none where lo > hi.
struct LightBuffer::CellRange {
  int u_lo = 0, u_hi = -1, v_lo = 0, v_hi = -1;
  bool empty() const { return u_lo > u_hi || v_lo > v_hi; }
  std::size_t count() const {
    return empty() ? 0 : static_cast<std::size_t>(u_hi - u_lo + 1) * static_cast<std::size_t>(v_hi - v_lo + 1);
  }
};

LightBuffer LightBuffer::around_point(const Bvh& bvh, const Vec3& centre, const Sizes& sizes) {
  LightBuffer b;
  const int side = sizes.side;
  if (bvh.empty() || side <= 0) return b;
  b.side_ = side;
  b.origin_[0] = b.origin_[1] = -1;
  b.per_unit_[0] = b.per_unit_[1] = 0.5 * side;
  b.anchor_ = centre;
  b.reach_ = kReach * sizes.scene;
  // A direction of face F has |d[axis]| ≥ |d| / √3, so the points of a box that are farther
  // than `near` from the light and lie in F's directions have their face coordinate above
  // near / 2: only those count.
  const double near = 2e-4 * sizes.scene + 1e-6 * magnitude(bvh, centre);
  auto ranges_of = [&](const Aabb& box, CellRange* out) {
    const bool near_light = centre.x >= box.lo.x - near && centre.x <= box.hi.x + near &&
                            centre.y >= box.lo.y - near && centre.y <= box.hi.y + near &&
                            centre.z >= box.lo.z - near && centre.z <= box.hi.z + near;
    for (std::size_t f = 0; f < kFaces.size(); ++f) {
      CellRange& r = out[f];
      r = CellRange{};
      if (near_light) {
        r = {0, side - 1, 0, side - 1};
        continue;
      }
      const int a = kFaces[f].axis;
      double x0 = kFaces[f].negative ? centre[a] - box.hi[a] : box.lo[a] - centre[a];
      const double x1 = kFaces[f].negative ? centre[a] - box.lo[a] : box.hi[a] - centre[a];
      if (!(x1 >= near / 2)) continue;  // none of the box's points is in this face's directions
      x0 = std::max(x0, near / 2);
      // Over x in [x0, x1] and y in [y0, y1], y / x is least at y0 / x0 or y0 / x1, greatest at
      // y1 / x0 or y1 / x1.
      auto range = [&](int axis, int which, int& lo, int& hi) {
        const double y0 = box.lo[axis] - centre[axis], y1 = box.hi[axis] - centre[axis];
        const double r0 = std::min(y0 / x0, y0 / x1) - kPadFace, r1 = std::max(y1 / x0, y1 / x1) + kPadFace;
        if (r0 > 1 || r1 < -1) return false;
        lo = b.index(r0, which);
        hi = b.index(r1, which);
        return true;
      };
      CellRange c;
      if (range((a + 1) % 3, 0, c.u_lo, c.u_hi) && range((a + 2) % 3, 1, c.v_lo, c.v_hi)) r = c;
    }
  };
  if (!b.build(bvh, static_cast<int>(kFaces.size()), ranges_of, sizes)) return LightBuffer();
  return b;
}

LightBuffer LightBuffer::along_direction(const Bvh& bvh, const Vec3& to_light, const Sizes& sizes) {
  LightBuffer b;
  const int side = sizes.side;
  if (bvh.empty() || side <= 0) return b;
  b.parallel_ = true;
  b.side_ = side;
  // Two unit vectors across the direction: from the axis it is least along.
  const Vec3 a = glm::abs(to_light);
  const Vec3 axis = a.x <= a.y && a.x <= a.z ? Vec3(1, 0, 0) : (a.y <= a.z ? Vec3(0, 1, 0) : Vec3(0, 0, 1));
  b.u_axis_ = glm::normalize(glm::cross(to_light, axis));
  b.v_axis_ = glm::normalize(glm::cross(to_light, b.u_axis_));
  const double pad = kPadPlane * (sizes.scene + magnitude(bvh, Vec3(0)));
  // A box's projection: the least and greatest of its corners' (a box projects into the hull of
  // its corners), padded.
  auto projection = [&](const Aabb& box, double lo[2], double hi[2]) {
    for (int k = 0; k < 2; ++k) {
      lo[k] = std::numeric_limits<double>::infinity();
      hi[k] = -lo[k];
    }
    for (int c = 0; c < 8; ++c) {
      const Vec3 corner(c & 1 ? box.hi.x : box.lo.x, c & 2 ? box.hi.y : box.lo.y, c & 4 ? box.hi.z : box.lo.z);
      const double x[2] = {glm::dot(corner, b.u_axis_), glm::dot(corner, b.v_axis_)};
      for (int k = 0; k < 2; ++k) {
        lo[k] = std::min(lo[k], x[k] - pad);
        hi[k] = std::max(hi[k], x[k] + pad);
      }
    }
  };
  const Aabb root = bvh.nodes[0].bounds();
  double lo[2], hi[2];
  projection(root, lo, hi);
  for (int k = 0; k < 2; ++k) {
    b.origin_[k] = lo[k];
    b.per_unit_[k] = side / (hi[k] - lo[k]);
  }
  b.anchor_ = 0.5 * (root.lo + root.hi);
  b.reach_ = kReach * sizes.scene;
  auto ranges_of = [&](const Aabb& box, CellRange* out) {
    projection(box, lo, hi);
    *out = {b.index(lo[0], 0), b.index(hi[0], 0), b.index(lo[1], 1), b.index(hi[1], 1)};
  };
  if (!b.build(bvh, 1, ranges_of, sizes)) return LightBuffer();
  return b;
}

// The subtrees the cells list, found top-down from the root: a node whose box covers more than
// sizes.subtree_cells cells is replaced by its children, else it is listed in every cell it covers
// (a leaf always is). Every leaf is then under a listed node on each of its cells: the node's
// box holds the leaf's, so its cells do too.
bool LightBuffer::build(const Bvh& bvh, int faces, const std::function<void(const Aabb&, CellRange*)>& ranges_of,
                        const Sizes& sizes) {
  std::vector<std::int32_t> subtrees, stack{0};
  std::vector<CellRange> ranges, node_ranges(static_cast<std::size_t>(faces));
  std::size_t entries = 0;
  while (!stack.empty()) {
    const std::int32_t n = stack.back();
    stack.pop_back();
    const BvhNode& node = bvh.nodes[static_cast<std::size_t>(n)];
    ranges_of(node.bounds(), node_ranges.data());
    std::size_t covered = 0;
    for (const CellRange& r : node_ranges) covered += r.count();
    if (node.count < 0 && covered > sizes.subtree_cells) {
      stack.push_back(node.offset);  // the right child, walked after the left one
      stack.push_back(n + 1);
      continue;
    }
    subtrees.push_back(n);
    ranges.insert(ranges.end(), node_ranges.begin(), node_ranges.end());
    entries += covered;
    if (entries > sizes.max_entries) return false;
  }
  fill(subtrees, ranges, faces, sizes.max_subtrees);
  return true;
}

void LightBuffer::fill(const std::vector<std::int32_t>& subtrees, const std::vector<CellRange>& ranges, int faces,
                       std::size_t max_subtrees) {
  const std::size_t cells = static_cast<std::size_t>(faces) * static_cast<std::size_t>(side_) *
                            static_cast<std::size_t>(side_);
  auto for_each_cell = [&](std::size_t subtree, auto&& f) {
    for (int face = 0; face < faces; ++face) {
      const CellRange& r = ranges[subtree * static_cast<std::size_t>(faces) + static_cast<std::size_t>(face)];
      for (int v = r.v_lo; v <= r.v_hi; ++v)
        for (int u = r.u_lo; u <= r.u_hi; ++u) f(cell(face, u, v));
    }
  };
  std::vector<std::uint32_t> count(cells, 0);
  for (std::size_t l = 0; l < subtrees.size(); ++l) for_each_cell(l, [&](std::size_t c) { ++count[c]; });
  // A cell of too many subtrees lists the root alone.
  first_.assign(cells + 1, 0);
  for (std::size_t c = 0; c < cells; ++c) first_[c + 1] = first_[c] + (count[c] > max_subtrees ? 1u : count[c]);
  nodes_.resize(first_[cells]);
  std::vector<std::uint32_t> next(first_.begin(), first_.end() - 1);
  for (std::size_t c = 0; c < cells; ++c)
    if (count[c] > max_subtrees) nodes_[next[c]++] = kRoot;
  for (std::size_t l = 0; l < subtrees.size(); ++l)
    for_each_cell(l, [&](std::size_t c) {
      if (count[c] <= max_subtrees) nodes_[next[c]++] = subtrees[l];
    });
}

}  // namespace phong
