// Binned SAH BVH construction (Wald, "On fast Construction of SAH-based Bounding Volume
// Hierarchies", 2007) and the ray/box slab test used by the traversal in bvh.h.
#include "renderer/bvh.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>

namespace phong {

namespace {

constexpr int kBins = 16;
constexpr int kMaxLeafItems = 4;
constexpr double kTraversalCost = 1.0;  // relative to one primitive test

struct Builder {
  std::span<const Aabb> bounds;
  std::span<const Vec3> centroids;
  std::vector<std::int32_t>* items_ptr = nullptr;
  std::vector<BvhNode> nodes;

  // Bounds of items [begin, end) and of their centroids.
  void measure(std::int32_t begin, std::int32_t end, Aabb& node_bounds, Aabb& centroid_bounds) const {
    for (std::int32_t i = begin; i < end; ++i) {
      const auto item = static_cast<std::size_t>((*items_ptr)[static_cast<std::size_t>(i)]);
      node_bounds.grow(bounds[item]);
      centroid_bounds.grow(centroids[item]);
    }
  }

  // node_bounds and centroid_bounds are those of items [begin, end): the parent has them from
  // its bins (a union of min/max is exact in any order, so the tree is the one a recount gives).
  std::int32_t build(std::int32_t begin, std::int32_t end, int depth, const Aabb& node_bounds,
                     const Aabb& centroid_bounds) {
    const auto index = static_cast<std::int32_t>(nodes.size());
    nodes.emplace_back();
    nodes[static_cast<std::size_t>(index)].bounds = node_bounds;
    const std::int32_t count = end - begin;

    int axis = 0;
    const Vec3 extent = centroid_bounds.hi - centroid_bounds.lo;
    if (extent.y > extent[axis]) axis = 1;
    if (extent.z > extent[axis]) axis = 2;
    // The stack in traverse() holds 64 entries; depth 60 is far beyond any sane SAH tree.
    if (count <= 1 || extent[axis] <= 0 || depth >= 60) return make_leaf(index, begin, count);

    // Bin the centroids along the widest axis and sweep for the cheapest split.
    std::array<Aabb, kBins> bin_bounds{}, bin_centroids{};
    std::array<std::int32_t, kBins> bin_count{};
    const double k = kBins / extent[axis];
    auto bin_of = [&](std::size_t item) {
      const int b = static_cast<int>((centroids[item][axis] - centroid_bounds.lo[axis]) * k);
      return std::clamp(b, 0, kBins - 1);
    };
    for (std::int32_t i = begin; i < end; ++i) {
      const auto item = static_cast<std::size_t>((*items_ptr)[static_cast<std::size_t>(i)]);
      const auto b = static_cast<std::size_t>(bin_of(item));
      bin_bounds[b].grow(bounds[item]);
      bin_centroids[b].grow(centroids[item]);
      ++bin_count[b];
    }
    std::array<double, kBins - 1> cost{};
    std::array<Aabb, kBins - 1> left_bounds{}, left_centroids{}, right_bounds{}, right_centroids{};
    Aabb left, left_c;
    std::int32_t left_count = 0;
    for (int s = 0; s < kBins - 1; ++s) {
      const auto u = static_cast<std::size_t>(s);
      left.grow(bin_bounds[u]);
      left_c.grow(bin_centroids[u]);
      left_bounds[u] = left;
      left_centroids[u] = left_c;
      left_count += bin_count[u];
      cost[u] = left_count > 0 ? left.half_area() * left_count : 0;
    }
    Aabb right, right_c;
    std::int32_t right_count = 0;
    for (int s = kBins - 1; s > 0; --s) {
      const auto u = static_cast<std::size_t>(s);
      right.grow(bin_bounds[u]);
      right_c.grow(bin_centroids[u]);
      right_bounds[u - 1] = right;
      right_centroids[u - 1] = right_c;
      right_count += bin_count[u];
      cost[u - 1] += right_count > 0 ? right.half_area() * right_count : 0;
    }
    int best = 0;
    for (int s = 1; s < kBins - 1; ++s)
      if (cost[static_cast<std::size_t>(s)] < cost[static_cast<std::size_t>(best)]) best = s;

    const double leaf_cost = count;
    const double split_cost =
        kTraversalCost + cost[static_cast<std::size_t>(best)] / node_bounds.half_area();
    if (count <= kMaxLeafItems && leaf_cost <= split_cost) return make_leaf(index, begin, count);

    auto first = items_ptr->begin() + begin, last = items_ptr->begin() + end;
    auto mid = std::partition(first, last, [&](std::int32_t item) {
      return bin_of(static_cast<std::size_t>(item)) <= best;
    });
    const auto split = static_cast<std::int32_t>(mid - items_ptr->begin());
    std::int32_t right_child;
    if (mid == first || mid == last) {  // all centroids in one bin: split by count
      mid = first + count / 2;
      std::nth_element(first, mid, last, [&](std::int32_t a, std::int32_t b) {
        return centroids[static_cast<std::size_t>(a)][axis] < centroids[static_cast<std::size_t>(b)][axis];
      });
      const auto half = static_cast<std::int32_t>(mid - items_ptr->begin());
      Aabb lb, lc, rb, rc;
      measure(begin, half, lb, lc);
      measure(half, end, rb, rc);
      right_child = children(begin, half, end, depth, lb, lc, rb, rc);
    } else {
      const auto u = static_cast<std::size_t>(best);
      right_child = children(begin, split, end, depth, left_bounds[u], left_centroids[u], right_bounds[u],
                             right_centroids[u]);
    }
    BvhNode& node = nodes[static_cast<std::size_t>(index)];
    node.offset = right_child;
    node.count = 0;
    node.axis = axis;
    return index;
  }

