// The light buffer (renderer/light_buffer.h) must give every shadow ray the tree walk's answer:
// checked on random scenes (every bounded kind, transformed, at large coordinates, point lights
// inside and at the corners of objects, directional lights, rays from far away; trees of one
// leaf too), on rays that graze box edges lying exactly on cell boundaries, and directly on the
// cells (every direction through a leaf's box, or every line along a directional light, finds
// that leaf).
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <set>

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include "renderer/light_buffer.h"
#include "renderer/shading.h"
#include "renderer/trace.h"
#include "scene_builder.h"

namespace phong {
namespace {

// A random scene of `n` objects of every bounded kind (some rotated; object i of kind
// (first_kind + i) % 6) around `offset`, with point lights at random places, at the centre of
// the first box (inside it), at the corner of the second box, right at the surface of the first
// sphere, and far away; and two directional lights, one of them along an axis.
Scene random_scene(std::uint64_t seed, int n, Vec3 offset, int first_kind = 0) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-4, 4), size(0.05, 1.2), unit(-1, 1);
  Scene s;
  const int m = test::add_material(s, Color(0.8), 0.1, 0.7, 0.3, 20);
  test::add_plane(s, offset + Vec3(0, -5, 0), {0, 1, 0}, m);
  std::vector<Box> boxes;
  std::vector<Sphere> spheres;
  for (int i = 0; i < n; ++i) {
    const Vec3 c = offset + Vec3(u(rng), u(rng), u(rng));
    const double r = size(rng);
    switch ((first_kind + i) % 6) {
      case 0: spheres.push_back(test::add_sphere(s, c, r, m)); break;
      case 1: boxes.push_back(test::add_box(s, c - Vec3(r, 0.5 * r, r), c + Vec3(r, 0.7 * r, 0.3 * r), m)); break;
      case 2:
        test::add_triangle(s, c, c + Vec3(r, 0, 0.3 * r), c + Vec3(0.2 * r, r, unit(rng) * r), m);
        break;
      case 3:
        test::add_object(s, Cylinder{c, c + Vec3(unit(rng), unit(rng), unit(rng)) * r, 0.3 * r, i % 4 == 0}, m);
        break;
      case 4: test::add_object(s, Cone{c, 0.5 * r, c + Vec3(0, r, unit(rng) * r), 0.1 * r, false}, m); break;
      default:
        test::add_box(s, Vec3(-r), Vec3(r), m);
        test::last_object(s).transform =
            glm::translate(Mat4(1.0), c) *
            glm::rotate(Mat4(1.0), 3 * unit(rng), glm::normalize(Vec3(unit(rng), 1, unit(rng))));
        break;
    }
  }
  for (int i = 0; i < 3; ++i) test::add_point_light(s, offset + Vec3(u(rng), u(rng), u(rng)));
  if (!boxes.empty()) {
    test::add_point_light(s, 0.5 * (boxes[0].min + boxes[0].max));
    if (boxes.size() > 1) test::add_point_light(s, boxes[1].max);
  }
  if (!spheres.empty()) test::add_point_light(s, spheres[0].center + Vec3(spheres[0].radius, 0, 0));
  test::add_point_light(s, offset + Vec3(300, 200, -100));
  test::add_directional_light(s, Vec3(unit(rng), -1, unit(rng)));
  test::add_directional_light(s, Vec3(0, 0, -1));
  s.camera.position = offset + Vec3(0, 2, 12);
  s.camera.look_at = offset;
  s.output = {32, 24, 1};
  return s;
}

// occluded() with the light's cells and without, for the shadow ray from P toward the light as
// shading makes it (t in (ε, d − ε), L = (c − P) / d; for a directional light, t in (ε, ∞));
// counts each outcome.
struct Tally {
  int occluded = 0, lit = 0;
};
void expect_same_answer(const RenderPlan& plan, const LightPlan& light, const LightBuffer& cells, const Vec3& P,
                        const ShadowOrigin& origin, Tally& tally, const char* what) {
  Ray ray{P, light.to_light};
  double t_max = std::numeric_limits<double>::infinity();
  if (light.type == LightType::point) {
    const Vec3 to_light = light.position - P;
    const double d = glm::length(to_light);
    if (!(d > 0)) return;
    ray.direction = to_light / d;
    t_max = d - plan.epsilon;
  }
  const bool walk = occluded(plan, ray, plan.epsilon, t_max, origin);
  const bool buffered = occluded(plan, ray, plan.epsilon, t_max, origin, nullptr, &cells);
  ASSERT_EQ(buffered, walk) << what << ": P = (" << P.x << ", " << P.y << ", " << P.z << "), light at ("
                            << light.position.x << ", " << light.position.y << ", " << light.position.z << ")";
  ++(walk ? tally.occluded : tally.lit);
}

