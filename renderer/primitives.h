// Compiled primitives in world space and their ray intersection routines (double precision).
// The scene's objects are compiled into these (render_plan.cpp): similarity-transformed
// spheres stay spheres, axis-aligned boxes under scale+translate stay boxes, everything else
// keeps its inverse transform; triangles and mesh faces are baked into world space.
// Each intersect_* returns true and lowers hit.t only for a hit with t_min < t < hit.t.
#pragma once

#include <glm/mat3x3.hpp>

#include "renderer/ray.h"

namespace phong {

struct Aabb {
  Vec3 lo{std::numeric_limits<double>::infinity()};
  Vec3 hi{-std::numeric_limits<double>::infinity()};

  void grow(const Vec3& p);
  void grow(const Aabb& b);
  Vec3 centroid() const { return (lo + hi) * 0.5; }
  double half_area() const;  // surface area / 2, the SAH cost measure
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

struct TrianglePrim : PrimInfo {
  Vec3 p0{0, 0, 0}, e1{0, 0, 0}, e2{0, 0, 0};         // vertex 0 and the edges p1 − p0, p2 − p0
  Vec3 n0{0, 0, 0}, n1{0, 0, 0}, n2{0, 0, 0};         // unit vertex normals (smooth only)
  bool smooth = false;
};

struct PlanePrim : PrimInfo {
  Vec3 point{0, 0, 0};
  Vec3 normal{0, 0, 0};  // unit
};

bool intersect(const SpherePrim& s, const Ray& ray, double t_min, Hit& hit);
bool intersect(const EllipsoidPrim& e, const Ray& ray, double t_min, Hit& hit);
bool intersect(const BoxPrim& b, const Ray& ray, double t_min, Hit& hit);
bool intersect(const OrientedBoxPrim& b, const Ray& ray, double t_min, Hit& hit);
bool intersect(const TrianglePrim& tri, const Ray& ray, double t_min, Hit& hit);
bool intersect(const PlanePrim& p, const Ray& ray, double t_min, Hit& hit);

// Outward unit normals at a world point on the surface (before face-forwarding).
Vec3 normal_at(const SpherePrim& s, const Vec3& p);
Vec3 normal_at(const EllipsoidPrim& e, const Vec3& p);
Vec3 normal_at(const BoxPrim& b, int face);  // face: Hit::face
Vec3 normal_at(const OrientedBoxPrim& b, int face);
// Smooth: normalised barycentric interpolation of the vertex normals; flat: the face normal.
Vec3 normal_at(const TrianglePrim& tri, double u, double v);
Vec3 geometric_normal(const TrianglePrim& tri);

Aabb bounds_of(const SpherePrim& s);
Aabb bounds_of(const BoxPrim& b);
Aabb bounds_of(const TrianglePrim& tri);
// World bounds of the object-space box [lo, hi] under to_world (its eight corners).
Aabb transformed_bounds(const Mat4& to_world, const Vec3& lo, const Vec3& hi);

}  // namespace phong
