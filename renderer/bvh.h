// A bounding volume hierarchy over bounded primitives: binned SAH build, nodes in one flat
// array in depth-first order (left child follows its parent). It stores only bounds and an
// item permutation; callers intersect their own items through a callback, so one BVH serves
// every primitive kind. Unbounded planes are not in it (render_plan.h keeps them apart).
#pragma once

#include <bit>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <span>
#include <type_traits>
#include <vector>

#include "renderer/lanes.h"
#include "renderer/large_buffer.h"
#include "renderer/ray.h"
#include "scene/aabb.h"

namespace phong {

class WorkerPool;

// A node's box is stored in single precision, rounded outwards from the box the builder grows
// in double precision (half the memory: 32 B a node, ~50 MB less at 1.3 M triangles). It holds
// every point of that box, and the slab test only admits more for a bigger box, so the
// traversal still visits every leaf the exact box admits; the item tests, in double
// precision, decide the hits.
struct BvhNode {
  glm::vec3 lo{0}, hi{0};
  std::int32_t offset = 0;  // leaf: first index into Bvh::items; inner: index of the right child
  std::int32_t count = 0;   // leaf: number of items (> 0); inner: −1 − split axis (< 0)

  // inner: the split axis, to visit the nearer child first
  int axis() const { return -1 - count; }
  // The stored box, exactly (every float is a double).
  Aabb bounds() const {
    Aabb b;
    b.lo = glm::dvec3(lo);
    b.hi = glm::dvec3(hi);
    return b;
  }
  // Stores the smallest single-precision box that holds `exact`.
  void set_bounds(const Aabb& exact);
};
static_assert(sizeof(BvhNode) == 32, "two nodes to a cache line");

// Both arrays are large for big meshes (~0.85 nodes of 32 B per triangle): LargeBufferAllocator
// maps them as huge pages, since touching fresh 4 KiB pages one at a time cost more here than
// building the tree. The nodes are reserved for the most a tree can have (2n - 1); the builder
// hands back the rest of the huge page its last node falls in (release_unused_tail).
struct Bvh {
  std::vector<BvhNode, LargeBufferAllocator<BvhNode>> nodes;
  // The items in leaf order: leaf ranges point into this (a "slot" is a position in it). Empty
  // where the owner has put its items in that order, so that slot k is item k (the render
  // plan's tree, render_plan.h).
  std::vector<std::int32_t, LargeBufferAllocator<std::int32_t>> items;
  Aabb bounds;  // the root's exact box: the union of every item's box, grown in item order

  bool empty() const { return nodes.empty(); }
};

// The surface area heuristic's cost of visiting a node, relative to testing one item: a node is
// split where that saves more item tests than it costs. The render plan's trees use 1, and 2
// where every item is a triangle (render_plan.cpp).
struct BvhCosts {
  double traversal = 1.0;
};

// The tree is a function of the boxes, their order and the costs alone (see bvh.cpp for the
// exact rules); the builder works on each box rounded outwards to floats, and Bvh::bounds is
// the exact union.
Bvh build_bvh(std::span<const Aabb> item_bounds, const BvhCosts& costs = {});
// The same tree over `count` items whose boxes bounds_of(i) returns, in item order, for callers
// that would otherwise fill an array of boxes only to pass it here (the builder copies them).
// With a pool of two threads or more, a big tree's two root subtrees are built at once: the
// same tree, node for node.
Bvh build_bvh(std::size_t count, const std::function<Aabb(std::size_t)>& bounds_of, WorkerPool* pool = nullptr,
              const BvhCosts& costs = {});

// The ray's slab-test constants, computed once per ray.
struct RayBoxTest {
  // Two doubles in one register, and a lane mask (GCC/Clang vector extensions: SSE2 on x86-64).
  using Pair = Lanes2;
  using PairMask = long long __attribute__((vector_size(16)));
  using FloatPair = float __attribute__((vector_size(8)));

