// Binned SAH BVH construction (Wald, "On fast Construction of SAH-based Bounding Volume
// Hierarchies", 2007) and the ray/box slab test used by the traversal in bvh.h.
//
// The tree is a pure function of the item boxes and their order. This builder makes exactly
// the tree of the straightforward one (per node: bin every item, its box rounded outwards to
// floats, into 16 bins, sweep them, std::partition an index array, recurse), node for node and
// bit for bit, ~3× faster: the boxes themselves are partitioned in place (no index array to
// chase), boxes are grown two coordinates per instruction, only the bins that get items are
// initialised and swept, and the partition swaps the very pairs std::partition swaps, found
// without branches. Its arrays, like Bvh's, are mapped as huge pages (LargeBufferAllocator).
#include "renderer/bvh.h"
#include "renderer/worker_pool.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <type_traits>
#include <utility>

namespace phong {

namespace {

constexpr int kBins = 16;
constexpr int kMaxLeafItems = 4;
// Below this many items a tree is built on one thread (a pool run costs a few microseconds).
constexpr std::size_t kParallelBuildItems = 1 << 14;

// Why every union below is exact: Aabb::grow keeps the bound it has when a new one is equal
// (glm::min(a, b) is `b < a ? b : a`), so growing a box over a sequence of boxes yields, per
// coordinate, the first of the extreme values, and equal values differ only in the sign of a
// zero (NaNs are never taken). So node boxes are grown in the order the straightforward
// builder grows them (bins in order, items in their order within a bin), which keeps even the
// signs of zero bounds.

// `a` if `take`, else `b`, by masking bits: the comparisons below are as good as random to the
// branch predictor, and a build sets six bounds a node.
float select(bool take, float a, float b) {
  const std::uint32_t mask = 0u - static_cast<std::uint32_t>(take);
  return std::bit_cast<float>((std::bit_cast<std::uint32_t>(a) & mask) | (std::bit_cast<std::uint32_t>(b) & ~mask));
}

// std::nextafter(f, −inf) for f neither NaN nor −inf, without its library call: one step of the
// bit pattern away from zero for f < 0, towards it for f > 0 (+inf steps to FLT_MAX), and
// −denorm_min for ±0.
float float_below(float f) {
  const auto bits = std::bit_cast<std::int32_t>(f);
  return select(f == 0, -std::numeric_limits<float>::denorm_min(), std::bit_cast<float>(bits - ((bits >> 31) | 1)));
}

// The smallest single-precision box that holds `exact`: per bound the nearest float, stepped
// once outwards if it fell inside (a double beyond the float range converts to ±inf, stepped to
// ±FLT_MAX where that is outside). Monotone in the bounds, so it commutes with the union.
void round_outwards(const Aabb& exact, glm::vec3& lo, glm::vec3& hi) {
  for (int a = 0; a < 3; ++a) {
    const float l = static_cast<float>(exact.lo[a]), h = static_cast<float>(exact.hi[a]);
    lo[a] = select(l > exact.lo[a], float_below(l), l);
    hi[a] = select(h < exact.hi[a], -float_below(-h), h);
  }
}

// Two doubles in one register (GCC/Clang vector extension: SSE2 on x86-64, NEON on ARM).
using Pair = Lanes2;
using FloatPair = float __attribute__((vector_size(8)));
static_assert(sizeof(Vec3) == 3 * sizeof(double), "Vec3 is x, y, z with no padding");

Pair xy_of(const Vec3& v) {
  Pair p;
  std::memcpy(&p, &v, sizeof p);
  return p;
}
// Lane by lane the rules of glm::min(acc, p) and glm::max(acc, p) (minpd/maxpd on x86-64).
Pair min_of(Pair acc, Pair p) { return p < acc ? p : acc; }
Pair max_of(Pair acc, Pair p) { return acc < p ? p : acc; }
double min_of(double acc, double p) { return p < acc ? p : acc; }
double max_of(double acc, double p) { return acc < p ? p : acc; }

// An Aabb as the inner loops hold it: x and y of each corner in one register, z apart. grow()
// is Aabb::grow coordinate for coordinate.
struct PackedBox {
  static constexpr double kInf = std::numeric_limits<double>::infinity();
  Pair lo_xy = {kInf, kInf}, hi_xy = {-kInf, -kInf};
  double lo_z = kInf, hi_z = -kInf;

