// The BVH returns exactly the brute-force closest hit and any-hit answer, on seeded random
// scenes and rays; and the optimised builder makes, node for node and bit for bit, the tree of
// the straightforward binned-SAH builder it replaced (kept below as the reference).
#include <algorithm>
#include <array>
#include <cstring>
#include <limits>
#include <numeric>
#include <random>

#include <gtest/gtest.h>

#include "renderer/trace.h"
#include "scene_builder.h"

namespace phong {
namespace {

Hit brute_force(const RenderPlan& plan, const Ray& ray, double t_min) {
  Hit best;
  for (std::size_t i = 0; i < plan.spheres.size(); ++i) {
    Hit h = best;
    if (intersect(plan.spheres[i], ray, t_min, h)) { best = h; best.kind = PrimKind::sphere; best.prim = static_cast<int>(i); }
  }
  for (std::size_t i = 0; i < plan.boxes.size(); ++i) {
    Hit h = best;
    if (intersect(plan.boxes[i], ray, t_min, h)) { best = h; best.kind = PrimKind::box; best.prim = static_cast<int>(i); }
  }
  for (std::size_t i = 0; i < plan.triangles.size(); ++i) {
    Hit h = best;
    if (intersect(geometry_of(plan, plan.triangles[i]), ray, t_min, h)) { best = h; best.kind = PrimKind::triangle; best.prim = static_cast<int>(i); }
  }
  return best;
}

Scene random_scene(std::mt19937_64& rng, int count) {
  std::uniform_real_distribution<double> pos(-10, 10), size(0.05, 1.5);
  Scene s;
  const int m = test::add_material(s, Color(1), 0.1, 0.6, 0, 1);
  for (int i = 0; i < count; ++i) {
    const Vec3 c(pos(rng), pos(rng), pos(rng));
    switch (i % 3) {
      case 0: test::add_sphere(s, c, size(rng), m); break;
      case 1: test::add_box(s, c, c + Vec3(size(rng), size(rng), size(rng)), m); break;
      default: {
        Triangle& t = test::add_object(s, s.triangles, ObjectKind::triangle, m);
        t.vertices[0] = c;
        t.vertices[1] = c + Vec3(size(rng), 0, size(rng));
        t.vertices[2] = c + Vec3(0, size(rng), size(rng));
      }
    }
  }
  return s;
}

TEST(Bvh, ClosestHitEqualsBruteForceOnRandomScenes) {
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int scene_index = 0; scene_index < 6; ++scene_index) {
    const Scene s = random_scene(rng, 20 + 150 * scene_index);
    const RenderPlan plan = compile(s, s.output);
    for (int r = 0; r < 3000; ++r) {
      const Ray ray{Vec3(u(rng), u(rng), u(rng)) * 15.0, glm::normalize(Vec3(u(rng), u(rng), u(rng)))};
      const Hit a = closest_hit(plan, ray, 1e-9), b = brute_force(plan, ray, 1e-9);
      ASSERT_EQ(a.found(), b.found()) << "scene " << scene_index << " ray " << r;
      if (!a.found()) continue;
      ASSERT_EQ(a.t, b.t) << "scene " << scene_index << " ray " << r;
      ASSERT_EQ(static_cast<int>(a.kind), static_cast<int>(b.kind));
      ASSERT_EQ(a.prim, b.prim);
      // Any-hit agrees: something lies before the closest hit + 1, nothing before 0.99·t.
      ASSERT_TRUE(occluded(plan, ray, 1e-9, a.t + 1, {}));
      ASSERT_FALSE(occluded(plan, ray, 1e-9, a.t * 0.99, {}));
    }
  }
}

TEST(Bvh, LeafOrderGeometryIsTheTrianglesOwn) {
  // compile() lists bvh_prims in leaf order (items[k] == k) and copies each triangle's p0,
  // e1, e2 to triangle_geometry[k]: the copy must be the triangle's, bit for bit.
  std::mt19937_64 rng(777);
  const Scene s = random_scene(rng, 600);
  const RenderPlan plan = compile(s, s.output);
  ASSERT_EQ(plan.bvh.items.size(), plan.bvh_prims.size());
  ASSERT_EQ(plan.triangle_geometry.size(), plan.bvh_prims.size());
  for (std::size_t k = 0; k < plan.bvh.items.size(); ++k) {
    ASSERT_EQ(plan.bvh.items[k], static_cast<std::int32_t>(k));
    const PrimRef& ref = plan.bvh_prims[k];
    if (ref.kind != PrimKind::triangle) continue;
    const TriangleGeom t = geometry_of(plan, plan.triangles[static_cast<std::size_t>(ref.index)]);
    EXPECT_EQ(plan.triangle_geometry[k].p0, t.p0);
    EXPECT_EQ(plan.triangle_geometry[k].e1, t.e1);
    EXPECT_EQ(plan.triangle_geometry[k].e2, t.e2);
  }
}

// The straightforward builder bvh.cpp must match: per node, bin every item (through an index
// array) into 16 bins along the widest centroid axis, sweep them for the cheapest SAH split,
// std::partition the indices, recurse; all centroids in one bin: nth_element at the middle.
struct ReferenceBuilder {
  std::span<const Aabb> bounds;
  std::vector<Vec3> centroids;
  std::vector<std::int32_t> items;
  std::vector<BvhNode> nodes;