  // Builds the two children of the node just emitted; returns the right child's index.
  // (Building the two root subtrees on two threads and splicing them was measured slower
  // on this shared 2-core VM: 3.1 s against 2.0 s for 1.3 M triangles, page faults serialise.)
  std::int32_t children(std::int32_t begin, std::int32_t mid, std::int32_t end, int depth, const Aabb& lb,
                        const Aabb& lc, const Aabb& rb, const Aabb& rc) {
    build(begin, mid, depth + 1, lb, lc);
    return build(mid, end, depth + 1, rb, rc);
  }

  std::int32_t make_leaf(std::int32_t index, std::int32_t begin, std::int32_t count) {
    BvhNode& node = nodes[static_cast<std::size_t>(index)];
    node.offset = begin;
    node.count = count;
    return index;
  }
};

}  // namespace

Bvh build_bvh(std::span<const Aabb> item_bounds) {
  if (item_bounds.empty()) return {};
  std::vector<Vec3> centroids;
  centroids.reserve(item_bounds.size());
  for (const Aabb& a : item_bounds) centroids.push_back(a.centroid());
  Bvh bvh;
  bvh.items.resize(item_bounds.size());
  std::iota(bvh.items.begin(), bvh.items.end(), 0);
  Builder b{item_bounds, centroids, &bvh.items, {}};
  b.nodes.reserve(2 * item_bounds.size());
  Aabb root, root_centroids;
  b.measure(0, static_cast<std::int32_t>(item_bounds.size()), root, root_centroids);
  b.build(0, static_cast<std::int32_t>(item_bounds.size()), 0, root, root_centroids);
  bvh.nodes = std::move(b.nodes);
  return bvh;
}

RayBoxTest::RayBoxTest(const Ray& ray) : origin(ray.origin) {
  for (int a = 0; a < 3; ++a) {
    inv_dir[a] = 1.0 / ray.direction[a];  // ±inf for a zero component
    // The sign bit, not `< 0`: for −0.0 the inverse is −inf, and the slab ends must swap with it.
    dir_neg[a] = std::signbit(ray.direction[a]);
  }
}

}  // namespace phong