  void grow(Pair b_lo_xy, double b_lo_z, Pair b_hi_xy, double b_hi_z) {
    lo_xy = min_of(lo_xy, b_lo_xy);
    lo_z = min_of(lo_z, b_lo_z);
    hi_xy = max_of(hi_xy, b_hi_xy);
    hi_z = max_of(hi_z, b_hi_z);
  }
  void grow(const Aabb& b) { grow(xy_of(b.lo), b.lo.z, xy_of(b.hi), b.hi.z); }
  void grow(const PackedBox& b) { grow(b.lo_xy, b.lo_z, b.hi_xy, b.hi_z); }
  void grow(const struct Record& r);
  void grow_point(Pair p_xy, double p_z) { grow(p_xy, p_z, p_xy, p_z); }
  Aabb aabb() const {
    Aabb a;
    a.lo = Vec3(lo_xy[0], lo_xy[1], lo_z);
    a.hi = Vec3(hi_xy[0], hi_xy[1], hi_z);
    return a;
  }
};

// An item's box as the builder moves it: rounded outwards to single precision, as a node's box
// is stored (24 bytes where the double box took 48: half the memory the partitions stream
// through, and 32 MB less at the build's peak at 1.3 M triangles). The boxes themselves are
// partitioned in place (their item indices alongside, in Bvh::items), so every pass streams
// through one array of boxes with no index array to chase. Every float is a double, so all the
// builder's arithmetic stays in double precision, on these boxes.
struct Record {
  glm::vec3 lo, hi;

  static Record around(const Aabb& exact) {
    Record r;
    round_outwards(exact, r.lo, r.hi);
    return r;
  }
  Aabb box() const {
    Aabb b;
    b.lo = Vec3(lo);
    b.hi = Vec3(hi);
    return b;
  }
  Pair lo_xy() const { return pair_of(lo); }
  Pair hi_xy() const { return pair_of(hi); }
  // (lo + hi)·0.5, the bits of box().center(): x and y as a pair, and z.
  Pair centroid_xy() const { return (lo_xy() + hi_xy()) * 0.5; }
  double centroid_z() const { return (static_cast<double>(lo.z) + static_cast<double>(hi.z)) * 0.5; }

 private:
  static Pair pair_of(const glm::vec3& v) {
    FloatPair f;
    std::memcpy(&f, &v, sizeof f);
    return __builtin_convertvector(f, Pair);
  }
};

void PackedBox::grow(const Record& r) { grow(r.lo_xy(), r.lo.z, r.hi_xy(), r.hi.z); }

using Records = std::vector<Record, LargeBufferAllocator<Record>>;

struct Bin {
  PackedBox bounds, centroids;
  std::int32_t count = 0;
};

// A node's bins, left uninitialised until binning starts one (reset): a node of a few items
// fills only a few of its 16 bins, and initialising all of them cost more than binning.
class Bins {
 public:
  Bins() {}
  Bin& operator[](std::size_t u) { return slots_[u].bin; }
  const Bin& operator[](std::size_t u) const { return slots_[u].bin; }
  void reset(std::size_t u) { std::construct_at(&slots_[u].bin); }

 private:
  union Slot {
    Slot() {}
    Bin bin;
  };
  std::array<Slot, kBins> slots_;
};

// Along the split axis (a template parameter, so the per-item loops read that coordinate
// directly): the bin of a centroid coordinate, and of a record.
template <int Axis>
struct BinOf {
  double origin = 0, k = 0;  // the centroid box's low end, and kBins / its extent