  int bin_of(std::int32_t item, int axis, const Aabb& cb, double k) const {
    const int b = static_cast<int>((centroids[static_cast<std::size_t>(item)][axis] - cb.lo[axis]) * k);
    return std::clamp(b, 0, 15);
  }

  void measure(std::int32_t begin, std::int32_t end, Aabb& nb, Aabb& cb) const {
    for (std::int32_t i = begin; i < end; ++i) {
      nb.grow(bounds[static_cast<std::size_t>(items[static_cast<std::size_t>(i)])]);
      cb.grow(centroids[static_cast<std::size_t>(items[static_cast<std::size_t>(i)])]);
    }
  }

  std::int32_t build(std::int32_t begin, std::int32_t end, int depth, const Aabb& nb, const Aabb& cb) {
    const auto index = static_cast<std::int32_t>(nodes.size());
    nodes.emplace_back().bounds = nb;
    const std::int32_t count = end - begin;
    int axis = 0;
    const Vec3 extent = cb.hi - cb.lo;
    if (extent.y > extent[axis]) axis = 1;
    if (extent.z > extent[axis]) axis = 2;
    auto leaf = [&] {
      nodes[static_cast<std::size_t>(index)].offset = begin;
      nodes[static_cast<std::size_t>(index)].count = count;
      return index;
    };
    if (count <= 1 || extent[axis] <= 0 || depth >= 60) return leaf();
    const double k = 16 / extent[axis];
    std::array<Aabb, 16> bin_bounds{}, bin_centroids{};
    std::array<std::int32_t, 16> bin_count{};
    for (std::int32_t i = begin; i < end; ++i) {
      const std::int32_t item = items[static_cast<std::size_t>(i)];
      const auto b = static_cast<std::size_t>(bin_of(item, axis, cb, k));
      bin_bounds[b].grow(bounds[static_cast<std::size_t>(item)]);
      bin_centroids[b].grow(centroids[static_cast<std::size_t>(item)]);
      ++bin_count[b];
    }
    std::array<double, 15> cost{};
    std::array<Aabb, 15> lb{}, lc{}, rb{}, rc{};
    Aabb left, left_c, right, right_c;
    std::int32_t left_count = 0, right_count = 0;
    for (std::size_t s = 0; s < 15; ++s) {
      left.grow(bin_bounds[s]);
      left_c.grow(bin_centroids[s]);
      lb[s] = left;
      lc[s] = left_c;
      left_count += bin_count[s];
      cost[s] = left_count > 0 ? left.half_area() * left_count : 0;
    }
    for (std::size_t s = 15; s > 0; --s) {
      right.grow(bin_bounds[s]);
      right_c.grow(bin_centroids[s]);
      rb[s - 1] = right;
      rc[s - 1] = right_c;
      right_count += bin_count[s];
      cost[s - 1] += right_count > 0 ? right.half_area() * right_count : 0;
    }
    std::size_t best = 0;
    for (std::size_t s = 1; s < 15; ++s)
      if (cost[s] < cost[best]) best = s;
    if (count <= 4 && count <= 1.0 + cost[best] / nb.half_area()) return leaf();
    const auto first = items.begin() + begin, last = items.begin() + end;
    auto mid = std::partition(first, last, [&](std::int32_t item) {
      return bin_of(item, axis, cb, k) <= static_cast<int>(best);
    });
    std::int32_t right_child;
    if (mid == first || mid == last) {
      mid = first + count / 2;
      std::nth_element(first, mid, last, [&](std::int32_t a, std::int32_t b) {
        return centroids[static_cast<std::size_t>(a)][axis] < centroids[static_cast<std::size_t>(b)][axis];
      });
      const std::int32_t half = begin + count / 2;
      Aabb b0, c0, b1, c1;
      measure(begin, half, b0, c0);
      measure(half, end, b1, c1);
      build(begin, half, depth + 1, b0, c0);
      right_child = build(half, end, depth + 1, b1, c1);
    } else {
      const auto split = static_cast<std::int32_t>(mid - items.begin());
      build(begin, split, depth + 1, lb[best], lc[best]);
      right_child = build(split, end, depth + 1, rb[best], rc[best]);
    }
    nodes[static_cast<std::size_t>(index)].offset = right_child;
    nodes[static_cast<std::size_t>(index)].axis = axis;
    return index;
  }
};

ReferenceBuilder reference_bvh(std::span<const Aabb> bounds) {
  ReferenceBuilder r{bounds, {}, {}, {}};
  for (const Aabb& b : bounds) r.centroids.push_back(b.centroid());
  r.items.resize(bounds.size());
  std::iota(r.items.begin(), r.items.end(), 0);
  Aabb nb, cb;
  r.measure(0, static_cast<std::int32_t>(bounds.size()), nb, cb);
  if (!bounds.empty()) r.build(0, static_cast<std::int32_t>(bounds.size()), 0, nb, cb);
  return r;
}

// Boxes in the shapes that take the builder's special paths: spread, clustered at many
// scales, on a lattice (many equal centroids), with signed zeros (where the order of a union
// decides a bound's sign), and centroids so close that kBins / extent overflows (every
// centroid in one bin, split by count).
std::vector<Aabb> random_boxes(std::mt19937_64& rng, int count, int shape) {
  std::uniform_real_distribution<double> pos(-10, 10), size(0, 1.5), unit(0, 1);
  std::vector<Aabb> boxes;
  for (int i = 0; i < count; ++i) {
    Vec3 c(pos(rng), pos(rng), pos(rng));
    Vec3 s(size(rng), size(rng), size(rng));
    switch (shape) {
      case 0: break;
      case 1: c *= std::pow(10.0, 6 * unit(rng) - 3); break;
      case 2: c = glm::floor(c); break;
      case 3:  // points on the planes x = ±0 and z = ±0
        c = Vec3(i % 2 ? 0.0 : -0.0, pos(rng), i % 3 ? 0.0 : -0.0);
        s = Vec3(0);
        break;
      default:
        if (i % 2) {
          c = Vec3(1e-310 * pos(rng), 0, 0);
          s = Vec3(0);
        }
    }
    Aabb b;
    b.grow(c - s * 0.5);
    b.grow(c + s * 0.7);
    boxes.push_back(b);
  }
  return boxes;
}

TEST(Bvh, BuildsTheReferenceTreeNodeForNode) {
  std::mt19937_64 rng(2024);
  for (int shape = 0; shape < 5; ++shape) {
    for (const int count : {1, 2, 3, 5, 16, 17, 100, 1000, 20000}) {
      const std::vector<Aabb> boxes = random_boxes(rng, count, shape);
      const ReferenceBuilder expected = reference_bvh(boxes);
      const Bvh bvh = build_bvh(boxes);
      ASSERT_EQ(bvh.nodes.size(), expected.nodes.size()) << "shape " << shape << ", " << count << " boxes";
      for (std::size_t i = 0; i < bvh.nodes.size(); ++i) {
        const BvhNode &a = bvh.nodes[i], &b = expected.nodes[i];
        // Bit for bit, so a bound's sign of zero counts too.
        ASSERT_EQ(std::memcmp(&a.bounds, &b.bounds, sizeof(Aabb)), 0) << "shape " << shape << ", node " << i;
        ASSERT_EQ(a.offset, b.offset) << "shape " << shape << ", node " << i;
        ASSERT_EQ(a.count, b.count) << "shape " << shape << ", node " << i;
        if (a.count == 0) {
          ASSERT_EQ(a.axis, b.axis) << "shape " << shape << ", node " << i;
        }
      }
      ASSERT_TRUE(std::equal(bvh.items.begin(), bvh.items.end(), expected.items.begin(), expected.items.end()));
    }
  }
}

TEST(Bvh, BoundsCallbackBuildsTheSpanTree) {
  std::mt19937_64 rng(99);
  const std::vector<Aabb> boxes = random_boxes(rng, 3000, 0);
  const Bvh a = build_bvh(boxes);
  const Bvh b = build_bvh(boxes.size(), [&](std::size_t i) { return boxes[i]; });
  ASSERT_EQ(a.nodes.size(), b.nodes.size());
  for (std::size_t i = 0; i < a.nodes.size(); ++i) {
    ASSERT_EQ(std::memcmp(&a.nodes[i].bounds, &b.nodes[i].bounds, sizeof(Aabb)), 0);
    ASSERT_EQ(a.nodes[i].offset, b.nodes[i].offset);
    ASSERT_EQ(a.nodes[i].count, b.nodes[i].count);
  }
  ASSERT_TRUE(std::equal(a.items.begin(), a.items.end(), b.items.begin(), b.items.end()));
}

}  // namespace
}  // namespace phong