// expect_same_answer for 400 free points anywhere around `offset`, and for the shadow rays that
// leave 400 surface points (hit by rays from the camera's side) as shading sends them.
void expect_free_and_surface_points_answer(const RenderPlan& plan, const LightPlan& light, const Vec3& offset,
                                           std::mt19937_64& rng, Tally& tally) {
  std::uniform_real_distribution<double> u(-6, 6), unit(-1, 1);
  for (int i = 0; i < 400; ++i)
    expect_same_answer(plan, light, light.cells, offset + Vec3(u(rng), u(rng), u(rng)), {}, tally, "free point");
  for (int i = 0; i < 400; ++i) {
    const Ray probe{offset + Vec3(u(rng), u(rng), 12), glm::normalize(Vec3(unit(rng), unit(rng), -1.5))};
    const Hit hit = closest_hit(plan, probe, plan.epsilon);
    if (!hit.found()) continue;
    const Surface surface = surface_at(plan, probe, hit);
    const Vec3 L = light.type == LightType::point ? glm::normalize(light.position - surface.point) : light.to_light;
    expect_same_answer(plan, light, light.cells, surface.point, shadow_origin(hit, surface, L), tally, "surface point");
  }
}

TEST(LightBuffer, ShadowRaysAnswerAsTheTreeWalk) {
  Tally tally;
  std::size_t listed = 0, cells_seen = 0, leaves_seen = 0;
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    const Vec3 offset = seed % 3 == 0 ? Vec3(1e5, -2e5, 3e5) : Vec3(0);
    const Scene s = random_scene(seed, 24 + static_cast<int>(seed) * 8, offset);
    const RenderPlan plan = compile(s, s.output);
    std::mt19937_64 rng(seed * 7919);
    std::uniform_real_distribution<double> unit(-1, 1);
    for (const LightPlan& light : plan.lights) {
      ASSERT_FALSE(light.cells.empty()) << "seed " << seed << ": a shadow-casting point light without cells";
      expect_free_and_surface_points_answer(plan, light, offset, rng, tally);
      // Points on the lines from the light through the corners of every leaf's box, beyond it:
      // rays that graze the boxes' edges.
      for (const BvhNode& n : plan.bvh.nodes) {
        if (n.count <= 0) continue;
        for (int k = 0; k < 8; ++k) {
          const Vec3 corner(k & 1 ? n.hi.x : n.lo.x, k & 2 ? n.hi.y : n.lo.y, k & 4 ? n.hi.z : n.lo.z);
          const Vec3 P = light.type == LightType::point
                             ? light.position + (1.5 + 0.5 * unit(rng)) * (corner - light.position)
                             : corner - (0.5 + 8 * (unit(rng) + 1)) * light.to_light;
          expect_same_answer(plan, light, light.cells, P, {}, tally, "past a leaf's corner");
        }
      }
      // Points beyond the cells' reach (10³ scene sizes): their rays walk the whole tree.
      for (int i = 0; i < 50; ++i) {
        const Vec3 far = offset + 1e6 * plan.scene_size * glm::normalize(Vec3(unit(rng), unit(rng), unit(rng)));
        const Ray ray{far, light.type == LightType::point ? glm::normalize(light.position - far) : light.to_light};
        const auto walked = light.cells.subtrees_for(ray, light.type == LightType::point
                                                              ? glm::length(light.position - far) - plan.epsilon
                                                              : std::numeric_limits<double>::infinity());
        ASSERT_TRUE(walked.size() == 1 && walked[0] == 0) << "a ray from beyond the reach must walk the tree";
        expect_same_answer(plan, light, light.cells, far, {}, tally, "from far away");
      }
      for (std::size_t c = 0; c < light.cells.cells(); ++c) listed += light.cells.subtrees_of(c).size();
      cells_seen += light.cells.cells();
    }
    for (const BvhNode& n : plan.bvh.nodes) leaves_seen += n.count > 0;
  }
  // Both answers occur often, and the cells list far fewer subtrees than the tree has leaves
  // (else the comparison proves little and the buffer saves nothing).
  EXPECT_GT(tally.occluded, 5000);
  EXPECT_GT(tally.lit, 5000);
  EXPECT_LT(static_cast<double>(listed) / static_cast<double>(cells_seen), 3.0);
  EXPECT_GT(leaves_seen / 12, 10u);
}