  int operator()(Pair centroid_xy, double centroid_z) const {
    double c;
    if constexpr (Axis == 2) {
      c = centroid_z;
    } else {
      c = centroid_xy[Axis];
    }
    return std::clamp(static_cast<int>((c - origin) * k), 0, kBins - 1);
  }
};

template <typename F>
decltype(auto) with_axis(int axis, F&& f) {
  switch (axis) {
    case 0: return f(std::integral_constant<int, 0>{});
    case 1: return f(std::integral_constant<int, 1>{});
    default: return f(std::integral_constant<int, 2>{});
  }
}

// Bins the `count` records, in order, writing each one's bin to bin_of_record, and returns
// the set of bins that got items (bit u for bin u); only those are initialised, since a node
// of a few items fills only a few. A chunk at a time, bin indices first, then the boxes while
// the chunk is still in cache: no branches.
template <typename BinOfAxis>
unsigned bin_records(const Record* records, std::size_t count, const BinOfAxis& bin_of, Bins& bins,
                     std::uint8_t* bin_of_record) {
  constexpr std::size_t kChunk = 512;
  unsigned filled = 0;
  for (std::size_t begin = 0; begin < count; begin += kChunk) {
    const std::size_t end = std::min(count, begin + kChunk);
    unsigned touched = 0;
    for (std::size_t i = begin; i < end; ++i) {
      const int b = bin_of(records[i].centroid_xy(), records[i].centroid_z());
      bin_of_record[i] = static_cast<std::uint8_t>(b);
      touched |= 1u << b;
    }
    for (unsigned m = touched & ~filled; m != 0; m &= m - 1) bins.reset(static_cast<std::size_t>(std::countr_zero(m)));
    filled |= touched;
    for (std::size_t i = begin; i < end; ++i) {
      Bin& bin = bins[bin_of_record[i]];
      bin.bounds.grow(records[i]);
      bin.centroids.grow_point(records[i].centroid_xy(), records[i].centroid_z());
      ++bin.count;
    }
  }
  return filled;
}

// Moves the records whose bin is <= best to the front, the first `left` of the `count`
// records, in exactly the order std::partition (libstdc++'s bidirectional algorithm, Hoare's)
// leaves them. That algorithm swaps the i-th record from the front that must go right with
// the i-th record from the back that must go left, and stops where the sides meet, which is
// at `left`: so these are the pairs to swap. They are collected a block at a time without
// branches (the side of a record is as good as random to the branch predictor), from the bin
// indices binning wrote.
void partition(Record* records, std::int32_t* items, std::int32_t count, std::int32_t left,
               const std::uint8_t* bin_of_record, int best) {
  constexpr std::int32_t kBlock = 256;
  std::array<std::int32_t, kBlock> front, back;  // positions that must change sides
  std::int32_t front_next = 0, back_next = count;  // next position to scan: up from 0, down from count
  std::int32_t front_n = 0, back_n = 0, front_i = 0, back_i = 0;  // buffered, and the first unswapped
  for (;;) {
    if (front_i == front_n) {
      if (front_next == left) return;  // every pair swapped: the back has none left either
      const std::int32_t end = std::min(left, front_next + kBlock);
      front_n = front_i = 0;
      for (std::int32_t p = front_next; p < end; ++p) {
        front[static_cast<std::size_t>(front_n)] = p;
        front_n += bin_of_record[p] > best;
      }
      front_next = end;
    }
    if (back_i == back_n) {
      const std::int32_t end = std::max(left, back_next - kBlock);
      back_n = back_i = 0;
      for (std::int32_t p = back_next - 1; p >= end; --p) {
        back[static_cast<std::size_t>(back_n)] = p;
        back_n += bin_of_record[p] <= best;
      }
      back_next = end;
    }
    const std::int32_t n = std::min(front_n - front_i, back_n - back_i);
    for (std::int32_t i = 0; i < n; ++i) {
      const std::int32_t f = front[static_cast<std::size_t>(front_i + i)];
      const std::int32_t b = back[static_cast<std::size_t>(back_i + i)];
      std::swap(records[f], records[b]);
      std::swap(items[f], items[b]);
    }
    front_i += n;
    back_i += n;
  }
}

using Nodes = decltype(Bvh::nodes);
using BinOfRecord = std::vector<std::uint8_t, LargeBufferAllocator<std::uint8_t>>;

// A node's split: its children's record ranges [begin, mid) and [mid, end), and their boxes
// and centroid boxes.
struct Split {
  int axis = 0;
  std::int32_t mid = 0;
  Aabb left, left_centroids, right, right_centroids;
};

// Builds subtrees into `nodes`. Two builders can work at once on disjoint record ranges of
// the same arrays (each range is only ever read and partitioned by the subtree's builder).
struct Builder {
  Records& records;
  decltype(Bvh::items)& items;  // items[i]: the item whose box is records[i]
  BinOfRecord& bin_of_record;   // per record, while its node splits
  Nodes& nodes;
  double traversal_cost;  // BvhCosts::traversal

