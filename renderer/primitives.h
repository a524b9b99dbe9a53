// Compiled primitives in world space and their ray intersection routines (double precision).
// The scene's objects are compiled into these (render_plan.cpp): similarity-transformed
// spheres stay spheres, axis-aligned boxes under scale+translate stay boxes, everything else
// keeps its inverse transform; triangles and mesh faces are baked into world space, but a
// mesh's vertex normals stay in its object space (smooth_normal maps the blend).
// Each intersect_* returns true and lowers hit.t only for a hit with t_min < t < hit.t.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>

#include "renderer/ray.h"

namespace phong {

struct Aabb {
  Vec3 lo{std::numeric_limits<double>::infinity()};
  Vec3 hi{-std::numeric_limits<double>::infinity()};

  // Inline: the BVH build calls these once per item per level.
  void grow(const Vec3& p) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  void grow(const Aabb& b) {
    lo = glm::min(lo, b.lo);
    hi = glm::max(hi, b.hi);
  }
  Vec3 centroid() const { return (lo + hi) * 0.5; }
  double half_area() const {  // surface area / 2, the SAH cost measure
    const Vec3 e = glm::max(hi - lo, Vec3(0.0));
    return e.x * e.y + e.y * e.z + e.z * e.x;
  }
};

struct PrimInfo {
  int material = 0;
  int object = 0;  // index in Scene::objects, for the id layer
};

struct SpherePrim : PrimInfo {
  Vec3 center{0, 0, 0};
  double radius = 1;
};

// A sphere under a general affine transform: intersected in object space.
struct EllipsoidPrim : PrimInfo {
  Mat4 world_to_object{1.0};
  glm::dmat3 normal_to_world{1.0};  // inverse transpose of the linear part
  Vec3 center{0, 0, 0};
  double radius = 1;
  Aabb bounds;
};

struct BoxPrim : PrimInfo {
  Vec3 lo{0, 0, 0}, hi{0, 0, 0};
};

// A box under a general affine transform: intersected in object space.
struct OrientedBoxPrim : PrimInfo {
  Mat4 world_to_object{1.0};
  glm::dmat3 normal_to_world{1.0};
  Vec3 lo{0, 0, 0}, hi{0, 0, 0};
  Aabb bounds;
};

// How a triangle's shading normal is made (TrianglePrim::normal_matrix).
inline constexpr std::int32_t kFlatTriangle = -1;  // the face normal
inline constexpr std::int32_t kUntransformedNormals = 0;  // smooth, object space is world space

// A triangle as the shading reads it (24 bytes): its corners are indices into the render
// plan's vertex arrays (RenderPlan::vertices, world space, and ::vertex_normals, the mesh's
// object space, read when smooth), so a mesh's shared vertices are stored once. What the
// intersection test reads is a TriangleGeom, made from the corners (RenderPlan::
// triangle_geometry holds them in BVH leaf order for the traversal).
struct TrianglePrim : PrimInfo {
  std::int32_t corner[3] = {0, 0, 0};
  // kFlatTriangle, or smooth: the index in RenderPlan::normal_matrices of the matrix that maps
  // the blend of the corners' object-space normals to world space (kUntransformedNormals: the
  // identity, which is never multiplied; see smooth_normal).
  std::int32_t normal_matrix = kFlatTriangle;
};
static_assert(sizeof(TrianglePrim) == 24, "TrianglePrim is read per hit and stored per triangle: keep it small");

// Vertex 0 and the edges p1 − p0, p2 − p0 (72 bytes).
struct TriangleGeom {
  Vec3 p0{0, 0, 0}, e1{0, 0, 0}, e2{0, 0, 0};
};

struct PlanePrim : PrimInfo {
  Vec3 point{0, 0, 0};
  Vec3 normal{0, 0, 0};  // unit
};


bool intersect(const EllipsoidPrim& e, const Ray& ray, double t_min, Hit& hit);
bool intersect(const BoxPrim& b, const Ray& ray, double t_min, Hit& hit);
bool intersect(const OrientedBoxPrim& b, const Ray& ray, double t_min, Hit& hit);
// Inline, for the traversal.
inline bool intersect(const TriangleGeom& tri, const Ray& ray, double t_min, Hit& hit) {
  // Möller–Trumbore with inclusive edge tests, so a ray through a shared edge hits both
  // neighbours rather than neither.
  const Vec3 pvec = glm::cross(ray.direction, tri.e2);
  const double det = glm::dot(tri.e1, pvec);
  if (det == 0) return false;  // parallel to the triangle's plane
  const double inv_det = 1.0 / det;
  const Vec3 tvec = ray.origin - tri.p0;
  const double u = glm::dot(tvec, pvec) * inv_det;
  if (u < 0 || u > 1) return false;
  const Vec3 qvec = glm::cross(tvec, tri.e1);
  const double v = glm::dot(ray.direction, qvec) * inv_det;
  if (v < 0 || u + v > 1) return false;
  const double t = glm::dot(tri.e2, qvec) * inv_det;
  if (!(t > t_min && t < hit.t)) return false;
  hit.t = t;
  hit.u = u;
  hit.v = v;
  return true;
}

// Inline, so the traversal loop does not call out for its commonest primitives.
// Roots of |o + t·d − c| = r for unit d, both of them, in ascending order.
inline bool sphere_roots(const Vec3& o, const Vec3& d, const Vec3& c, double r, double& t0, double& t1) {
  const Vec3 f = o - c;
  const double b = -glm::dot(f, d);
  const Vec3 closest = f + b * d;  // from the centre to the ray's closest point
  const double disc = r * r - glm::dot(closest, closest);
  if (disc < 0) return false;
  const double q = b + std::copysign(std::sqrt(disc), b);
  const double cc = glm::dot(f, f) - r * r;
  t0 = q == 0 ? 0 : cc / q;
  t1 = q;
  if (t0 > t1) std::swap(t0, t1);
  return true;
}

inline bool intersect(const SpherePrim& s, const Ray& ray, double t_min, Hit& hit) {
  double t0, t1;
  if (!sphere_roots(ray.origin, ray.direction, s.center, s.radius, t0, t1)) return false;
  if (t0 > t_min && t0 < hit.t) {
    hit.t = t0;
    return true;
  }
  if (t1 > t_min && t1 < hit.t) {
    hit.t = t1;
    return true;
  }
  return false;
}

inline bool intersect(const PlanePrim& p, const Ray& ray, double t_min, Hit& hit) {
  const double denom = glm::dot(ray.direction, p.normal);
  if (denom == 0) return false;  // parallel: no hit, also for a ray lying in the plane
  const double t = glm::dot(p.point - ray.origin, p.normal) / denom;
  if (!(t > t_min && t < hit.t)) return false;
  hit.t = t;
  return true;
}

// Outward unit normals at a world point on the surface (before face-forwarding).
Vec3 normal_at(const SpherePrim& s, const Vec3& p);
Vec3 normal_at(const EllipsoidPrim& e, const Vec3& p);
Vec3 normal_at(const BoxPrim& b, int face);  // face: Hit::face
Vec3 normal_at(const OrientedBoxPrim& b, int face);
Vec3 geometric_normal(const TriangleGeom& tri);
// The shading normal of a smooth mesh triangle at barycentrics (u, v), POV-Ray's mesh2 rule:
// the blend of the corners' object-space unit normals n[0..2] is normalised,
//   ŝ = Σ / |Σ|,  Σ = (1 − u − v)·n[0] + u·n[1] + v·n[2],
// then mapped to world space by the mesh's normal matrix M = (A⁻¹)ᵀ (A the linear part of the
// mesh's transform) and normalised again: normalize(M·ŝ). to_world == nullptr stands for
// A = I (exactly): the result is ŝ itself, which normalize(I·ŝ) equals in exact arithmetic.
// Where the normals cancel (Σ = 0) they define no direction, and tri's (world) face normal
// is used.
Vec3 smooth_normal(const TriangleGeom& tri, const Vec3 (&n)[3], double u, double v, const glm::dmat3* to_world);

Aabb bounds_of(const SpherePrim& s);
Aabb bounds_of(const BoxPrim& b);
Aabb bounds_of(const TriangleGeom& tri);
// World bounds of the object-space box [lo, hi] under to_world (its eight corners).
Aabb transformed_bounds(const Mat4& to_world, const Vec3& lo, const Vec3& hi);

}  // namespace phong