// A tree of one leaf (an object alone beside the floor plane) has cells too: most of its shadow
// rays look up an empty cell and are answered there, without the slab test of the leaf's box.
// Answers as the walk, for every bounded kind alone.
TEST(LightBuffer, ATreeOfOneLeafHasCellsThatAnswerAsTheWalk) {
  Tally tally;
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    const Vec3 offset = seed > 6 ? Vec3(-2e5, 1e5, 4e5) : Vec3(0);
    const Scene s = random_scene(seed, 1, offset, static_cast<int>(seed % 6));
    const RenderPlan plan = compile(s, s.output);
    ASSERT_EQ(plan.bvh.nodes.size(), 1u) << "seed " << seed;
    std::mt19937_64 rng(seed * 104729);
    for (const LightPlan& light : plan.lights) {
      ASSERT_FALSE(light.cells.empty()) << "seed " << seed << ": a one-leaf tree's light without cells";
      expect_free_and_surface_points_answer(plan, light, offset, rng, tally);
    }
  }
  EXPECT_GT(tally.occluded, 500);
  EXPECT_GT(tally.lit, 5000);
}

// A shadow ray whose cell lists nothing is answered where the cell is looked up: a hint left by
// an occluded ray (the place of an occluder in this tree) cannot block it, and is forgotten, as
// the walk forgets it where a ray is lit. Answers as the whole tree's walk (the floor plane,
// which no cell lists, still shadows what lies under it).
TEST(LightBuffer, AnEmptyCellAnswersAtOnceAndForgetsTheHint) {
  const Scene s = random_scene(3, 40, Vec3(0));
  const RenderPlan plan = compile(s, s.output);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-6, 6);
  int forgotten = 0, under_the_plane = 0;
  for (const LightPlan& light : plan.lights) {
    if (light.type != LightType::point || light.cells.empty()) continue;
    const auto shadow_ray = [&](const Vec3& P, double& t_max) {
      const Vec3 to_light = light.position - P;
      t_max = glm::length(to_light) - plan.epsilon;
      return Ray{P, to_light / glm::length(to_light)};
    };
    OccluderHint hint;  // the occluder of some shadow ray
    for (int k = 0; k < 5000 && hint.at.node < 0; ++k) {
      double t_max;
      const Ray ray = shadow_ray(Vec3(u(rng), u(rng), u(rng)), t_max);
      occluded(plan, ray, plan.epsilon, t_max, {}, &hint, &light.cells);
    }
    if (hint.at.node < 0) continue;
    for (int k = 0; k < 3000; ++k) {
      double t_max;
      const Ray ray = shadow_ray(Vec3(u(rng), u(rng), u(rng)), t_max);
      if (!(t_max > 0) || !light.cells.subtrees_for(ray, t_max).empty()) continue;
      OccluderHint h = hint;
      const bool walk = occluded(plan, ray, plan.epsilon, t_max, {});
      ASSERT_EQ(occluded(plan, ray, plan.epsilon, t_max, {}, &h, &light.cells), walk);
      if (walk) {  // by the plane: the hint is neither tried nor changed
        EXPECT_EQ(h.at.node, hint.at.node);
        ++under_the_plane;
        continue;
      }
      EXPECT_EQ(h.at.node, -1);
      EXPECT_EQ(h.answered, hint.answered);
      ++forgotten;
    }
  }
  EXPECT_GT(forgotten, 100);
  EXPECT_GT(under_the_plane, 10);
}

