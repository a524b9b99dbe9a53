// The BVH returns exactly the brute-force closest hit and any-hit answer, on seeded random
// scenes and rays; both build_bvh overloads make trees with the structure traversal relies on
// and find the brute-force nearest box; and the optimised builder makes, node for node and bit
// for bit, the tree of the straightforward binned-SAH builder it replaced (kept below).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <numeric>
#include <optional>
#include <random>
#include <string>

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include "renderer/shading.h"
#include "renderer/simd.h"
#include "renderer/trace.h"
#include "renderer/worker_pool.h"
#include "scene_builder.h"

namespace phong {
namespace {

// Every primitive of every kind tested in turn, kinds in list order (no BVH).
Hit brute_force(const RenderPlan& plan, const Ray& ray, double t_min) {
  Hit best;
  Kinds::for_each([&]<class P>(std::type_identity<P>) {
    const std::vector<P>& prims = plan.of<P>();
    for (std::size_t i = 0; i < prims.size(); ++i) {
      Hit h = best;
      bool found;
      if constexpr (std::is_same_v<P, TrianglePrim>) found = intersect(geometry_of(plan, prims[i]), ray, t_min, h);
      else found = intersect(prims[i], ray, t_min, h);
      if (found) {
        best = h;
        best.kind = kind_of<P>;
        best.prim = static_cast<int>(i);
      }
    }
  });
  return best;
}

// A random unit vector.
Vec3 random_direction(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0, 1);
  return glm::normalize(Vec3(n(rng), n(rng), n(rng)));
}

Scene random_scene(std::mt19937_64& rng, int count) {
  std::uniform_real_distribution<double> pos(-10, 10), size(0.05, 1.5), angle(0, 6.28);
  Scene s;
  const int m = test::add_material(s, Color(1), 0.1, 0.6, 0, 1);
  for (int i = 0; i < count; ++i) {
    const Vec3 c(pos(rng), pos(rng), pos(rng));
    switch (i % 6) {
      case 0: test::add_sphere(s, c, size(rng), m); break;
      case 1: test::add_box(s, c, c + Vec3(size(rng), size(rng), size(rng)), m); break;
      case 2: test::add_triangle(s, c, c + Vec3(size(rng), 0, size(rng)), c + Vec3(0, size(rng), size(rng)), m); break;
      case 3: test::add_object(s, Cylinder{c, c + size(rng) * random_direction(rng), size(rng), i % 4 == 0}, m); break;
      case 4: test::add_object(s, Cone{c, size(rng), c + size(rng) * random_direction(rng), i % 5 == 0 ? 0 : size(rng), i % 4 == 0}, m); break;
      default: {
        const double r = size(rng);
        test::add_object(s, Disc{c, random_direction(rng), r, i % 4 == 0 ? 0.5 * r : 0}, m);
      }
    }
    // Every fourth round object also under a rotation and a non-uniform scale about its place.
    if (i % 6 >= 3 && i % 8 < 2)
      test::last_object(s).transform = glm::translate(Mat4(1.0), c) *
                                       glm::rotate(Mat4(1.0), angle(rng), random_direction(rng)) *
                                       glm::scale(Mat4(1.0), Vec3(0.5 + size(rng), 0.5 + size(rng), 0.5 + size(rng))) *
                                       glm::translate(Mat4(1.0), -c);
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

TEST(Bvh, EveryBoundedKindsArrayIsInLeafOrder) {
  // compile() puts each bounded kind's array in the order the BVH's leaves list its primitives
  // and lists bvh_prims in that order (slot k is item k): item k of kind P is the next element of
  // P's array, and it must be the primitive the tree was built on, so its box lies in its
  // leaf's. A primitive moved to another item's place leaves its leaf's box (the random scene's
  // objects are spread far wider than any leaf).
  std::mt19937_64 rng(777);
  const Scene s = random_scene(rng, 600);
  const RenderPlan plan = compile(s, s.output);
  EXPECT_TRUE(plan.bvh.items.empty()) << "the plan's slots are its items";
  std::size_t bounded = 0;
  Kinds::for_each([&]<class P>(std::type_identity<P>) {
    if constexpr (P::kBounded) bounded += plan.of<P>().size();
  });
  ASSERT_EQ(plan.bvh_prims.size(), bounded);
  ASSERT_FALSE(plan.bvh_kind.has_value()) << "several kinds";
  std::array<int, Kinds::size> next{};
  for (std::size_t k = 0; k < plan.bvh_prims.size(); ++k) {
    const PrimRef& ref = plan.bvh_prims[k];
    ASSERT_EQ(ref.index, next[index_of(ref.kind)]++) << "item " << k;
  }
  std::vector<int> kinds_seen, primitives_of(s.objects.size(), 0);
  int checked = 0;
  for (const BvhNode& n : plan.bvh.nodes) {
    if (n.count <= 0) continue;
    const Aabb leaf = n.bounds();
    for (std::int32_t i = n.offset; i < n.offset + n.count; ++i) {
      const PrimRef& ref = plan.bvh_prims[static_cast<std::size_t>(i)];
      visit_kind(ref.kind, [&]<class P>(std::type_identity<P>) {
        if constexpr (P::kBounded) {
          const Aabb b = bounds_item(plan.store<P>(), ref.index);
          EXPECT_TRUE(b.lo.x >= leaf.lo.x && b.lo.y >= leaf.lo.y && b.lo.z >= leaf.lo.z && b.hi.x <= leaf.hi.x &&
                      b.hi.y <= leaf.hi.y && b.hi.z <= leaf.hi.z)
              << "item " << i << " lies outside its leaf";
          ++primitives_of[static_cast<std::size_t>(info_item(plan.store<P>(), ref.index).object)];
        }
      });
      kinds_seen.push_back(static_cast<int>(ref.kind));
      ++checked;
    }
  }
  EXPECT_EQ(checked, static_cast<int>(plan.bvh_prims.size()));
  std::sort(kinds_seen.begin(), kinds_seen.end());
  kinds_seen.erase(std::unique(kinds_seen.begin(), kinds_seen.end()), kinds_seen.end());
  EXPECT_GE(kinds_seen.size(), 5u) << "the random scene must mix kinds for this to test anything";
  // Every object keeps its primitives: one each, a mesh its non-degenerate triangles.
  for (std::size_t i = 0; i < s.objects.size(); ++i) {
    if (!std::holds_alternative<Mesh>(s.objects[i].shape) && !std::holds_alternative<Plane>(s.objects[i].shape)) {
      EXPECT_EQ(primitives_of[i], 1) << "object " << i;
    }
  }
}

// The straightforward builder bvh.cpp must match: each item's box rounded outwards to floats
// (as a node's box is stored); per node, bin every item (through an index array) into 16 bins
// along the widest centroid axis, sweep them for the cheapest SAH split, std::partition the
// indices, recurse; all centroids in one bin: nth_element at the middle.
struct ReferenceBuilder {
  std::vector<Aabb> bounds;  // the items' boxes, rounded outwards
  std::vector<Vec3> centroids;
  std::vector<std::int32_t> items;
  std::vector<BvhNode> nodes;
  Aabb root;        // of the rounded boxes: the tree's
  Aabb exact_root;  // of the items' own boxes, in item order: Bvh::bounds
  double traversal = 1;  // BvhCosts::traversal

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
    nodes.emplace_back().set_bounds(nb);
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
    if (count <= 4 && count <= traversal + cost[best] / nb.half_area()) return leaf();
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
    nodes[static_cast<std::size_t>(index)].count = -1 - axis;
    return index;
  }
};

// An item's box as the builder keeps it.
Aabb rounded_outwards(const Aabb& b) {
  BvhNode n;
  n.set_bounds(b);
  return n.bounds();
}

ReferenceBuilder reference_bvh(std::span<const Aabb> bounds, double traversal = 1) {
  ReferenceBuilder r;
  r.traversal = traversal;
  for (const Aabb& b : bounds) {
    r.bounds.push_back(rounded_outwards(b));
    r.centroids.push_back(r.bounds.back().center());
    r.exact_root.grow(b);
  }
  r.items.resize(bounds.size());
  std::iota(r.items.begin(), r.items.end(), 0);
  Aabb cb;
  r.measure(0, static_cast<std::int32_t>(bounds.size()), r.root, cb);
  if (!bounds.empty()) r.build(0, static_cast<std::int32_t>(bounds.size()), 0, r.root, cb);
  return r;
}

// Boxes in the shapes that take the builder's special paths: spread, clustered at many
// scales, on a lattice (many equal centroids), with signed zeros (where the order of a union
// decides a bound's sign), and denormal centroids, which the builder's rounding of each box
// outwards to floats moves onto a few points (equal centroids, split by count or kept as one
// leaf).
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

// A node's float box is the smallest that holds the double box: each bound is on the outer side
// of (or at) the exact one, and one float step inwards would cut into it; signed zeros,
// ±inf (an empty box) and doubles beyond the float range included.
TEST(Bvh, NodeBoxIsTheTightestFloatBoxAround) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(-1, 1), exponent(-50, 50);
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::vector<double> values = {0.0, -0.0, 1.0, 0.1, -0.1, 1e-45, 1e-300, -1e-300, 3.5e38, -3.5e38, 1e300, -1e300};
  for (int i = 0; i < 2000; ++i) values.push_back(unit(rng) * std::pow(2.0, exponent(rng)));
  for (const double v : values) {
    Aabb exact;
    exact.grow(Vec3(v));
    BvhNode node;
    node.set_bounds(exact);
    const Aabb b = node.bounds();
    ASSERT_TRUE(b.lo.x <= v && b.hi.x >= v) << v;
    EXPECT_GT(std::nextafter(node.lo.x, std::numeric_limits<float>::infinity()), v) << v;
    EXPECT_LT(std::nextafter(node.hi.x, -std::numeric_limits<float>::infinity()), v) << v;
    if (v == 0) {
      EXPECT_EQ(std::signbit(node.lo.x), std::signbit(v)) << v;
      EXPECT_EQ(std::signbit(node.hi.x), std::signbit(v)) << v;
    }
  }
  BvhNode empty;
  empty.set_bounds(Aabb{});
  EXPECT_TRUE(empty.bounds().lo == Vec3(kInf) && empty.bounds().hi == Vec3(-kInf));
}

// Also on two and three threads (above kParallelBuildItems the root's subtrees are built at
// once), with both traversal costs the render plan uses, and at a size whose records span many
// huge pages (which the builder hands back as subtrees finish): the same tree.
TEST(Bvh, BuildsTheReferenceTreeNodeForNode) {
  std::mt19937_64 rng(2024);
  WorkerPool two(2), three(3);
  std::vector<std::pair<int, int>> cases;  // shape, count
  for (int shape = 0; shape < 5; ++shape)
    for (const int count : {1, 2, 3, 5, 16, 17, 100, 1000, 20000, 40000}) cases.emplace_back(shape, count);
  cases.emplace_back(0, 400000);
  cases.emplace_back(2, 400000);
  int fewer_nodes = 0;  // cases where cost 2 made a smaller tree than cost 1, as it should
  for (const auto& [shape, count] : cases) {
    const std::vector<Aabb> boxes = random_boxes(rng, count, shape);
    std::size_t nodes_at_cost_1 = 0;
    for (const double traversal : {1.0, 2.0}) {
      SCOPED_TRACE("traversal cost " + std::to_string(traversal));
      const ReferenceBuilder expected = reference_bvh(boxes, traversal);
      if (traversal == 1) nodes_at_cost_1 = expected.nodes.size();
      else fewer_nodes += expected.nodes.size() < nodes_at_cost_1;
      for (WorkerPool* pool : {static_cast<WorkerPool*>(nullptr), &two, &three}) {
      SCOPED_TRACE(pool == nullptr ? "one thread" : std::to_string(pool->threads()) + " threads");
      const Bvh bvh = pool == nullptr ? build_bvh(boxes, {.traversal = traversal})
                                      : build_bvh(boxes.size(), [&](std::size_t i) { return boxes[i]; }, pool,
                                                  {.traversal = traversal});
      ASSERT_EQ(bvh.nodes.size(), expected.nodes.size()) << "shape " << shape << ", " << count << " boxes";
      // Bit for bit, so a bound's sign of zero counts too.
      ASSERT_EQ(std::memcmp(&bvh.bounds, &expected.exact_root, sizeof(Aabb)), 0) << "shape " << shape;
      for (std::size_t i = 0; i < bvh.nodes.size(); ++i) {
        const BvhNode &a = bvh.nodes[i], &b = expected.nodes[i];
        ASSERT_EQ(std::memcmp(&a.lo, &b.lo, sizeof a.lo), 0) << "shape " << shape << ", node " << i;
        ASSERT_EQ(std::memcmp(&a.hi, &b.hi, sizeof a.hi), 0) << "shape " << shape << ", node " << i;
        ASSERT_EQ(a.offset, b.offset) << "shape " << shape << ", node " << i;
        ASSERT_EQ(a.count, b.count) << "shape " << shape << ", node " << i << " (an inner node's: its axis)";
      }
      ASSERT_TRUE(std::equal(bvh.items.begin(), bvh.items.end(), expected.items.begin(), expected.items.end()));
      }
    }
  }
  EXPECT_GT(fewer_nodes, 20) << "the traversal cost must change the trees for this to test it";
}

// Both overloads are checked below against properties that do not come from the builder: a
// tree of boxes that hold what they must, and the brute-force nearest box on random rays.
enum class Overload { span, callback };

Bvh build_with(Overload overload, const std::vector<Aabb>& boxes) {
  if (overload == Overload::span) return build_bvh(boxes);
  return build_bvh(boxes.size(), [&](std::size_t i) { return boxes[i]; });
}

const char* name_of(Overload overload) { return overload == Overload::span ? "span" : "callback"; }

bool contains(const Aabb& outer, const Aabb& inner) {
  for (int a = 0; a < 3; ++a)
    if (!(outer.lo[a] <= inner.lo[a] && inner.hi[a] <= outer.hi[a])) return false;
  return true;
}

// The structure traverse() relies on (bvh.h): nodes in depth-first order (a left child right
// after its parent, the right child after the whole left subtree), every item in exactly one
// leaf, every item's box inside its leaf's box and every child's box inside its parent's, each
// box the tight union of what it holds (rounded outwards to floats), leaves of 1…4 items
// (kMaxLeafItems in bvh.cpp) unless every centroid in the leaf is the same point, of the boxes
// as the builder keeps them (rounded outwards to floats; nothing left to split) or the leaf is at the builder's depth limit kMaxBvhDepth (which keeps traverse()'s
// stack from overflowing; flat boxes, whose SAH costs are all 0, reach it), and no node deeper
// than that.
void expect_valid_tree(const Bvh& bvh, const std::vector<Aabb>& boxes, const std::string& what) {
  const std::size_t n = boxes.size();
  if (n == 0) {
    EXPECT_TRUE(bvh.empty()) << what;
    EXPECT_TRUE(bvh.items.empty()) << what;
    return;
  }
  ASSERT_FALSE(bvh.empty()) << what;
  ASSERT_EQ(bvh.items.size(), n) << what;
  ASSERT_LE(bvh.nodes.size(), 2 * n - 1) << what << ": a binary tree of at most n leaves";
  std::vector<int> in_leaves(n, 0);  // per item: how many leaves list it
  std::vector<int> slot_used(n, 0);  // per position in bvh.items: how many leaves cover it
  struct Frame {
    std::int32_t node;
    int depth;
  };
  std::vector<Frame> stack{{0, 0}};
  std::int32_t next_in_order = 0;  // depth-first pre-order: nodes are visited as 0, 1, 2, …
  while (!stack.empty()) {
    const Frame f = stack.back();
    stack.pop_back();
    ASSERT_EQ(f.node, next_in_order++) << what << ": nodes are not in depth-first order";
    ASSERT_LE(f.depth, kMaxBvhDepth) << what << ": deeper than the builder's limit";
    const BvhNode& node = bvh.nodes[static_cast<std::size_t>(f.node)];
    if (node.count > 0) {
      ASSERT_GE(node.offset, 0) << what;
      ASSERT_LE(static_cast<std::size_t>(node.offset) + static_cast<std::size_t>(node.count), n) << what;
      Aabb items_box, centroids;
      for (std::int32_t k = node.offset; k < node.offset + node.count; ++k) {
        ++slot_used[static_cast<std::size_t>(k)];
        const std::int32_t item = bvh.items[static_cast<std::size_t>(k)];
        ASSERT_GE(item, 0) << what;
        ASSERT_LT(static_cast<std::size_t>(item), n) << what;
        ++in_leaves[static_cast<std::size_t>(item)];
        const Aabb& b = boxes[static_cast<std::size_t>(item)];
        EXPECT_TRUE(contains(node.bounds(), b)) << what << ": item " << item << " sticks out of leaf " << f.node;
        items_box.grow(b);
        centroids.grow(rounded_outwards(b).center());
      }
      BvhNode tight;
      tight.set_bounds(items_box);
      EXPECT_TRUE(tight.lo == node.lo && tight.hi == node.hi)
          << what << ": leaf " << f.node << "'s box is not the union of its items' boxes, rounded outwards";
      if (node.count > 4 && f.depth < kMaxBvhDepth) {
        EXPECT_TRUE(centroids.lo == centroids.hi)
            << what << ": leaf " << f.node << " holds " << node.count << " items with distinct centroids";
      }
    } else {
      const std::int32_t left = f.node + 1, right = node.offset;
      ASSERT_GT(right, left) << what << ": inner node " << f.node;
      ASSERT_LT(static_cast<std::size_t>(right), bvh.nodes.size()) << what << ": inner node " << f.node;
      ASSERT_TRUE(node.axis() >= 0 && node.axis() <= 2) << what;
      const Aabb lb = bvh.nodes[static_cast<std::size_t>(left)].bounds();
      const Aabb rb = bvh.nodes[static_cast<std::size_t>(right)].bounds();
      EXPECT_TRUE(contains(node.bounds(), lb)) << what << ": left child of " << f.node << " sticks out";
      EXPECT_TRUE(contains(node.bounds(), rb)) << what << ": right child of " << f.node << " sticks out";
      // Rounding outwards is monotone, so it commutes with the union.
      Aabb children = lb;
      children.grow(rb);
      EXPECT_TRUE(children.lo == node.bounds().lo && children.hi == node.bounds().hi)
          << what << ": node " << f.node << "'s box is not the union of its children's";
      stack.push_back({right, f.depth + 1});  // popped after the whole left subtree
      stack.push_back({left, f.depth + 1});
    }
  }
  EXPECT_EQ(static_cast<std::size_t>(next_in_order), bvh.nodes.size()) << what << ": unreachable nodes";
  for (std::size_t i = 0; i < n; ++i) {
    ASSERT_EQ(in_leaves[i], 1) << what << ": item " << i << " is in " << in_leaves[i] << " leaves";
    ASSERT_EQ(slot_used[i], 1) << what << ": items[" << i << "] is in " << slot_used[i] << " leaves";
  }
}

// Boxes that share centroids exactly (copies of a few boxes, and boxes centred on one point):
// the one case where a leaf may hold more than 4 items.
std::vector<Aabb> boxes_with_shared_centroids(std::mt19937_64& rng, int count) {
  std::vector<Aabb> boxes = random_boxes(rng, 5, 0);
  std::uniform_real_distribution<double> size(0.1, 2);
  for (int i = 5; i < count; ++i) {
    if (i % 2) {
      boxes.push_back(boxes[static_cast<std::size_t>(i) % 5]);
    } else {
      Aabb b;
      const Vec3 h(size(rng), size(rng), size(rng));
      b.grow(Vec3(1, 2, 3) - h);
      b.grow(Vec3(1, 2, 3) + h);
      boxes.push_back(b);
    }
  }
  return boxes;
}

TEST(Bvh, EveryItemIsInOneLeafAndEveryBoxHoldsItsSubtree) {
  std::mt19937_64 rng(4242);
  for (const Overload overload : {Overload::span, Overload::callback}) {
    for (int shape = 0; shape < 6; ++shape) {
      for (const int count : {0, 1, 2, 3, 4, 5, 9, 17, 100, 1000, 5000}) {
        const std::vector<Aabb> boxes =
            shape < 5 ? random_boxes(rng, count, shape) : boxes_with_shared_centroids(rng, std::max(count, 5));
        const std::string what = std::string(name_of(overload)) + ", shape " + std::to_string(shape) + ", " +
                                 std::to_string(boxes.size()) + " boxes";
        expect_valid_tree(build_with(overload, boxes), boxes, what);
        if (HasFatalFailure()) return;
      }
    }
  }
}

// RayBoxTest::hits with x and y as a pair of lanes answers as the slab test written out one
// axis at a time (below, as it was before the pair), on rays and boxes chosen to hit every
// edge case: zero and −0 direction components (±inf inverses, NaN from 0·inf on a slab
// plane), origins on slab planes, flat and infinite boxes, empty and infinite t ranges.
bool scalar_slab_test(const Ray& ray, const BvhNode& n, double t_min, double t_max) {
  const Aabb b = n.bounds();
  for (int a = 0; a < 3; ++a) {
    const double inv = 1.0 / ray.direction[a];
    const bool neg = std::signbit(ray.direction[a]);
    const double t0 = ((neg ? b.hi[a] : b.lo[a]) - ray.origin[a]) * inv;
    double t1 = ((neg ? b.lo[a] : b.hi[a]) - ray.origin[a]) * inv;
    t1 += std::abs(t1) * (4 * std::numeric_limits<double>::epsilon());
    t_min = t0 > t_min ? t0 : t_min;
    t_max = t1 < t_max ? t1 : t_max;
  }
  return t_min <= t_max;
}

// Adversarial slab-test cases, case k of a run: on even k, coordinates drawn from a few values,
// so that origins land on box faces and direction components are ±0; box sides infinite on
// some k.
struct SlabCases {
  std::mt19937_64 rng;
  std::uniform_real_distribution<double> u{-2, 2};
  static constexpr double kPicks[] = {-1.0, -0.0, 0.0, 0.5, 1.0};
  explicit SlabCases(std::uint64_t seed) : rng(seed) {}
  double coordinate(int k) { return k % 2 == 0 ? kPicks[rng() % 5] : u(rng); }
  Ray ray(int k) { return {{coordinate(k), coordinate(k), coordinate(k)}, {coordinate(k), coordinate(k), coordinate(k)}}; }
  BvhNode node(int k) {
    const double inf = std::numeric_limits<double>::infinity();
    Aabb box;
    for (int a = 0; a < 3; ++a) {
      double lo = coordinate(k), hi = coordinate(k);
      if (lo > hi) std::swap(lo, hi);
      box.lo[a] = k % 7 == 0 ? -inf : lo;
      box.hi[a] = k % 11 == 0 ? inf : hi;
    }
    BvhNode n;
    n.set_bounds(box);
    return n;
  }
  double t_min(int k) { return k % 3 == 0 ? 0.0 : u(rng); }
  // infinite on every `every`-th k
  double t_max(int k, double t_min, int every) {
    return k % every == 0 ? std::numeric_limits<double>::infinity() : t_min + std::abs(u(rng));
  }
};

TEST(Bvh, PairedSlabTestAnswersAsTheScalarOne) {
  SlabCases cases(2718);
  int hits = 0, misses = 0;
  for (int k = 0; k < 200000; ++k) {
    const Ray ray = cases.ray(k);
    const BvhNode n = cases.node(k);
    const double t_min = cases.t_min(k), t_max = cases.t_max(k, t_min, 5);
    const bool expected = scalar_slab_test(ray, n, t_min, t_max);
    ASSERT_EQ(RayBoxTest(ray).hits(n, t_min, t_max), expected)
        << "ray (" << ray.origin.x << ", " << ray.origin.y << ", " << ray.origin.z << ") + t (" << ray.direction.x
        << ", " << ray.direction.y << ", " << ray.direction.z << "), t in [" << t_min << ", " << t_max << "]";
    (expected ? hits : misses)++;
  }
  EXPECT_GT(hits, 20000);
  EXPECT_GT(misses, 20000);
}

// RayPairBoxTest (two rays whose directions' signs agree, a ray a lane) answers for each lane
// what that ray's own RayBoxTest answers with its own t_max: on rays from a few exact values
// (origins on faces, zero components of either sign), infinite box sides and t ranges.
TEST(Bvh, PairSlabTestAnswersAsEachRaysOwn) {
  SlabCases cases(31415);
  int disagreements = 0, pairs = 0;
  for (int k = 0; k < 200000; ++k) {
    const Ray a = cases.ray(k);
    Ray b = cases.ray(k);
    // b's direction given a's sign bits (so that the pair test applies).
    for (int axis = 0; axis < 3; ++axis) b.direction[axis] = std::copysign(b.direction[axis], a.direction[axis]);
    const RayBoxTest ta(a), tb(b);
    ASSERT_TRUE(RayPairBoxTest::same_signs(ta, tb));
    const BvhNode n = cases.node(k);
    const double t_min = cases.t_min(k);
    const double t_max_a = cases.t_max(k, t_min, 5), t_max_b = cases.t_max(k, t_min, 13);
    const RayBoxTest::PairMask m = RayPairBoxTest(ta, tb).hits(n, t_min, RayBoxTest::Pair{t_max_a, t_max_b});
    const bool hit_a = ta.hits(n, t_min, t_max_a), hit_b = tb.hits(n, t_min, t_max_b);
    ASSERT_EQ(m[0] != 0, hit_a) << "lane 0, k " << k;
    ASSERT_EQ(m[1] != 0, hit_b) << "lane 1, k " << k;
    ASSERT_TRUE((m[0] == 0 || m[0] == -1) && (m[1] == 0 || m[1] == -1));  // whole-lane masks
    disagreements += hit_a != hit_b;
    ++pairs;
  }
  EXPECT_GT(disagreements, pairs / 10);  // the lanes are really tested apart
}

// RayLanesBoxTest's bits for every group of a packet's rays, made in AVX2 code (as the packet
// walks make them: renderer/trace.cpp); no lanes cross the call.
[[gnu::noinline, gnu::target("avx2")]] unsigned lane_slab_bits_avx2(const RayBoxTest* const* tests, int count,
                                                                    const BvhNode& n, double t_min,
                                                                    const double* t_max) {
  const RayLanesBoxTest lanes(tests, count);
  unsigned bits = 0;
  for (int g = 0; g < RayLanesBoxTest::kGroups; ++g) bits |= lanes.hits(n, g, t_min, t_max) << (kLanes4 * g);
  return bits;
}

// RayLanesBoxTest (a packet's rays four at a time, a ray a lane) answers for each ray what its
// own RayBoxTest answers with its own t_max, and nothing for the slots past the packet's
// count (whose t_max are garbage here, and whose lanes repeat ray 0): on SlabCases' rays (zero
// and signed-zero components, origins on the slab planes, infinite boxes and t_max), packets
// of 1 to 16 rays given ray 0's sign bits.
TEST(Bvh, LaneSlabTestAnswersAsEachRaysOwn) {
  if (!cpu_has_avx2()) GTEST_SKIP() << "no AVX2 on this CPU: the packet walks test no boxes in lanes";
  SlabCases cases(16180);
  std::mt19937_64 rng(339);
  int disagreements = 0, hits = 0, tested = 0;
  for (int k = 0; k < 30000; ++k) {
    const int count = 1 + static_cast<int>(rng() % kMaxPacketRays);
    std::vector<RayBoxTest> tests;
    std::vector<const RayBoxTest*> of;
    double t_max[kMaxPacketRays];
    const BvhNode n = cases.node(k);
    const double t_min = cases.t_min(k);
    for (int r = 0; r < kMaxPacketRays; ++r) {
      Ray ray = cases.ray(k + r);
      if (r > 0)
        for (int axis = 0; axis < 3; ++axis)
          ray.direction[axis] = std::copysign(ray.direction[axis], tests[0].dir_neg[axis] ? -1.0 : 1.0);
      tests.emplace_back(ray);
      t_max[r] = r < count ? cases.t_max(k + r, t_min, 5) : (r % 2 ? std::numeric_limits<double>::infinity() : 1e300);
    }
    for (const RayBoxTest& t : tests) of.push_back(&t);
    ASSERT_TRUE(RayPacketBoxTest::same_signs(of.data(), kMaxPacketRays));
    const unsigned bits = lane_slab_bits_avx2(of.data(), count, n, t_min, t_max);
    ASSERT_EQ(bits >> count, 0u) << "a slot past the packet's " << count << " rays met the box, k " << k;
    for (int r = 0; r < count; ++r) {
      const bool own = tests[static_cast<std::size_t>(r)].hits(n, t_min, t_max[r]);
      ASSERT_EQ((bits >> r & 1u) != 0, own) << "ray " << r << " of " << count << ", k " << k;
      hits += own;
      disagreements += own != tests[0].hits(n, t_min, t_max[0]);
      ++tested;
    }
  }
  EXPECT_GT(hits, tested / 10);
  EXPECT_GT(tested - hits, tested / 10);
  EXPECT_GT(disagreements, tested / 10);  // the lanes are really tested apart
}

// A grid mesh of unit squares, two triangles each, in the plane y = 0 over [0, w] × [0, w],
// raised into hills by `height` (0: flat), so rays aimed at grid lines and corners meet
// triangles at equal distances along shared edges and vertices: the ties the closest hit
// resolves by each ray's own visiting order.
void add_grid_mesh(Scene& s, int w, double height, int material) {
  std::vector<Vec3> positions;
  std::vector<glm::ivec3> indices;
  for (int z = 0; z <= w; ++z)
    for (int x = 0; x <= w; ++x) positions.emplace_back(x, height * std::sin(x * 0.7) * std::cos(z * 0.9), z);
  for (int z = 0; z < w; ++z)
    for (int x = 0; x < w; ++x) {
      const int v = z * (w + 1) + x;
      indices.emplace_back(v, v + 1, v + w + 2);
      indices.emplace_back(v, v + w + 2, v + w + 1);
    }
  test::add_mesh(s, std::move(positions), {}, std::move(indices), material);
}

// A hit found with other rays is bit for bit the one found alone.
void expect_same_hit(const Hit& together, const Hit& alone, const std::string& what) {
  ASSERT_EQ(together.found(), alone.found()) << what;
  ASSERT_EQ(std::memcmp(&together.t, &alone.t, sizeof(double)), 0) << what;
  ASSERT_EQ(static_cast<int>(together.kind), static_cast<int>(alone.kind)) << what;
  ASSERT_EQ(together.prim, alone.prim) << what;
  ASSERT_EQ(std::memcmp(&together.u, &alone.u, sizeof(double)), 0) << what;
  ASSERT_EQ(std::memcmp(&together.v, &alone.v, sizeof(double)), 0) << what;
  ASSERT_EQ(together.face, alone.face) << what;
}

// Scene `index` (0 … 5) of the ray-group tests, over a plane: random objects of every kind (index
// % 3 ≠ 1), the 24 × 24 grid mesh (index % 3 ≠ 0: alone its items are all triangles, the
// one-kind walk), flat, or in hills for index > 3.
Scene objects_and_grid(std::mt19937_64& rng, int index) {
  Scene s;
  if (index % 3 != 1) s = random_scene(rng, 30 + 200 * index);
  if (index % 3 != 0) add_grid_mesh(s, 24, index > 3 ? 1.5 : 0.0, test::add_material(s, Color(1), 0.1, 0.6, 0, 1));
  test::add_plane(s, {0, -12, 0}, {0, 1, 0}, 0);
  return s;
}

// A field of `count` spheres over the grid's square (every BVH item a sphere: the one-kind
// walk), of radii 0.2–2, so that they overlap and nest, over a plane.
Scene field_of_spheres(std::mt19937_64& rng, int count) {
  std::uniform_real_distribution<double> unit(0, 1);
  Scene s;
  const int m = test::add_material(s, Color(1), 0.1, 0.6, 0, 1);
  for (int k = 0; k < count; ++k)
    test::add_sphere(s, {24 * unit(rng), 16 * unit(rng) - 8, 24 * unit(rng)}, 0.2 + 1.8 * unit(rng), m);
  test::add_plane(s, {0, -12, 0}, {0, 1, 0}, m);
  return s;
}

// The packet tests' scenes: objects_and_grid's six, then two fields of spheres.
constexpr int kPacketScenes = 8;
Scene packet_scene(std::mt19937_64& rng, int index) {
  return index < 6 ? objects_and_grid(rng, index) : field_of_spheres(rng, index == 6 ? 60 : 400);
}

// closest_hits (two rays, one walk where their signs agree) gives each ray bit for bit the hit
// closest_hit gives it alone: random scenes of every kind, a grid mesh (its items all triangles:
// the one-kind walk) and both together; neighbouring rays as a camera makes them (one origin,
// directions a pixel apart, some through the grid's lines and corners), random pairs, and pairs
// whose signs differ.
TEST(Bvh, ClosestHitsOfTwoRaysAreEachRaysOwn) {
  std::mt19937_64 rng(4242);
  std::uniform_real_distribution<double> u(-1, 1), unit(0, 1);
  int paired = 0, edge_ties = 0;
  for (int scene_index = 0; scene_index < 6; ++scene_index) {
    Scene s = objects_and_grid(rng, scene_index);
    const RenderPlan plan = compile(s, s.output);
    ASSERT_EQ(plan.bvh_kind.has_value(), scene_index % 3 == 1);
    for (int r = 0; r < 4000; ++r) {
      Ray a, b;
      if (r % 2 == 0) {  // a camera's neighbouring rays, half of them aimed at the grid's lattice
        a.origin = b.origin = Vec3(12 + 20 * u(rng), 8 + 6 * unit(rng), 12 + 20 * u(rng));
        const Vec3 target = r % 4 == 0 ? Vec3(std::floor(24 * unit(rng)), 0, std::floor(24 * unit(rng)))
                                       : Vec3(12 + 15 * u(rng), 15 * u(rng), 12 + 15 * u(rng));
        a.direction = glm::normalize(target - a.origin);
        b.direction = glm::normalize(target + Vec3(r % 8 == 0 ? 0.0 : 0.01, 0, 0.01 * u(rng)) - b.origin);
      } else {
        a = {Vec3(u(rng), u(rng), u(rng)) * 15.0, glm::normalize(Vec3(u(rng), u(rng), u(rng)))};
        b = {Vec3(u(rng), u(rng), u(rng)) * 15.0, glm::normalize(Vec3(u(rng), u(rng), u(rng)))};
      }
      const RayBoxTest ta(a), tb(b);
      paired += RayPairBoxTest::same_signs(ta, tb);
      Hit pa, pb;
      closest_hits(plan, a, ta, b, tb, 1e-9, pa, pb);
      const Hit sa = closest_hit(plan, a, ta, 1e-9), sb = closest_hit(plan, b, tb, 1e-9);
      const std::string what = "scene " + std::to_string(scene_index) + " pair " + std::to_string(r);
      expect_same_hit(pa, sa, what + " ray a");
      expect_same_hit(pb, sb, what + " ray b");
      // A lattice ray that hits the mesh at one of its triangles' edges (u, v or 1 − u − v zero).
      if (r % 4 == 0 && sa.found() && plan.of<TrianglePrim>().size() > 0 && sa.kind == kind_of<TrianglePrim> &&
          (sa.u == 0 || sa.v == 0 || sa.u + sa.v == 1))
        ++edge_ties;
    }
  }
  EXPECT_GT(paired, 8000);     // most pairs take the paired walk
  EXPECT_GT(edge_ties, 100);   // and rays meet the mesh's shared edges
}

// RayPacketBoxTest bounds every ray's own slab test: wherever some ray's RayBoxTest passes a node
// with its own t_max, the packet's test passes it with the largest t_max. Packets of 2 … 16
// rays whose directions share their sign bits, from SlabCases' exact values (origins on faces,
// zero components of either sign, infinite box sides), some aimed at a corner of the box (the
// slabs' ends then meet at one t, which rounding may split): some with one origin, as a
// camera's, some of rays an ulp or so apart (where the bounds are tightest, so that their
// rounding counts). Where no ray passes, the packet's test must still fail often (it culls).
TEST(Bvh, PacketSlabTestPassesWhereAnyRaysOwnDoes) {
  SlabCases cases(8080);
  std::mt19937_64 rng(77);
  int some_pass = 0, none_pass = 0, culled = 0;
  for (int k = 0; k < 200000; ++k) {
    const int count = 2 + k % 15;
    BvhNode n = cases.node(k);
    std::vector<Ray> rays{cases.ray(k)};
    if (k % 5 == 2) {  // aimed at a corner of the box, flat on one axis half the time
      if (k % 10 == 2) n.hi[k % 3] = n.lo[k % 3];
      Vec3 corner;
      for (int a = 0; a < 3; ++a) corner[a] = (rng() % 2 ? n.hi : n.lo)[a];
      if (std::isfinite(corner.x) && std::isfinite(corner.y) && std::isfinite(corner.z))
        rays[0].direction = corner - rays[0].origin;
    }
    for (int r = 1; r < count; ++r) {
      Ray b = cases.ray(k);
      if (k % 4 == 1) {  // a neighbour: each coordinate a few ulps from the first ray's
        b = rays[0];
        for (int a = 0; a < 3; ++a) {
          for (int step = static_cast<int>(rng() % 4); step > 0; --step) {
            b.origin[a] = std::nextafter(b.origin[a], rng() % 2 ? 1e300 : -1e300);
            b.direction[a] = std::nextafter(b.direction[a], rng() % 2 ? 1e300 : -1e300);
          }
        }
      }
      if (k % 3 == 0) b.origin = rays[0].origin;
      for (int a = 0; a < 3; ++a) b.direction[a] = std::copysign(b.direction[a], rays[0].direction[a]);
      rays.push_back(b);
    }
    std::vector<RayBoxTest> tests;
    std::vector<double> t_max;
    const double t_min = cases.t_min(k);
    for (int r = 0; r < count; ++r) {
      tests.emplace_back(rays[static_cast<std::size_t>(r)]);
      t_max.push_back(cases.t_max(k, t_min, 5 + r));
    }
    std::vector<const RayBoxTest*> packet_of;
    for (const RayBoxTest& t : tests) packet_of.push_back(&t);
    ASSERT_TRUE(RayPacketBoxTest::same_signs(packet_of.data(), count));
    const bool packet =
        RayPacketBoxTest(packet_of.data(), count).may_hit(n, t_min, *std::max_element(t_max.begin(), t_max.end()));
    bool any = false;
    for (int r = 0; r < count; ++r) any |= tests[static_cast<std::size_t>(r)].hits(n, t_min, t_max[static_cast<std::size_t>(r)]);
    if (any) {
      ASSERT_TRUE(packet) << "k " << k << ": a ray passes the node, the packet's test does not";
      ++some_pass;
    } else {
      ++none_pass;
      culled += !packet;
    }
  }
  EXPECT_GT(some_pass, 40000);
  EXPECT_GT(culled, none_pass / 4);
}

// The plan of `s` for each way a packet's leaves test their items (CompileOptions): a ray at a
// time in the walk compiled for AVX2 and in the one for SSE2, and by default (in lanes, where
// the CPU has AVX2).
// The lights' cells are the same in each, as they do not depend on these switches.
std::vector<RenderPlan> plans_of_each_leaf_path(const Scene& s) {
  std::vector<RenderPlan> plans;
  plans.push_back(compile(s, s.output, {.triangle_lanes = false}));
  plans.push_back(compile(s, s.output, {.avx2 = false}));
  plans.push_back(compile(s, s.output));
  return plans;
}

// closest_hits_of_packet (up to kPacketRays rays, one walk where their signs agree) gives each
// ray bit for bit the hit closest_hit gives it alone, on each leaf path: the scenes of the pair
// test and two fields of spheres (packet_scene); a camera's
// row of rays (one origin, directions a step apart), half of them each aimed at a lattice point
// of the grid mesh (shared edges and vertices, the ties the closest hit resolves by each ray's
// own visiting order), some shuffled; and rays of random origins given the first one's sign
// bits.
TEST(Bvh, ClosestHitsOfAPacketAreEachRaysOwn) {
  std::mt19937_64 rng(5151);
  std::uniform_real_distribution<double> u(-1, 1), unit(0, 1);
  int packets = 0, edge_ties = 0, sphere_hits = 0;
  for (int scene_index = 0; scene_index < kPacketScenes; ++scene_index) {
    Scene s = packet_scene(rng, scene_index);
    const RenderPlan plan = compile(s, s.output);
    const std::vector<RenderPlan> leaf_plans = plans_of_each_leaf_path(s);
    for (int p = 0; p < 600; ++p) {
      const int count = 2 + p % (kPacketRays - 1);
      std::vector<Ray> rays(static_cast<std::size_t>(count));
      const Vec3 origin(12 + 20 * u(rng), 8 + 6 * unit(rng), 12 + 20 * u(rng));
      const bool lattice = p % 2 == 0;
      const Vec3 start = lattice ? Vec3(std::floor(12 * unit(rng)), 0, std::floor(24 * unit(rng)))
                                 : Vec3(12 + 15 * u(rng), 15 * u(rng), 12 + 15 * u(rng));
      const Vec3 step = lattice ? Vec3(1, 0, 0) : Vec3(0.02 + 0.2 * unit(rng), 0, 0.01 * u(rng));
      for (int r = 0; r < count; ++r) {
        Ray& ray = rays[static_cast<std::size_t>(r)];
        if (p % 3 == 2) {  // random origins, the first ray's signs
          ray = {Vec3(u(rng), u(rng), u(rng)) * 15.0, glm::normalize(Vec3(u(rng), u(rng), u(rng)))};
          if (r > 0)
            for (int a = 0; a < 3; ++a) ray.direction[a] = std::copysign(ray.direction[a], rays[0].direction[a]);
        } else {
          ray = {origin, glm::normalize(start + static_cast<double>(r) * step - origin)};
        }
      }
      // A row's rays out of order: those that meet a box are then not consecutive.
      if (p % 3 == 1) std::shuffle(rays.begin(), rays.end(), rng);
      std::vector<RayBoxTest> tests;
      for (const Ray& ray : rays) tests.emplace_back(ray);
      std::vector<const Ray*> ray_of;
      std::vector<const RayBoxTest*> test_of;
      for (int r = 0; r < count; ++r) {
        ray_of.push_back(&rays[static_cast<std::size_t>(r)]);
        test_of.push_back(&tests[static_cast<std::size_t>(r)]);
      }
      if (!RayPacketBoxTest::same_signs(test_of.data(), count)) continue;
      ++packets;
      for (std::size_t path = 0; path < leaf_plans.size(); ++path) {
        std::vector<Hit> hits(static_cast<std::size_t>(count));
        std::vector<Hit*> hit_of;
        for (Hit& h : hits) hit_of.push_back(&h);
        closest_hits_of_packet(leaf_plans[path], count, ray_of.data(), test_of.data(), 1e-9, hit_of.data());
        for (int r = 0; r < count; ++r) {
          const Hit alone = closest_hit(plan, rays[static_cast<std::size_t>(r)], 1e-9);
          expect_same_hit(hits[static_cast<std::size_t>(r)], alone,
                          "scene " + std::to_string(scene_index) + " leaf path " + std::to_string(path) + " packet " +
                              std::to_string(p) + " ray " + std::to_string(r));
          if (path == 0 && lattice && alone.found() && alone.kind == kind_of<TrianglePrim> &&
              (alone.u == 0 || alone.v == 0 || alone.u + alone.v == 1))
            ++edge_ties;
          if (path == 0 && scene_index >= 6 && alone.found() && alone.kind == kind_of<SpherePrim>) ++sphere_hits;
        }
      }
    }
  }
  EXPECT_GT(packets, 3300);      // most packets take the packet walk
  EXPECT_GT(edge_ties, 1000);    // and rays meet the mesh's shared edges
  EXPECT_GT(sphere_hits, 1500);  // and the fields' spheres
}

// occluded_rays (a light's shadow rays in order, kPacketRays at a time in one walk where their
// signs agree, a ray whose light-buffer cell is empty answered there) answers for each ray what
// occluded() answers for it alone, with the light's cells and without, on each leaf path:
// random scenes of every kind, the grid mesh alone (its items all triangles), both, and fields
// of spheres (packet_scene), over a plane; a point light
// above and one among the objects, and a directional light; the shadow rays the shading makes
// (shadow_ray) from the surfaces a camera's rows of rays meet, in batches of every length,
// including rays that leave the mesh's triangles at its shared edges.
TEST(Bvh, OccludedRaysAnswerAsEachRaysOwn) {
  std::mt19937_64 rng(6161);
  std::uniform_real_distribution<double> u(-1, 1), unit(0, 1);
  int shadowed = 0, lit = 0, batches = 0;
  for (int scene_index = 0; scene_index < kPacketScenes; ++scene_index) {
    Scene s = packet_scene(rng, scene_index);
    test::add_point_light(s, {12 + 5 * u(rng), 30, 12 + 5 * u(rng)});
    test::add_point_light(s, {3 * u(rng), 3 * u(rng), 3 * u(rng)});
    test::add_directional_light(s, {u(rng), -1, u(rng)});
    const RenderPlan plan = compile(s, s.output);
    ASSERT_EQ(plan.shadow_packets, scene_index < 6 && scene_index % 3 == 1)
        << "shadow packets where every item is a triangle";
    ASSERT_EQ(plan.bvh_kind.has_value(), scene_index % 3 == 1 || scene_index >= 6);
    const std::vector<RenderPlan> leaf_plans = plans_of_each_leaf_path(s);
    for (const LightPlan& light : plan.lights) {
      for (int row = 0; row < 100; ++row) {
        // A camera's row of rays, a step apart, and the shadow rays from what they meet.
        const Vec3 origin(12 + 20 * u(rng), 8 + 6 * unit(rng), 12 + 20 * u(rng));
        const Vec3 start = row % 2 == 0 ? Vec3(std::floor(12 * unit(rng)), 0, std::floor(24 * unit(rng)))
                                        : Vec3(12 + 15 * u(rng), 15 * u(rng), 12 + 15 * u(rng));
        const Vec3 step = row % 2 == 0 ? Vec3(0.5, 0, 0) : Vec3(0.02 + 0.2 * unit(rng), 0, 0.01 * u(rng));
        std::vector<ShadowRay> rays;
        const int length = 1 + static_cast<int>(rng() % 40);
        for (int r = 0; r < length; ++r) {
          const Ray camera{origin, glm::normalize(start + static_cast<double>(r) * step - origin)};
          const Hit hit = closest_hit(plan, camera, plan.epsilon);
          if (!hit.found()) continue;
          ShadowRay shadow;
          if (shadow_ray(plan, light, hit, surface_at(plan, camera, hit), shadow)) rays.push_back(shadow);
        }
        const LightBuffer* cells = light.cells.empty() ? nullptr : &light.cells;
        ++batches;
        for (std::size_t path = 0; path < leaf_plans.size(); ++path) {
          std::vector<std::uint8_t> answers(rays.size(), 7);
          occluded_rays(leaf_plans[path], rays, plan.epsilon, cells, answers.data());
          for (std::size_t k = 0; k < rays.size(); ++k) {
            const ShadowRay& r = rays[k];
            const bool alone = occluded(plan, r.ray, plan.epsilon, r.t_max, r.origin, nullptr, cells);
            ASSERT_EQ(alone, occluded(plan, r.ray, plan.epsilon, r.t_max, r.origin));
            ASSERT_EQ(answers[k], alone ? 1 : 0)
                << "scene " << scene_index << " leaf path " << path << " row " << row << " ray " << k;
            if (path == 0) (alone ? shadowed : lit)++;
          }
        }
      }
    }
  }
  EXPECT_GT(shadowed, 3000);
  EXPECT_GT(lit, 3000);
}

// Where the ray enters the box, by the slab method written out on its own (not RayBoxTest):
// the largest entry and smallest exit over the three slabs, clipped to [t_min, t_max].
std::optional<double> entry_distance(const Aabb& b, const Ray& ray, double t_min, double t_max) {
  for (int a = 0; a < 3; ++a) {
    const double t0 = (b.lo[a] - ray.origin[a]) / ray.direction[a];
    const double t1 = (b.hi[a] - ray.origin[a]) / ray.direction[a];
    t_min = std::max(t_min, std::min(t0, t1));
    t_max = std::min(t_max, std::max(t0, t1));
  }
  if (t_min > t_max) return std::nullopt;
  return t_min;
}

TEST(Bvh, TraversalFindsTheBruteForceNearestBoxOnRandomRays) {
  // Each item is its box: the nearest hit is the smallest entry distance over every box, found
  // by testing all of them; the BVH must find that distance, and its any-hit walk must agree
  // on whether anything is hit at all. Rays start inside the cloud and outside it.
  std::mt19937_64 rng(31337);
  std::uniform_real_distribution<double> u(-1, 1);
  int rays_hitting = 0, rays_missing = 0;
  for (const Overload overload : {Overload::span, Overload::callback}) {
    for (const int count : {1, 7, 64, 700, 4000}) {
      const std::vector<Aabb> boxes = random_boxes(rng, count, 0);
      const Bvh bvh = build_with(overload, boxes);
      for (int r = 0; r < 2000; ++r) {
        Vec3 d(u(rng), u(rng), u(rng));
        if (glm::length(d) < 1e-3) d = Vec3(0.3, -0.5, 0.8);
        const Ray ray{Vec3(u(rng), u(rng), u(rng)) * (r % 2 ? 8.0 : 25.0), glm::normalize(d)};
        const double t_max = r % 3 ? std::numeric_limits<double>::infinity() : 15.0;
        std::optional<double> expected;
        for (const Aabb& b : boxes) {
          const std::optional<double> t = entry_distance(b, ray, 0, t_max);
          if (t && (!expected || *t < *expected)) expected = t;
        }
        std::optional<double> found;
        auto hit_item = [&](std::int32_t slot, double& t_far) {
          const std::int32_t item = bvh.items[static_cast<std::size_t>(slot)];
          const std::optional<double> t = entry_distance(boxes[static_cast<std::size_t>(item)], ray, 0, t_far);
          if (!t) return false;
          t_far = *t;
          found = t;
          return true;
        };
        const bool closest = traverse<false>(bvh, ray, 0, t_max, hit_item);
        const std::string what =
            std::string(name_of(overload)) + ", " + std::to_string(count) + " boxes, ray " + std::to_string(r);
        ASSERT_EQ(closest, expected.has_value()) << what;
        ASSERT_EQ(found.has_value(), expected.has_value()) << what;
        if (expected) {
          ASSERT_EQ(*found, *expected) << what;
          ++rays_hitting;
        } else {
          ++rays_missing;
        }
        found.reset();
        ASSERT_EQ(traverse<true>(bvh, ray, 0, t_max, hit_item), expected.has_value()) << what << " (any hit)";
      }
    }
  }
  // Both outcomes must have been exercised for the comparison to mean anything.
  EXPECT_GT(rays_hitting, 2000);
  EXPECT_GT(rays_missing, 2000);
}

}  // namespace
}  // namespace phong