  // The origin and 1 / direction (±inf for a zero component): x and y as one pair, z apart.
  Pair origin_xy, inv_xy;
  double origin_z, inv_z;
  // The sign bit, not `< 0`: for −0.0 the inverse is −inf, and the slab ends must swap with it.
  int dir_neg[3];
  PairMask neg_xy;  // dir_neg of x and y as lane masks: all ones where negative
  // The origin's and 1 / direction's component on axis a (0, 1, 2).
  double origin(int a) const { return a == 2 ? origin_z : origin_xy[a]; }
  double inverse(int a) const { return a == 2 ? inv_z : inv_xy[a]; }
  explicit RayBoxTest(const Ray& ray)
      : RayBoxTest(ray, {1.0 / ray.direction.x, 1.0 / ray.direction.y, 1.0 / ray.direction.z}) {}
  // With `inverse` = (1 / direction.x, 1 / direction.y, 1 / direction.z), divided by the caller
  // (camera rays divide two rays' at once: render.h).
  RayBoxTest(const Ray& ray, const Vec3& inverse)
      : origin_xy{ray.origin.x, ray.origin.y},
        inv_xy{inverse.x, inverse.y},
        origin_z(ray.origin.z),
        inv_z(inverse.z) {
    for (int a = 0; a < 3; ++a) dir_neg[a] = std::signbit(ray.direction[a]);
    neg_xy = PairMask{-static_cast<long long>(dir_neg[0]), -static_cast<long long>(dir_neg[1])};
  }

  // A slab's far side t widened by a few ULP, t + |t|·4ε, so that rounding cannot lose a
  // grazing hit (pbrt-v4 §6.8): for one double, and for a pair of lanes (each lane the same).
  static double widened(double t) { return t + std::abs(t) * (4 * std::numeric_limits<double>::epsilon()); }
  // L: lanes of doubles (Lanes2, Lanes4), each lane the double's operations.
  template <class L>
  [[gnu::always_inline]] static L widened(L t) {
    const L abs_t = std::bit_cast<L>(std::bit_cast<MaskOf<L>>(t) & 0x7fffffffffffffffL);
    return t + abs_t * (4 * std::numeric_limits<double>::epsilon());
  }

