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
  std::vector<Vec3> centroids;
  Bvh bvh;

  std::int32_t build(std::int32_t begin, std::int32_t end, int depth) {
    const auto index = static_cast<std::int32_t>(bvh.nodes.size());
    bvh.nodes.emplace_back();
    Aabb node_bounds, centroid_bounds;
    for (std::int32_t i = begin; i < end; ++i) {
      const auto item = static_cast<std::size_t>(bvh.items[static_cast<std::size_t>(i)]);
      node_bounds.grow(bounds[item]);
      centroid_bounds.grow(centroids[item]);
    }
    bvh.nodes[static_cast<std::size_t>(index)].bounds = node_bounds;
    const std::int32_t count = end - begin;

    int axis = 0;
    const Vec3 extent = centroid_bounds.hi - centroid_bounds.lo;
    if (extent.y > extent[axis]) axis = 1;
    if (extent.z > extent[axis]) axis = 2;
    // The stack in traverse() holds 64 entries; depth 60 is far beyond any sane SAH tree.
    if (count <= 1 || extent[axis] <= 0 || depth >= 60) return make_leaf(index, begin, count);

    // Bin the centroids along the widest axis and sweep for the cheapest split.
    std::array<Aabb, kBins> bin_bounds{};
    std::array<std::int32_t, kBins> bin_count{};
    const double k = kBins / extent[axis];
    auto bin_of = [&](std::size_t item) {
      const int b = static_cast<int>((centroids[item][axis] - centroid_bounds.lo[axis]) * k);
      return std::clamp(b, 0, kBins - 1);
    };
    for (std::int32_t i = begin; i < end; ++i) {
      const auto item = static_cast<std::size_t>(bvh.items[static_cast<std::size_t>(i)]);
      const int b = bin_of(item);
      bin_bounds[static_cast<std::size_t>(b)].grow(bounds[item]);
      ++bin_count[static_cast<std::size_t>(b)];
    }
    std::array<double, kBins - 1> cost{};
    Aabb left;
    std::int32_t left_count = 0;
    for (int s = 0; s < kBins - 1; ++s) {
      left.grow(bin_bounds[static_cast<std::size_t>(s)]);
      left_count += bin_count[static_cast<std::size_t>(s)];
      cost[static_cast<std::size_t>(s)] = left_count > 0 ? left.half_area() * left_count : 0;
    }
    Aabb right;
    std::int32_t right_count = 0;
    for (int s = kBins - 1; s > 0; --s) {
      right.grow(bin_bounds[static_cast<std::size_t>(s)]);
      right_count += bin_count[static_cast<std::size_t>(s)];
      cost[static_cast<std::size_t>(s - 1)] += right_count > 0 ? right.half_area() * right_count : 0;
    }
    int best = 0;
    for (int s = 1; s < kBins - 1; ++s)
      if (cost[static_cast<std::size_t>(s)] < cost[static_cast<std::size_t>(best)]) best = s;

    const double leaf_cost = count;
    const double split_cost =
        kTraversalCost + cost[static_cast<std::size_t>(best)] / node_bounds.half_area();
    if (count <= kMaxLeafItems && leaf_cost <= split_cost) return make_leaf(index, begin, count);

    auto first = bvh.items.begin() + begin, last = bvh.items.begin() + end;
    auto mid = std::partition(first, last, [&](std::int32_t item) {
      return bin_of(static_cast<std::size_t>(item)) <= best;
    });
    if (mid == first || mid == last) {  // all centroids in one bin: split by count
      mid = first + count / 2;
      std::nth_element(first, mid, last, [&](std::int32_t a, std::int32_t b) {
        return centroids[static_cast<std::size_t>(a)][axis] < centroids[static_cast<std::size_t>(b)][axis];
      });
    }
    const auto split = static_cast<std::int32_t>(mid - bvh.items.begin());
    build(begin, split, depth + 1);
    const std::int32_t right_child = build(split, end, depth + 1);
    BvhNode& node = bvh.nodes[static_cast<std::size_t>(index)];
    node.offset = right_child;
    node.count = 0;
    node.axis = axis;
    return index;
  }

  std::int32_t make_leaf(std::int32_t index, std::int32_t begin, std::int32_t count) {
    BvhNode& node = bvh.nodes[static_cast<std::size_t>(index)];
    node.offset = begin;
    node.count = count;
    return index;
  }
};

}  // namespace

Bvh build_bvh(std::span<const Aabb> item_bounds) {
  Builder b;
  if (item_bounds.empty()) return {};
  b.bounds = item_bounds;
  b.centroids.reserve(item_bounds.size());
  for (const Aabb& a : item_bounds) b.centroids.push_back(a.centroid());
  b.bvh.items.resize(item_bounds.size());
  std::iota(b.bvh.items.begin(), b.bvh.items.end(), 0);
  b.bvh.nodes.reserve(2 * item_bounds.size());
  b.build(0, static_cast<std::int32_t>(item_bounds.size()), 0);
  return std::move(b.bvh);
}

RayBoxTest::RayBoxTest(const Ray& ray) : origin(ray.origin) {
  for (int a = 0; a < 3; ++a) {
    inv_dir[a] = 1.0 / ray.direction[a];  // ±inf for a zero component
    dir_neg[a] = ray.direction[a] < 0;
  }
}

bool RayBoxTest::hits(const Aabb& b, double t_min, double t_max) const {
  for (int a = 0; a < 3; ++a) {
    const double lo = dir_neg[a] ? b.hi[a] : b.lo[a];
    const double hi = dir_neg[a] ? b.lo[a] : b.hi[a];
    double t0 = (lo - origin[a]) * inv_dir[a];
    double t1 = (hi - origin[a]) * inv_dir[a];
    // A zero direction component on a slab plane gives 0·inf = NaN: treat it as inside.
    if (t0 != t0) t0 = -std::numeric_limits<double>::infinity();
    if (t1 != t1) t1 = std::numeric_limits<double>::infinity();
    // Widen the far side by a few ULP so rounding cannot lose a grazing hit (pbrt-v4 §6.8).
    t1 += std::abs(t1) * (4 * std::numeric_limits<double>::epsilon());
    t_min = t0 > t_min ? t0 : t_min;
    t_max = t1 < t_max ? t1 : t_max;
    if (t_min > t_max) return false;
  }
  return true;
}

}  // namespace phong
