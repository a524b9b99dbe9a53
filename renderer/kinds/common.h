// What every compiled kind shares: the per-primitive fields, the shadow rule, the store the
// render plan keeps of each kind, and the default forms of the per-kind routines the one
// dispatch (renderer/kinds.h) calls. A kind file (sphere.h, box.h, …) defines its compiled
// struct(s) with two constants,
//   static constexpr bool kBounded;           // in the BVH (else tested by every ray)
//   static constexpr ShadowRule kShadowRule;  // which hits a shadow ray leaving it may skip
// and the overloads
//   bool intersect(const P&, const Ray&, double t_min, Hit&);  // lowers hit.t on t_min < t < hit.t
//   Vec3 outward(const P&, const Vec3& point, const Hit&);      // unit, before face-forwarding
//   Aabb bounds_of(const P&);                                   // bounded kinds
//   Budget budget_of(const S&);                                 // per scene shape S it compiles
//   void compile(const S&, const Object&, int id, Stores&);     // S → P, into the plan's stores
// A kind whose routines need more than its own struct (triangles read shared vertex arrays)
// specialises KindStore and overloads the *_item forms below on its store.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <tuple>
#include <vector>

#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>

#include "renderer/ray.h"
#include "scene/aabb.h"
#include "scene/scene.h"

namespace phong {

struct PrimInfo {
  int material = 0;
  int object = 0;  // index in Scene::objects, for the id layer
};

// The self-hits a shadow ray leaving a primitive may skip outright (exact at every scale,
// where a distance tolerance alone fails at grazing angles, docs/model.md):
//   flat:   a plane, a triangle, a disc: a ray leaving it can never meet it again;
//   convex: the surface bounds a convex solid: a ray leaving outwards (outward·L > 0) cannot
//           meet it again; one leaving inwards must test it (it may meet the far side).
enum class ShadowRule : unsigned char { flat, convex };

// The outward normal (for the shadow rule) and the one the shading uses (interpolated on
// smooth triangles, else the same), both unit and before face-forwarding.
struct Normals {
  Vec3 outward{0, 0, 1};
  Vec3 shading{0, 0, 1};
};

// What one scene object adds to the plan, counted before anything is compiled: the bounded
// primitives (BVH items), and the triangles and triangle vertices (reserved up front).
struct Budget {
  std::size_t bounded = 0;
  std::size_t triangles = 0;
  std::size_t vertices = 0;
  Budget& operator+=(const Budget& b) {
    bounded += b.bounded;
    triangles += b.triangles;
    vertices += b.vertices;
    return *this;
  }
};

// What the render plan holds of kind P: its array, in compile order. Specialised by kinds
// with shared data (renderer/kinds/triangle.h).
template <class P>
struct KindStore {
  std::vector<P> prims;
};

// The material and object of primitive `index` of a kind whose primitives carry their own
// (PrimInfo); triangles keep theirs per mesh (renderer/kinds/triangle.h).
template <class P>
const PrimInfo& info_item(const KindStore<P>& s, int index) {
  return s.prims[static_cast<std::size_t>(index)];
}

// The array of kind P in a tuple of stores (RenderPlan::stores, or the one compile fills).
template <class P, class Stores>
auto& prims_of(Stores& stores) {
  return std::get<KindStore<P>>(stores).prims;
}

// ---- the default per-item routines (a kind with its own store overloads them) ----------------

template <class P>
void reserve(KindStore<P>&, const Budget&) {}
template <class P>
void finish(KindStore<P>&) {}
template <class P>
bool intersect_item(const KindStore<P>& s, int index, const Ray& ray, double t_min, Hit& hit) {
  return intersect(s.prims[static_cast<std::size_t>(index)], ray, t_min, hit);
}
template <class P>
Aabb bounds_item(const KindStore<P>& s, int index) {
  return bounds_of(s.prims[static_cast<std::size_t>(index)]);
}
template <class P>
Normals normals_item(const KindStore<P>& s, int index, const Vec3& point, const Hit& hit) {
  const Vec3 n = outward(s.prims[static_cast<std::size_t>(index)], point, hit);
  return {n, n};
}

// ---- helpers of several kinds -----------------------------------------------------------------

inline bool accept(double t, double t_min, const Hit& hit) { return t > t_min && t < hit.t; }

inline glm::dmat3 linear_part(const Mat4& m) { return glm::dmat3(m); }

inline Vec3 transform_point(const Mat4& m, const Vec3& p) { return Vec3(m * glm::dvec4(p, 1.0)); }

// True if the linear part is s·Q with Q orthogonal (rotation/reflection and uniform scale),
// which maps a sphere to a sphere of radius s·r.
bool is_similarity(const glm::dmat3& a, double& s);
bool is_diagonal(const glm::dmat3& a);

// The ray in object space, with unit direction; `scale` maps object t back to world t.
Ray to_object(const Mat4& world_to_object, const Ray& ray, double& scale);

// World bounds of the object-space box [lo, hi] under to_world (its eight corners).
Aabb transformed_bounds(const Mat4& to_world, const Vec3& lo, const Vec3& hi);

}  // namespace phong