  // True if the ray meets the node's box at some t in [t_min, t_max]. Inline and branch-free:
  // the three slabs are intersected without early exit (t_min only grows and t_max only
  // shrinks, so the answer is the same), and a NaN from 0·inf (a zero direction component on a
  // slab plane) fails its comparison and leaves the bound as it was, i.e. counts as inside.
  // x and y go as one pair of lanes, each doing the operations of the scalar z; as a NaN is
  // never taken, the order the slabs are combined in does not change the answer.
  [[gnu::always_inline]] bool hits(const BvhNode& n, double t_min, double t_max) const {
    // x and y: the near and far side of each slab, chosen by the direction's sign bit.
    FloatPair lo_f, hi_f;
    __builtin_memcpy(&lo_f, &n.lo, sizeof lo_f);
    __builtin_memcpy(&hi_f, &n.hi, sizeof hi_f);
    const Pair lo = __builtin_convertvector(lo_f, Pair), hi = __builtin_convertvector(hi_f, Pair);
    const auto lo_bits = std::bit_cast<PairMask>(lo), hi_bits = std::bit_cast<PairMask>(hi);
    const PairMask near_bits = (hi_bits & neg_xy) | (lo_bits & ~neg_xy);
    const PairMask far_bits = (lo_bits & neg_xy) | (hi_bits & ~neg_xy);
    const Pair t0 = (std::bit_cast<Pair>(near_bits) - origin_xy) * inv_xy;
    const Pair t1 = widened((std::bit_cast<Pair>(far_bits) - origin_xy) * inv_xy);
    // z: the same operations on one double.
    const double lo_z = dir_neg[2] ? n.hi.z : n.lo.z, hi_z = dir_neg[2] ? n.lo.z : n.hi.z;
    const double t0_z = (lo_z - origin_z) * inv_z;
    const double t1_z = widened((hi_z - origin_z) * inv_z);
    t_min = t0_z > t_min ? t0_z : t_min;
    t_max = t1_z < t_max ? t1_z : t_max;
    t_min = t0[0] > t_min ? t0[0] : t_min;
    t_max = t1[0] < t_max ? t1[0] : t_max;
    t_min = t0[1] > t_min ? t0[1] : t_min;
    t_max = t1[1] < t_max ? t1[1] : t_max;
    return t_min <= t_max;
  }
};

// RayBoxTest::hits for rays in lanes (L: Lanes2 or Lanes4), whose directions have the same sign
// bits (dir_neg): each lane does the lone ray's operations in its order (z, then x, then y), so
// its answer is that ray's own. All ones where the lane's ray meets the node's box at some t in
// [t_min, t_max of the lane].
template <class L>
[[gnu::always_inline]] inline MaskOf<L> slab_test_in_lanes(const BvhNode& n, const int (&dir_neg)[3],
                                                           const L (&origin)[3], const L (&inv)[3], double t_min,
                                                           L t_max) {
  L lo_t = L{} + t_min, hi_t = t_max;
  const int order[3] = {2, 0, 1};
  for (int a : order) {
    const double lo = dir_neg[a] ? n.hi[a] : n.lo[a], hi = dir_neg[a] ? n.lo[a] : n.hi[a];
    const L t0 = (lo - origin[a]) * inv[a];
    const L t1 = RayBoxTest::widened((hi - origin[a]) * inv[a]);
    lo_t = t0 > lo_t ? t0 : lo_t;
    hi_t = t1 < hi_t ? t1 : hi_t;
  }
  return lo_t <= hi_t;
}

// Two rays' slab tests at once, a ray a lane, for rays whose directions have the same sign bits
// on every axis (so that the walk visits children in one order for both). Each lane does
// RayBoxTest::hits's operations in its order, so its answer is that ray's own.
struct RayPairBoxTest {
  using Pair = RayBoxTest::Pair;
  using PairMask = RayBoxTest::PairMask;
  Pair origin[3], inv[3];
  int dir_neg[3];
  RayPairBoxTest(const RayBoxTest& a, const RayBoxTest& b)
      : origin{{a.origin(0), b.origin(0)}, {a.origin(1), b.origin(1)}, {a.origin(2), b.origin(2)}},
        inv{{a.inverse(0), b.inverse(0)}, {a.inverse(1), b.inverse(1)}, {a.inverse(2), b.inverse(2)}},
        dir_neg{a.dir_neg[0], a.dir_neg[1], a.dir_neg[2]} {}
  static bool same_signs(const RayBoxTest& a, const RayBoxTest& b) {
    return a.dir_neg[0] == b.dir_neg[0] && a.dir_neg[1] == b.dir_neg[1] && a.dir_neg[2] == b.dir_neg[2];
  }
  // Lane masks (all ones where that ray meets the box in [t_min, t_max[lane]]).
  PairMask hits(const BvhNode& n, double t_min, Pair t_max) const {
    return PairMask(slab_test_in_lanes(n, dir_neg, origin, inv, t_min, t_max));
  }
};

// One slab test for a packet of rays whose directions have the same sign bits on every axis (so
// that the walk visits children in one order for all of them): may_hit(n, t_min, t_max) is true
// if any ray's own RayBoxTest::hits(n, t_min, t_max_r) is, for every t_max_r ≤ t_max. It
// bounds each ray's slab values without computing them: a ray's near − origin lies between
// near − (largest origin) and near − (smallest origin), as rounding is monotone; the real
// product of that difference and the ray's inverse lies between the four corner products of
// the two ranges (a product is bilinear), so its rounding lies between theirs; and `widened`
// is monotone (its |t|·4ε is exact, a power of two). So the smallest corner is at most every
// ray's near t, and the widened largest at least every ray's far t. An axis where some inverse
// is not finite (a zero direction component, whose 0·inf the ray's own test ignores as a NaN)
// bounds nothing.
struct RayPacketBoxTest {
  using Pair = RayBoxTest::Pair;
  Pair origin_hi_lo[3];  // per axis (largest origin, smallest origin)
  double inv_min[3], inv_max[3];
  bool bounded[3];
  int dir_neg[3];