  // Bounds of records [begin, end) and of their centroids, grown in record order.
  void measure(std::int32_t begin, std::int32_t end, Aabb& node_bounds, Aabb& centroid_bounds) const {
    for (std::int32_t i = begin; i < end; ++i) {
      const Record& r = records[static_cast<std::size_t>(i)];
      const Aabb box = r.box();
      node_bounds.grow(box);
      centroid_bounds.grow(box.center());
    }
  }

  // The subtree of records [begin, end) whose root goes at nodes.size(), in depth-first order;
  // returns the root's index. node_bounds and centroid_bounds are those of the records (see
  // above for the order they were grown in).
  std::int32_t build(std::int32_t begin, std::int32_t end, int depth, const Aabb& node_bounds,
                     const Aabb& centroid_bounds) {
    const auto index = static_cast<std::int32_t>(nodes.size());
    nodes.emplace_back().set_bounds(node_bounds);
    Split s;
    if (!split(begin, end, depth, node_bounds, centroid_bounds, s)) return make_leaf(index, begin, end - begin);
    build(begin, s.mid, depth + 1, s.left, s.left_centroids);
    set_inner(index, build(s.mid, end, depth + 1, s.right, s.right_centroids), s.axis);
    // The subtree's records are done with: their memory goes back as the build proceeds, so
    // that the nodes, growing, take its place rather than adding to it (mesh-1.3M: 31 MB of
    // records beside 48 MiB of nodes at the end of the build). Whole pages only, so a page
    // shared with a neighbouring range, which may still be building, is kept; and only for
    // subtrees of a huge page of records or more (a few dozen calls; smaller ones go with them).
    const auto records_count = static_cast<std::size_t>(end - begin);
    if (records_count * sizeof(Record) >= kHugePageBytes) {
      release_pages(records, static_cast<std::size_t>(begin), records_count);
      release_pages(bin_of_record, static_cast<std::size_t>(begin), records_count);
    }
    return index;
  }

