// The triangle test in lanes (triangle_hits on Lanes4, renderer/lanes.h) gives each lane the
// bits the lone ray's test (triangle_hits on double) gives: the same hit or miss, and where it
// hits the same t, u and v, compiled for AVX2, as the packet walks use it (renderer/trace.cpp;
// without AVX2 they take no lanes, and the test is skipped). The rays are the adversary's:
// aimed at a lattice triangle's corners and edges (u, v or u + v exactly 0 or 1), lying in its
// plane (det exactly 0), with zero direction components, nearly parallel, grazing, starting on
// the triangle, and random; with t_hit at the exact hit distance (so `t < t_hit` decides), −∞
// (a spare lane) and +∞.
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "renderer/kinds.h"
#include "renderer/simd.h"

namespace phong {
namespace {

// Four rays' test in lanes, compiled for AVX2, results in memory (no lanes cross the call: SSE2
// and AVX2 code pass vectors differently).
struct LaneResults {
  long long hit[kLanes4];
  double t[kLanes4], u[kLanes4], v[kLanes4];
};
[[gnu::noinline, gnu::target("avx2")]] void lanes_avx2(const TriangleGeom& tri, const Ray (&rays)[kLanes4],
                                                       double t_min, const double (&t_hit)[kLanes4], LaneResults& out) {
  Lanes4 o[3], d[3];
  for (int a = 0; a < 3; ++a) {
    o[a] = Lanes4{rays[0].origin[a], rays[1].origin[a], rays[2].origin[a], rays[3].origin[a]};
    d[a] = Lanes4{rays[0].direction[a], rays[1].direction[a], rays[2].direction[a], rays[3].direction[a]};
  }
  // t, u and v are left as they are where the test returns early; start them at 0 in each lane.
  Lanes4 t{}, u{}, v{};
  const LaneMask4 hit =
      triangle_hits(tri, o, d, Lanes4{} + t_min, Lanes4{t_hit[0], t_hit[1], t_hit[2], t_hit[3]}, t, u, v);
  for (int l = 0; l < kLanes4; ++l) {
    out.hit[l] = hit[l];
    out.t[l] = t[l];
    out.u[l] = u[l];
    out.v[l] = v[l];
  }
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

TEST(Lanes, TriangleTestGivesEachLaneTheLoneRaysBits) {
  std::mt19937_64 rng(7171);
  std::uniform_real_distribution<double> u(-1, 1), unit(0, 1);
  constexpr double kInf = std::numeric_limits<double>::infinity();
  int hits = 0, misses = 0, edge_hits = 0, parallel = 0, decided_by_t_hit = 0, spare = 0;
  if (!cpu_has_avx2()) GTEST_SKIP() << "no AVX2 on this CPU: the packet walks take no lanes";
  for (int trial = 0; trial < 20000; ++trial) {
    // A lattice triangle (corners on integers, so its edges' points at lattice steps are exact)
    // or a random one, sometimes a sliver or far from the origin.
    TriangleGeom tri;
    const bool lattice = trial % 2 == 0;
    if (lattice) {
      const Vec3 p0(std::floor(4 * u(rng)), std::floor(4 * u(rng)), std::floor(2 * u(rng)));
      tri = {p0, Vec3(2 + std::floor(3 * unit(rng)), 0, 0), Vec3(0, 2 + std::floor(3 * unit(rng)), 0)};
    } else {
      const double scale = trial % 7 == 1 ? 1e6 : 1;
      tri = {Vec3(u(rng), u(rng), u(rng)) * scale, Vec3(u(rng), u(rng), u(rng)) * scale,
             Vec3(u(rng), u(rng), u(rng)) * (trial % 5 == 1 ? 1e-7 : 1.0) * scale};
    }
    Ray rays[kLanes4];
    double t_hit[kLanes4];
    for (int l = 0; l < kLanes4; ++l) {
      const int kind = static_cast<int>(rng() % 6);
      const Vec3 origin = tri.p0 + Vec3(3 * u(rng), 3 * u(rng), 2 + 3 * unit(rng));
      // Barycentric targets on corners and edges (0, 0.5, 1 of a lattice edge: exact), or inside.
      const double bu = std::floor(3 * unit(rng)) / 2, bv = std::floor(3 * unit(rng)) / 2 * (1 - bu);
      const Vec3 target = tri.p0 + bu * tri.e1 + bv * tri.e2;
      Ray& r = rays[l];
      switch (kind) {
        case 0: r = {origin, target - origin}; break;                    // at a corner or an edge, unnormalised
        case 1: r = {origin, glm::normalize(target - origin)}; break;    // the same, normalised
        case 2: r = {origin, tri.e1 * u(rng) + tri.e2 * u(rng)}; break;  // in (or along) the plane: det 0
        case 3: r = {target, Vec3(u(rng), u(rng), u(rng))}; break;       // starting on the triangle
        case 4: r = {origin, Vec3(0, 0, -1)}; break;                     // zero components
        default: r = {Vec3(u(rng), u(rng), u(rng)) * 5.0, Vec3(u(rng), u(rng), u(rng))}; break;
      }
      // t_hit: +∞, −∞ (a spare lane), or the lone ray's own hit distance (so `t < t_hit` fails).
      double t0 = 0, u0 = 0, v0 = 0;
      const double o[3] = {r.origin.x, r.origin.y, r.origin.z}, d[3] = {r.direction.x, r.direction.y, r.direction.z};
      const bool hits_alone = triangle_hits(tri, o, d, 0.0, kInf, t0, u0, v0);
      const int pick = static_cast<int>(rng() % 5);
      t_hit[l] = pick == 0 ? -kInf : pick == 1 && hits_alone ? t0 : kInf;
      spare += pick == 0;
      decided_by_t_hit += pick == 1 && hits_alone;
    }
    const double t_min = trial % 3 == 0 ? 1e-9 : 0;
    LaneResults lanes{};
    lanes_avx2(tri, rays, t_min, t_hit, lanes);
    for (int l = 0; l < kLanes4; ++l) {
      const Ray& r = rays[l];
      const double o[3] = {r.origin.x, r.origin.y, r.origin.z}, d[3] = {r.direction.x, r.direction.y, r.direction.z};
      double t = 0, bu = 0, bv = 0;
      const bool alone = triangle_hits(tri, o, d, t_min, t_hit[l], t, bu, bv);
      // The lone test's det, exactly as it computes it, to count the parallel rays.
      const Vec3 p = glm::cross(r.direction, tri.e2);
      parallel += glm::dot(tri.e1, p) == 0;
      const std::string what = "trial " + std::to_string(trial) + " lane " + std::to_string(l);
      ASSERT_EQ(lanes.hit[l] != 0, alone) << what;
      ASSERT_TRUE(lanes.hit[l] == 0 || lanes.hit[l] == -1) << what << ": a lane mask is all ones or none";
      if (alone) {
        EXPECT_TRUE(same_bits(lanes.t[l], t)) << what << ": t " << lanes.t[l] << " vs " << t;
        EXPECT_TRUE(same_bits(lanes.u[l], bu)) << what << ": u " << lanes.u[l] << " vs " << bu;
        EXPECT_TRUE(same_bits(lanes.v[l], bv)) << what << ": v " << lanes.v[l] << " vs " << bv;
        ++hits;
        edge_hits += bu == 0 || bv == 0 || bu + bv == 1;
      } else {
        ++misses;
      }
    }
  }
  // Each case is met often enough to matter.
  EXPECT_GT(hits, 8000);
  EXPECT_GT(misses, 15000);
  EXPECT_GT(edge_hits, 3000);
  EXPECT_GT(parallel, 3000);
  EXPECT_GT(decided_by_t_hit, 2000);
  EXPECT_GT(spare, 10000);
}

}  // namespace
}  // namespace phong