  static bool same_signs(const RayBoxTest* const* tests, int count) {
    for (int r = 1; r < count; ++r)
      for (int a = 0; a < 3; ++a)
        if (tests[r]->dir_neg[a] != tests[0]->dir_neg[a]) return false;
    return true;
  }
  RayPacketBoxTest(const RayBoxTest* const* tests, int count) {
    for (int a = 0; a < 3; ++a) {
      dir_neg[a] = tests[0]->dir_neg[a];
      double o_lo = tests[0]->origin(a), o_hi = o_lo, i_lo = tests[0]->inverse(a), i_hi = i_lo;
      for (int r = 1; r < count; ++r) {
        const double o = tests[r]->origin(a), i = tests[r]->inverse(a);
        o_lo = o < o_lo ? o : o_lo;
        o_hi = o > o_hi ? o : o_hi;
        i_lo = i < i_lo ? i : i_lo;
        i_hi = i > i_hi ? i : i_hi;
      }
      bounded[a] = std::isfinite(o_lo) && std::isfinite(o_hi) && std::isfinite(i_lo) && std::isfinite(i_hi);
      origin_hi_lo[a] = Pair{o_hi, o_lo};
      inv_min[a] = i_lo;
      inv_max[a] = i_hi;
    }
  }
  [[gnu::always_inline]] bool may_hit(const BvhNode& n, double t_min, double t_max) const {
    for (int a = 0; a < 3; ++a) {
      if (!bounded[a]) continue;
      const double lo = dir_neg[a] ? n.hi[a] : n.lo[a], hi = dir_neg[a] ? n.lo[a] : n.hi[a];
      const Pair near = lo - origin_hi_lo[a], far = hi - origin_hi_lo[a];
      const Pair near_lo = near * inv_min[a], near_hi = near * inv_max[a];
      const Pair far_lo = far * inv_min[a], far_hi = far * inv_max[a];
      const Pair t0s = near_lo < near_hi ? near_lo : near_hi, t1s = far_lo > far_hi ? far_lo : far_hi;
      const double t0 = t0s[0] < t0s[1] ? t0s[0] : t0s[1];
      const double t1 = RayBoxTest::widened(t1s[0] > t1s[1] ? t1s[0] : t1s[1]);
      t_min = t0 > t_min ? t0 : t_min;
      t_max = t1 < t_max ? t1 : t_max;
    }
    return t_min <= t_max;
  }
};

// The most rays traverse_packet walks at once.
inline constexpr int kMaxPacketRays = 16;

// The slab tests of a packet's rays (up to kMaxPacketRays, whose directions have the same sign
// bits), four rays at a time in lanes (slab_test_in_lanes on Lanes4, for code compiled for
// AVX2: renderer/lanes.h), so each ray's answer is its own; rays past the packet's count never
// meet a box.
struct RayLanesBoxTest {
  static constexpr int kGroups = kMaxPacketRays / kLanes4;
  Lanes4 origin[kGroups][3], inv[kGroups][3];  // group g: rays 4g … 4g + 3
  int dir_neg[3];
  int count;