  // Decides whether records [begin, end) are a leaf (false) or split, and then partitions them
  // (true, `out` set).
  bool split(std::int32_t begin, std::int32_t end, int depth, const Aabb& node_bounds, const Aabb& centroid_bounds,
             Split& out) {
    const std::int32_t count = end - begin;

    int axis = 0;
    const Vec3 extent = centroid_bounds.hi - centroid_bounds.lo;
    if (extent.y > extent[axis]) axis = 1;
    if (extent.z > extent[axis]) axis = 2;
    // kMaxBvhDepth (bvh.h) is far beyond any sane SAH tree; it keeps traverse()'s stack safe.
    if (count <= 1 || extent[axis] <= 0 || depth >= kMaxBvhDepth) return false;

    // Bin the centroids along the widest axis and sweep for the cheapest split.
    const double k = kBins / extent[axis];
    const double origin = centroid_bounds.lo[axis];
    Bins bins;
    Record* const first = records.data() + begin;
    const unsigned filled = with_axis(axis, [&](auto a) {  // bit u: bin u has items
      const BinOf<decltype(a)::value> bin_of{origin, k};
      return bin_records(first, static_cast<std::size_t>(count), bin_of, bins, bin_of_record.data() + begin);
    });

    // The SAH cost of the split after bin s is cost_left[s] + cost_right[s + 1], counts times
    // half areas of the bins up to s and from s + 1 (0 where there are none). An empty bin
    // leaves the running box and count as they were, so only filled bins need a term: s
    // between two filled bins costs what the lower one costs, and the first of equal costs
    // wins, so only s = 0 and the filled bins below the last one are candidates.
    std::array<double, kBins + 1> cost_left, cost_right;  // read only where written
    cost_left[0] = cost_right[kBins] = 0;
    {
      PackedBox box;
      std::int32_t n = 0;
      for (unsigned m = filled; m != 0; m &= m - 1) {
        const auto u = static_cast<std::size_t>(std::countr_zero(m));
        box.grow(bins[u].bounds);
        n += bins[u].count;
        cost_left[u] = box.aabb().half_area() * n;
      }
      box = PackedBox{};
      n = 0;
      for (unsigned m = filled; m != 0; m &= ~(1u << (std::bit_width(m) - 1))) {
        const auto u = static_cast<std::size_t>(std::bit_width(m) - 1);
        box.grow(bins[u].bounds);
        n += bins[u].count;
        cost_right[u] = box.aabb().half_area() * n;
      }
    }
    // Next filled bin above s (kBins if none, where cost_right is 0).
    auto next_filled = [filled](int s) {
      const unsigned above = filled & ~((2u << s) - 1);
      return above != 0 ? std::countr_zero(above) : kBins;
    };
    int best = 0;
    double best_cost = cost_left[0] + cost_right[static_cast<std::size_t>(next_filled(0))];
    for (unsigned m = filled & ~1u & ((1u << (kBins - 1)) - 1); m != 0; m &= m - 1) {
      const int s = std::countr_zero(m);
      const double c = cost_left[static_cast<std::size_t>(s)] + cost_right[static_cast<std::size_t>(next_filled(s))];
      if (c < best_cost) {
        best = s;
        best_cost = c;
      }
    }

    const double leaf_cost = count;
    const double split_cost = traversal_cost + best_cost / node_bounds.half_area();
    if (count <= kMaxLeafItems && leaf_cost <= split_cost) return false;

    std::int32_t left_count = 0;
    for (unsigned m = filled & ((2u << best) - 1); m != 0; m &= m - 1)
      left_count += bins[static_cast<std::size_t>(std::countr_zero(m))].count;
    Aabb lb, lc, rb, rc;
    std::int32_t mid;
    if (left_count == 0 || left_count == count) {  // all centroids in one bin: split by count
      mid = begin + count / 2;
      select_by_centroid(begin, mid, end, axis);
      measure(begin, mid, lb, lc);
      measure(mid, end, rb, rc);
    } else {
      partition(first, items.data() + begin, count, left_count, bin_of_record.data() + begin, best);
      mid = begin + left_count;
      // The children's boxes in the sweep's order: left from bin 0 up, right from the last down.
      PackedBox left, left_c, right, right_c;
      const unsigned low = (2u << best) - 1;
      for (unsigned m = filled & low; m != 0; m &= m - 1) {
        const Bin& bin = bins[static_cast<std::size_t>(std::countr_zero(m))];
        left.grow(bin.bounds);
        left_c.grow(bin.centroids);
      }
      for (unsigned m = filled & ~low; m != 0; m &= ~(1u << (std::bit_width(m) - 1))) {
        const Bin& bin = bins[static_cast<std::size_t>(std::bit_width(m) - 1)];
        right.grow(bin.bounds);
        right_c.grow(bin.centroids);
      }
      lb = left.aabb();
      lc = left_c.aabb();
      rb = right.aabb();
      rc = right_c.aabb();
    }
    out = {axis, mid, lb, lc, rb, rc};
    return true;
  }

  void set_inner(std::int32_t index, std::int32_t right_child, int axis) {
    BvhNode& node = nodes[static_cast<std::size_t>(index)];
    node.offset = right_child;
    node.count = -1 - axis;
  }

  // std::nth_element on the records [begin, end) by centroid along the axis, as the index
  // array was ordered, with their items: moved as pairs, they take the permutation the items
  // alone took (it depends only on the comparisons).
  void select_by_centroid(std::int32_t begin, std::int32_t nth, std::int32_t end, int axis) {
    std::vector<std::pair<Record, std::int32_t>> pairs;
    pairs.reserve(static_cast<std::size_t>(end - begin));
    for (std::int32_t i = begin; i < end; ++i)
      pairs.emplace_back(records[static_cast<std::size_t>(i)], items[static_cast<std::size_t>(i)]);
    std::nth_element(pairs.begin(), pairs.begin() + (nth - begin), pairs.end(), [axis](const auto& a, const auto& b) {
      return a.first.box().center()[axis] < b.first.box().center()[axis];
    });
    for (std::int32_t i = begin; i < end; ++i) {
      records[static_cast<std::size_t>(i)] = pairs[static_cast<std::size_t>(i - begin)].first;
      items[static_cast<std::size_t>(i)] = pairs[static_cast<std::size_t>(i - begin)].second;
    }
  }