// Every direction from the light through a point of a leaf's box (its corners, the middles of
// its edges and faces, random points), or every line along a directional light through one,
// looks up a cell that lists a subtree holding that leaf (the leaf, an ancestor, the root).
TEST(LightBuffer, EveryDirectionThroughALeafsBoxListsIt) {
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    const Scene s = random_scene(seed, 60, seed % 2 == 0 ? Vec3(-3e4, 1e4, 7e4) : Vec3(0));
    const RenderPlan plan = compile(s, s.output);
    // The nodes are in depth-first order: node a's subtree is nodes [a, end[a]).
    std::vector<std::size_t> end(plan.bvh.nodes.size());
    for (std::size_t a = plan.bvh.nodes.size(); a-- > 0;) {
      const BvhNode& n = plan.bvh.nodes[a];
      end[a] = n.count > 0 ? a + 1 : end[static_cast<std::size_t>(n.offset)];
    }
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> t01(0, 1);
    for (const LightPlan& light : plan.lights) {
      const LightBuffer& cells = light.cells;
      ASSERT_FALSE(cells.empty());
      for (std::size_t i = 0; i < plan.bvh.nodes.size(); ++i) {
        const BvhNode& n = plan.bvh.nodes[i];
        if (n.count <= 0) continue;
        const Aabb b = n.bounds();
        // Around a point light, the direction from it through q; along a directional light, the
        // lines through q, looked up from points before and beyond it.
        auto expect_listed = [&](const Vec3& q) {
          const Vec3 d = q - light.position;
          if (light.type == LightType::point && d == Vec3(0)) return;
          const double along = 20 * t01(rng) - 10;
          const auto listed = cells.subtrees_of(light.type == LightType::point ? cells.cell_of(d)
                                                                              : cells.cell_at(q + along * light.to_light));
          ASSERT_TRUE(std::any_of(listed.begin(), listed.end(), [&](std::int32_t a) {
            return static_cast<std::size_t>(a) <= i && i < end[static_cast<std::size_t>(a)];
          })) << "seed " << seed << ": leaf " << i << " not under a listed subtree for a direction through its box";
        };
        for (int k = 0; k < 27; ++k) {  // corners, edge and face middles, centre
          const double w[3] = {0.5 * (k % 3), 0.5 * (k / 3 % 3), 0.5 * (k / 9)};
          expect_listed(b.lo + Vec3(w[0], w[1], w[2]) * (b.hi - b.lo));
        }
        for (int k = 0; k < 20; ++k) expect_listed(b.lo + Vec3(t01(rng), t01(rng), t01(rng)) * (b.hi - b.lo));
      }
    }
  }
}

// Boxes whose edges lie, seen from the light, exactly on the boundaries between cells (side 8:
// u = −1 + k/4), and shadow rays from points on the lines through those edges, so that the ray
// grazes the edge and the rounding of its direction decides which side of the boundary it looks
// up: the cells must list the box on both sides.
TEST(LightBuffer, RaysGrazingEdgesOnCellBoundaries) {
  // The light at the origin; on face +x, the edge x = 4, y = 1 is at u = y/x = 0.25 and the
  // edge x = 4, y = −2 at u = −0.5, both boundaries, and the z edges at v = 0.25, −0.5, 0.5.
  // The last box's edge x = 49, y = 12.25 is at u = 0.25 too, but its direction's u, computed
  // as 12.25 · (1/49), rounds below that, into the cell under the boundary.
  ASSERT_LT(12.25 * (1.0 / 49), 0.25);
  const std::vector<Box> boxes{{Vec3(2, 1, 1), Vec3(4, 3, 2)},
                               {Vec3(4, -2, -2), Vec3(6, -1, 2)},
                               {Vec3(-8, 2, -4), Vec3(-4, 4, -1)},  // face −x
                               {Vec3(-1, 8, -2), Vec3(2, 10, 4)},   // face +y
                               {Vec3(1, 12.25, 1), Vec3(49, 20, 2)}};
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> t01(0, 1);
  Tally tally;
  for (const Box& b : boxes) {
    // Each box alone, so that its leaf's box is the box itself.
    Scene s;
    test::add_box(s, b.min, b.max, test::add_material(s, Color(0.8), 0.1, 0.7, 0.0, 1));
    test::add_point_light(s, Vec3(0));
    s.camera.position = Vec3(0, 0, 60);
    s.output = {8, 8, 1};
    const RenderPlan plan = compile(s, s.output, {.light_buffers = false});
    const LightPlan& light = plan.lights[0];
    ASSERT_TRUE(light.cells.empty());
    ASSERT_EQ(plan.bvh.nodes.size(), 1u);
    const LightBuffer cells = LightBuffer::around_point(plan.bvh, light.position, {.side = 8, .scene = plan.scene_size});
    ASSERT_FALSE(cells.empty());
    // Random points of each of the box's 12 edges: the edge's direction must find the box, and
    // shadow rays from points on the lines from the light past them graze the edge.
    for (int e = 0; e < 12; ++e) {
      const int axis = e / 4, ua = (axis + 1) % 3, va = (axis + 2) % 3;
      for (int k = 0; k < 200; ++k) {
        Vec3 q;
        q[axis] = b.min[axis] + t01(rng) * (b.max[axis] - b.min[axis]);
        q[ua] = e & 1 ? b.max[ua] : b.min[ua];
        q[va] = e & 2 ? b.max[va] : b.min[va];
        ASSERT_EQ(cells.subtrees_of(cells.cell_of(q)).size(), 1u)
            << "the box is not listed for the direction of (" << q.x << ", " << q.y << ", " << q.z << ")";
        expect_same_answer(plan, light, cells, (1.2 + t01(rng)) * q, {}, tally, "grazing an edge");
      }
    }
  }
  EXPECT_GT(tally.occluded, 100);
  EXPECT_GT(tally.lit, 100);
}

}  // namespace
}  // namespace phong
