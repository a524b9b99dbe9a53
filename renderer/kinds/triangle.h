// The triangle kind: lone triangles and mesh faces, baked into world space. A triangle holds
// indices into its store's vertex arrays (a mesh's shared vertices are stored once) and its
// owner's (its mesh's, or the lone triangle's own); like every bounded kind's, the array is in
// BVH leaf order once compiled, so a leaf's triangles sit side by side in memory. A mesh's
// vertex normals stay in its object space (smooth_normal maps the blend). Flat.
#pragma once

#include <cstdint>
#include <span>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>

#include "renderer/kinds/common.h"
#include "renderer/lanes.h"
#include "scene/huge_pages.h"
#include "scene/vector_math.h"

namespace phong {

// How the shading normal of an owner's triangles is made (TriangleOwner::normal_matrix).
inline constexpr std::int32_t kFlatTriangle = -1;  // the face normal
inline constexpr std::int32_t kUntransformedNormals = 0;  // smooth, object space is world space

// A triangle as the shading reads it (16 bytes): its corners are indices into the store's
// vertex arrays (KindStore<TrianglePrim>::vertices, world space, and ::vertex_normals, the
// mesh's object space, read when smooth). What the intersection test reads is a TriangleGeom,
// made from the corners. Its material, object and shading normal are its owner's.
struct TrianglePrim {
  static constexpr bool kBounded = true;
  static constexpr ShadowRule kShadowRule = ShadowRule::flat;
  std::int32_t corner[3] = {0, 0, 0};
  std::int32_t owner = 0;  // index in the store's owners
};
static_assert(sizeof(TrianglePrim) == 16, "TrianglePrim is read per hit and stored per triangle: keep it small");

// What triangles of one object share: material and object, and how the shading normal is made:
// kFlatTriangle, or smooth, with the index in the store's normal_matrices of the matrix that
// maps the blend of the corners' object-space normals to world space (kUntransformedNormals:
// the identity, which is never multiplied; see smooth_normal). A mesh has up to two owners, its
// flat and its smooth triangles'; a lone triangle has its own.
struct TriangleOwner {
  PrimInfo info;
  std::int32_t normal_matrix = kFlatTriangle;
};

// Vertex 0 and the edges p1 − p0, p2 − p0 (72 bytes).
struct TriangleGeom {
  Vec3 p0{0, 0, 0}, e1{0, 0, 0}, e2{0, 0, 0};
};

template <>
struct KindStore<TrianglePrim> {
  std::vector<TrianglePrim> prims;
  // World-space corners of the triangles (each mesh's vertices once, a lone triangle's three),
  // and beside them the mesh's unit vertex normals as the scene gives them, in the mesh's
  // object space (zero for vertices without one).
  std::vector<Vec3> vertices;
  std::vector<Vec3> vertex_normals;
  // The normal matrices of the smooth triangles (TrianglePrim::normal_matrix): entry
  // kUntransformedNormals is the identity, for every mesh whose transform's linear part is
  // exactly the identity (applied as nothing); then one (A⁻¹)ᵀ per other mesh with normals.
  std::vector<glm::dmat3> normal_matrices{glm::dmat3(1.0)};
  // In object order, one or two per object that kept a triangle: kept once a mesh instead of
  // once a triangle (12 bytes a triangle: 16 MB at 1.3 M).
  std::vector<TriangleOwner> owners;
  // While compiling: the lone triangles, which go before every mesh's (the triangle order the
  // BVH is built on, and so the tree, is lone triangles in object order, then meshes in object
  // order).
  std::vector<TrianglePrim> lone;
};
using TriangleStore = KindStore<TrianglePrim>;

// Möller–Trumbore with inclusive edge tests, so a ray through a shared edge hits both
// neighbours rather than neither: whether the ray o + t·d (each component a T: double, or
// Lanes4 for four rays at once, renderer/lanes.h) meets the triangle at t in (t_min, t_hit),
// with its t and barycentrics (u, v) where it does. Written once for both: each lane does the
// double's operations (glm's cross and dot, in their order), so it gets the bits a lone ray gets.
// A T of one ray returns as soon as it misses; lanes go on while any may hit.
template <class T>
[[gnu::always_inline]] inline MaskOf<T> triangle_hits(const TriangleGeom& tri, const T (&o)[3], const T (&d)[3],
                                                      T t_min, T t_hit, T& t, T& u, T& v) {
  const Vec3 &e1 = tri.e1, &e2 = tri.e2;
  const T p[3] = {d[1] * e2.z - e2.y * d[2], d[2] * e2.x - e2.z * d[0], d[0] * e2.y - e2.x * d[1]};  // d × e2
  const T det = (e1.x * p[0] + e1.y * p[1]) + e1.z * p[2];
  MaskOf<T> ok = det != 0.0;  // 0: parallel to the triangle's plane
  if (none_of(ok)) return ok;
  const T inv_det = 1.0 / det;
  const T s[3] = {o[0] - tri.p0.x, o[1] - tri.p0.y, o[2] - tri.p0.z};
  u = ((s[0] * p[0] + s[1] * p[1]) + s[2] * p[2]) * inv_det;
  ok = ok & lanes_not((u < 0.0) | (u > 1.0));
  if (none_of(ok)) return ok;
  const T q[3] = {s[1] * e1.z - e1.y * s[2], s[2] * e1.x - e1.z * s[0], s[0] * e1.y - e1.x * s[1]};  // s × e1
  v = ((d[0] * q[0] + d[1] * q[1]) + d[2] * q[2]) * inv_det;
  ok = ok & lanes_not((v < 0.0) | (u + v > 1.0));
  if (none_of(ok)) return ok;
  t = ((e2.x * q[0] + e2.y * q[1]) + e2.z * q[2]) * inv_det;
  return ok & (t > t_min) & (t < t_hit);
}

// triangle_hits for one ray, into `hit` where it hits. Inline, for the traversal.
inline bool intersect(const TriangleGeom& tri, const Ray& ray, double t_min, Hit& hit) {
  const double o[3] = {ray.origin.x, ray.origin.y, ray.origin.z};
  const double d[3] = {ray.direction.x, ray.direction.y, ray.direction.z};
  double t = 0, u = 0, v = 0;
  if (!triangle_hits(tri, o, d, t_min, hit.t, t, u, v)) return false;
  hit.t = t;
  hit.u = u;
  hit.v = v;
  return true;
}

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

Aabb bounds_of(const TriangleGeom& tri);

// The triangle's vertex 0 and edges, computed from its corners.
inline TriangleGeom geometry_of(const TriangleStore& s, std::span<const std::int32_t, 3> corner) {
  const Vec3& p0 = s.vertices[static_cast<std::size_t>(corner[0])];
  return {p0, s.vertices[static_cast<std::size_t>(corner[1])] - p0, s.vertices[static_cast<std::size_t>(corner[2])] - p0};
}
inline TriangleGeom geometry_of(const TriangleStore& s, const TrianglePrim& t) { return geometry_of(s, t.corner); }

// ---- the per-item routines, on the store -------------------------------------------------------

// The per-triangle and per-vertex arrays are big for big meshes (1.3 M triangles: 21 MB of
// TrianglePrim, 16 MB each of vertices and normals): reserved once and advised as huge pages
// before anything is written (scene/huge_pages.h).
inline void reserve(TriangleStore& s, const Budget& b) {
  reserve_huge(s.prims, b.triangles);
  reserve_huge(s.vertices, b.vertices);
  reserve_huge(s.vertex_normals, b.vertices);
}
inline void finish(TriangleStore& s) {
  s.prims.insert(s.prims.begin(), s.lone.begin(), s.lone.end());
  s.lone = std::vector<TrianglePrim>();
}
// Triangle `index`'s material and object: its owner's.
inline const PrimInfo& info_item(const TriangleStore& s, int index) {
  return s.owners[s.prims[static_cast<std::size_t>(index)].owner].info;
}
inline bool intersect_item(const TriangleStore& s, int index, const Ray& ray, double t_min, Hit& hit) {
  return intersect(geometry_of(s, s.prims[static_cast<std::size_t>(index)]), ray, t_min, hit);
}
inline Aabb bounds_item(const TriangleStore& s, int index) {
  return bounds_of(geometry_of(s, s.prims[static_cast<std::size_t>(index)]));
}
Normals normals_item(const TriangleStore& s, int index, const Vec3& point, const Hit& hit);

// ---- compile -----------------------------------------------------------------------------------

inline Budget budget_of(const Triangle&) { return {.bounded = 1, .triangles = 1, .vertices = 3}; }
inline Budget budget_of(const Mesh& m) {
  return {.bounded = m.indices.size(), .triangles = m.indices.size(), .vertices = m.positions.size()};
}

// The triangle with corners c0, c1, c2 of s.vertices, or false if it has zero area.
bool make_triangle(const TriangleStore& s, std::int32_t c0, std::int32_t c1, std::int32_t c2, TrianglePrim& t);

void compile_triangle(const Triangle& t, const Object& object, int id, TriangleStore& s);
void compile_mesh(const Mesh& m, const Object& object, int id, TriangleStore& s);

template <class Stores>
void compile(const Triangle& t, const Object& object, int id, Stores& stores) {
  compile_triangle(t, object, id, std::get<TriangleStore>(stores));
}
template <class Stores>
void compile(const Mesh& m, const Object& object, int id, Stores& stores) {
  compile_mesh(m, object, id, std::get<TriangleStore>(stores));
}

}  // namespace phong