  std::int32_t make_leaf(std::int32_t index, std::int32_t begin, std::int32_t count) {
    BvhNode& node = nodes[static_cast<std::size_t>(index)];
    node.offset = begin;
    node.count = count;
    return index;
  }
};

}  // namespace

Bvh build_bvh(std::size_t count, const std::function<Aabb(std::size_t)>& bounds_of, WorkerPool* pool,
              const BvhCosts& costs) {
  if (count == 0) return {};
  Bvh bvh;
  Records records;
  BinOfRecord bin_of_record;
  Builder b{records, bvh.items, bin_of_record, bvh.nodes, costs.traversal};
  const bool parallel = pool != nullptr && pool->threads() >= 2 && count >= kParallelBuildItems;
  records.resize(count);
  bvh.items.resize(count);
  // The records of items [begin, end), and the unions of their exact boxes, their rounded boxes
  // and their centroids, grown in item order, as measure() would.
  struct Unions {
    Aabb exact, boxes, centroids;
  };
  auto fill = [&](std::size_t begin, std::size_t end, Unions& u) {
    for (std::size_t i = begin; i < end; ++i) {
      const Aabb exact = bounds_of(i);
      u.exact.grow(exact);
      records[i] = Record::around(exact);
      const Aabb box = records[i].box();
      u.boxes.grow(box);
      u.centroids.grow(box.center());
      bvh.items[i] = static_cast<std::int32_t>(i);
    }
  };
  // With a pool, the two halves at once, their unions then grown in order: a union keeps the
  // first of equal bounds (see above), so the halves' first ones, the left's first, are the
  // bounds grown over all the items in order.
  Unions all, halves[2];
  if (!parallel) {
    fill(0, count, all);
  } else {
    std::atomic<int> next{0};
    pool->run([&] {
      for (int half = next++; half < 2; half = next++)
        fill(half == 0 ? 0 : count / 2, half == 0 ? count / 2 : count, halves[half]);
    });
    for (const Unions& h : halves) {
      all.exact.grow(h.exact);
      all.boxes.grow(h.boxes);
      all.centroids.grow(h.centroids);
    }
  }
  const Aabb &root = all.boxes, &root_centroids = all.centroids;
  bin_of_record.resize(count);
  bvh.nodes.reserve(2 * count - 1);  // a binary tree with at most `count` leaves
  bvh.bounds = all.exact;
  const auto n = static_cast<std::int32_t>(count);
  if (!parallel) {
    b.build(0, n, 0, root, root_centroids);
    release_unused_tail(bvh.nodes);
    return bvh;
  }
  // The root's two subtrees at once, the left one in place (its nodes follow the root, as
  // build() would put them), the right one into nodes of its own, then appended with its inner
  // nodes' child indices moved along: the tree build() makes, node for node.
  bvh.nodes.emplace_back().set_bounds(root);
  Split s;
  if (!b.split(0, n, 0, root, root_centroids, s)) {
    b.make_leaf(0, 0, n);
    return bvh;
  }
  Nodes right_nodes;
  right_nodes.reserve(2 * static_cast<std::size_t>(n - s.mid) - 1);
  Builder right{records, bvh.items, bin_of_record, right_nodes, costs.traversal};
  std::atomic<int> next{0};
  pool->run([&] {
    for (int task = next++; task < 2; task = next++) {
      if (task == 0) b.build(0, s.mid, 1, s.left, s.left_centroids);
      else right.build(s.mid, n, 1, s.right, s.right_centroids);
    }
  });
  // The boxes are done with: freed before the right subtree's nodes are copied, which would
  // otherwise add their 32 B a node to the build's peak (mesh-1.3M: 24 MB).
  records = Records();
  bin_of_record = BinOfRecord();
  const auto base = static_cast<std::int32_t>(bvh.nodes.size());
  for (BvhNode node : right_nodes) {
    if (node.count < 0) node.offset += base;
    bvh.nodes.push_back(node);
  }
  b.set_inner(0, base, s.axis);
  release_unused_tail(bvh.nodes);
  return bvh;
}

Bvh build_bvh(std::span<const Aabb> item_bounds, const BvhCosts& costs) {
  return build_bvh(item_bounds.size(), [item_bounds](std::size_t i) { return item_bounds[i]; }, nullptr, costs);
}

void BvhNode::set_bounds(const Aabb& exact) { round_outwards(exact, lo, hi); }

}  // namespace phong