  [[gnu::always_inline]] RayLanesBoxTest(const RayBoxTest* const* tests, int count_) : count(count_) {
    for (int a = 0; a < 3; ++a) {
      dir_neg[a] = tests[0]->dir_neg[a];
      for (int g = 0; g < kGroups; ++g) {
        const auto test = [&](int l) { return tests[4 * g + l < count ? 4 * g + l : 0]; };
        // Made in registers and stored whole (lanes.h: narrow stores read back wide stall).
        origin[g][a] = Lanes4{test(0)->origin(a), test(1)->origin(a), test(2)->origin(a), test(3)->origin(a)};
        inv[g][a] = Lanes4{test(0)->inverse(a), test(1)->inverse(a), test(2)->inverse(a), test(3)->inverse(a)};
      }
    }
  }
  // Bit l set where ray 4·group + l (< count) meets the node's box in [t_min, t_max[ray]]
  // (t_max: every ray's, kMaxPacketRays of them).
  [[gnu::always_inline]] unsigned hits(const BvhNode& n, int group, double t_min, const double* t_max) const {
    Lanes4 t_max4;
    __builtin_memcpy(&t_max4, t_max + kLanes4 * group, sizeof t_max4);
    const unsigned bits = lane_bits(slab_test_in_lanes(n, dir_neg, origin[group], inv[group], t_min, t_max4));
    const int real = count - kLanes4 * group;  // rays of this group within the packet
    return real >= kLanes4 ? bits : bits & ((1u << (real > 0 ? real : 0)) - 1);
  }
};

// The traversal keeps the far children it has yet to visit on a fixed stack: one entry per level
// at most, so the builder stops splitting at kMaxBvhDepth.
inline constexpr int kBvhTraversalStack = 64;
inline constexpr int kMaxBvhDepth = 60;
static_assert(kMaxBvhDepth < kBvhTraversalStack, "a tree of kMaxBvhDepth levels must fit the traversal stack");

// Where in the tree an item was met: the leaf node and the item's slot.
struct BvhSlot {
  std::int32_t node = -1, slot = -1;
};

// The depth-first walk every ray query takes, near child first (by the sign bit of the ray's
// direction on the node's split axis, `dir_neg`), of the subtree under `root` (the whole tree
// by default), with a state that goes down the tree: enters(node, state&) tests a node's box
// and may change the state its subtree is walked with; at a leaf it entered, leaf(node, state)
// tests its items and returns true to end the walk. A node's far child is walked with the
// state its near child was.
template <typename State, typename Enters, typename Leaf>
[[gnu::always_inline]] inline void walk_near_to_far_with(const Bvh& bvh, const int (&dir_neg)[3], State state,
                                                         Enters&& enters, Leaf&& leaf, std::int32_t root = 0) {
  struct Entry {
    std::int32_t node;
    [[no_unique_address]] State state;
  };
  Entry stack[kBvhTraversalStack];
  int top = 0;
  std::int32_t node = root;
  for (;;) {
    const BvhNode& n = bvh.nodes[static_cast<std::size_t>(node)];
    if (enters(n, state)) {
      if (n.count > 0) {
        if (leaf(node, n, state)) return;
      } else if (dir_neg[n.axis()]) {
        stack[top++] = {node + 1, state};
        node = n.offset;
        continue;
      } else {
        stack[top++] = {n.offset, state};
        node = node + 1;
        continue;
      }
    }
    if (top == 0) return;
    --top;
    node = stack[top].node;
    state = stack[top].state;
  }
}

// walk_near_to_far_with and no state: enters(node), leaf(node, n).
template <typename Enters, typename Leaf>
void walk_near_to_far(const Bvh& bvh, const int (&dir_neg)[3], Enters&& enters, Leaf&& leaf, std::int32_t root = 0) {
  struct None {};
  walk_near_to_far_with(
      bvh, dir_neg, None{}, [&](const BvhNode& n, None&) { return enters(n); },
      [&](std::int32_t node, const BvhNode& n, None) { return leaf(node, n); }, root);
}

// Visits leaves in near-to-far order. hit_item(slot, t_max&) tests the item at that slot
// (Bvh::items[slot], or the slot itself where items is empty) and returns true if it found a hit
// (lowering t_max to its distance); with any_hit the first hit ends the walk. `found_at`, if
// given, receives the place of the last item that returned true. `root`: the subtree to walk.
template <bool any_hit, typename HitItem>
bool traverse(const Bvh& bvh, const RayBoxTest& test, double t_min, double t_max, HitItem&& hit_item,
              BvhSlot* found_at = nullptr, std::int32_t root = 0) {
  if (bvh.empty()) return false;
  bool found = false;
  walk_near_to_far(
      bvh, test.dir_neg, [&](const BvhNode& n) { return test.hits(n, t_min, t_max); },
      [&](std::int32_t node, const BvhNode& n) {
        for (std::int32_t i = 0; i < n.count; ++i) {
          if (hit_item(n.offset + i, t_max)) {
            found = true;
            if (found_at != nullptr) *found_at = {node, n.offset + i};
            if constexpr (any_hit) return true;
          }
        }
        return false;
      },
      root);
  return found;
}

// traverse<false> for two rays at once (RayPairBoxTest): hit_item(lane, slot, t_max[lane]) as
// traverse's, for each ray that meets the leaf. Each ray meets the nodes its own walk would, in
// its order, with its own t_max: a ray that misses a node misses every node below it (the
// slab test is monotone in the box and in t_max), so testing both lanes everywhere is exact.
template <typename HitItem>
void traverse_pair(const Bvh& bvh, const RayPairBoxTest& test, double t_min, RayBoxTest::Pair& t_max,
                   HitItem&& hit_item) {
  if (bvh.empty()) return;
  RayBoxTest::PairMask met{};
  walk_near_to_far(
      bvh, test.dir_neg,
      [&](const BvhNode& n) {
        met = test.hits(n, t_min, t_max);
        return (met[0] | met[1]) != 0;
      },
      [&](std::int32_t, const BvhNode& n) {
        for (int lane = 0; lane < 2; ++lane) {
          if (!met[lane]) continue;
          double t = t_max[lane];
          for (std::int32_t i = 0; i < n.count; ++i) hit_item(lane, n.offset + i, t);
          t_max[lane] = t;
        }
        return false;
      });
}

// traverse() for a packet of rays, tests[0 … count−1] (count ≤ kMaxPacketRays; RayPacketBoxTest
// `packet` over them), in one walk. At each leaf, hit_leaf(n, met, k) is given the rays whose own
// slab test passes the leaf's box with their own t_max, met[0 … k−1] in increasing order, and
// tests the leaf's items (slots n.offset … n.offset + n.count − 1) against them, lowering
// t_max[ray] to each hit's distance as traverse's hit_item does; for any-hit queries it sets a
// ray's t_max to −∞ at its first hit: no box passes then, so the ray drops out (and when all
// have, so does every node). A ray's items only read and lower its own t_max, so whether they
// are tested ray by ray or item by item gives each ray the same answers. A node is entered with
// the first ray that may meet it: where that ray's own test fails, `packet` first tells whether
// any later one can, and if so the first whose test passes is found. Rays before it miss the
// node, so they miss every node below it (the pair walk's argument), and are not tested there.
// So each ray tests the items of exactly the leaves its own walk would, in its order (the
// children's order is the sign bits', shared), with its own t_max.
// With kLanes (for code compiled for AVX2), the later rays' tests at a node are made four rays
// at a time (RayLanesBoxTest): the same answers, so the same walk.
// Always inline, with its steps, so that a caller compiled for AVX2 (renderer/trace.cpp) has
// the whole walk compiled so.
template <bool kLanes = false, typename HitLeaf>
[[gnu::always_inline]] inline void traverse_packet(const Bvh& bvh, const RayPacketBoxTest& packet,
                                                   const RayBoxTest* const* tests, int count, double t_min,
                                                   double (&t_max)[kMaxPacketRays], HitLeaf&& hit_leaf) {
  if (bvh.empty()) return;
  const auto largest = [&] {
    double m = t_max[0];
    for (int r = 1; r < count; ++r) m = t_max[r] > m ? t_max[r] : m;
    return m;
  };
  double t_far = largest();
  struct None {};
  using Lanes = std::conditional_t<kLanes, RayLanesBoxTest, None>;
  Lanes lanes = [&] {
    if constexpr (kLanes) {
      for (int r = count; r < kMaxPacketRays; ++r) t_max[r] = -std::numeric_limits<double>::infinity();
      return RayLanesBoxTest(tests, count);
    } else {
      return None{};
    }
  }();
  // The rays after `first` that meet the node, as bits (bit r: ray r), found four at a time.
  const auto later_hits = [&](const BvhNode& n, int first) __attribute__((always_inline)) {
    unsigned bits = 0;
    if constexpr (kLanes)
      for (int g = (first + 1) / kLanes4; g * kLanes4 < count; ++g)
        bits |= lanes.hits(n, g, t_min, t_max) << (kLanes4 * g);
    return bits & ~((2u << first) - 1);
  };
  // The state: the first ray that may meet the node (the rays before it miss it).
  walk_near_to_far_with(
      bvh, packet.dir_neg, 0,
      [&](const BvhNode& n, int& first) __attribute__((always_inline)) {
        bool met = tests[first]->hits(n, t_min, t_max[first]);
        if (!met && first + 1 < count && packet.may_hit(n, t_min, t_far)) {
          if constexpr (kLanes) {
            const unsigned later = later_hits(n, first);
            if (later != 0) {
              first = std::countr_zero(later);
              met = true;
            }
          } else {
            while (!met && ++first < count) met = tests[first]->hits(n, t_min, t_max[first]);
          }
        }
        return met;
      },
      [&](std::int32_t, const BvhNode& n, int first) __attribute__((always_inline)) {
        int met[kMaxPacketRays];
        int k = 0;
        met[k++] = first;
        if constexpr (kLanes) {
          for (unsigned later = later_hits(n, first); later != 0; later &= later - 1)
            met[k++] = std::countr_zero(later);
        } else {
          for (int r = first + 1; r < count; ++r)
            if (tests[r]->hits(n, t_min, t_max[r])) met[k++] = r;
        }
        hit_leaf(n, met, k);
        t_far = largest();
        return false;
      });
}

template <bool any_hit, typename HitItem>
bool traverse(const Bvh& bvh, const Ray& ray, double t_min, double t_max, HitItem&& hit_item) {
  if (bvh.empty()) return false;
  return traverse<any_hit>(bvh, RayBoxTest(ray), t_min, t_max, hit_item);
}

// Calls visit(item) for every item whose (closed) box holds the point p, in tree order.
template <typename Visit>
void visit_containing(const Bvh& bvh, const Vec3& p, Visit&& visit) {
  if (bvh.empty()) return;
  std::int32_t stack[kBvhTraversalStack];
  int top = 0;
  std::int32_t node = 0;
  for (;;) {
    const BvhNode& n = bvh.nodes[static_cast<std::size_t>(node)];
    const Aabb b = n.bounds();
    const bool inside =
        p.x >= b.lo.x && p.x <= b.hi.x && p.y >= b.lo.y && p.y <= b.hi.y && p.z >= b.lo.z && p.z <= b.hi.z;
    if (inside) {
      if (n.count > 0) {
        for (std::int32_t i = 0; i < n.count; ++i) visit(bvh.items[static_cast<std::size_t>(n.offset + i)]);
      } else {
        stack[top++] = n.offset;
        node = node + 1;
        continue;
      }
    }
    if (top == 0) break;
    node = stack[--top];
  }
}

}  // namespace phong
