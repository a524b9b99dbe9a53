#include "renderer/kinds/triangle.h"

namespace phong {

Vec3 geometric_normal(const TriangleGeom& tri) { return glm::normalize(glm::cross(tri.e1, tri.e2)); }

Vec3 smooth_normal(const TriangleGeom& tri, const Vec3 (&n)[3], double u, double v, const glm::dmat3* to_world) {
  const Vec3 sum = (1 - u - v) * n[0] + u * n[1] + v * n[2];
  const double len = glm::length(sum);
  if (!(len > 0)) return geometric_normal(tri);
  const Vec3 s = sum / len;  // ŝ, in object space
  if (to_world == nullptr) return s;
  // M is invertible and ŝ a unit vector, so M·ŝ is never zero.
  return glm::normalize(*to_world * s);
}

Aabb bounds_of(const TriangleGeom& tri) {
  Aabb b;
  b.grow(tri.p0);
  b.grow(tri.p0 + tri.e1);
  b.grow(tri.p0 + tri.e2);
  return b;
}

Normals normals_item(const TriangleStore& s, int index, const Vec3&, const Hit& hit) {
  const TrianglePrim& t = s.prims[static_cast<std::size_t>(index)];
  const TriangleGeom g = geometry_of(s, t);
  const Vec3 face = geometric_normal(g);
  const std::int32_t matrix = s.owners[static_cast<std::size_t>(t.owner)].normal_matrix;
  if (matrix == kFlatTriangle) return {face, face};
  const Vec3 n[3] = {s.vertex_normals[static_cast<std::size_t>(t.corner[0])],
                     s.vertex_normals[static_cast<std::size_t>(t.corner[1])],
                     s.vertex_normals[static_cast<std::size_t>(t.corner[2])]};
  const glm::dmat3* to_world =
      matrix == kUntransformedNormals ? nullptr : &s.normal_matrices[static_cast<std::size_t>(matrix)];
  return {face, smooth_normal(g, n, hit.u, hit.v, to_world)};
}

bool make_triangle(const TriangleStore& s, std::int32_t c0, std::int32_t c1, std::int32_t c2, TrianglePrim& t) {
  t.corner[0] = c0;
  t.corner[1] = c1;
  t.corner[2] = c2;
  const TriangleGeom g = geometry_of(s, t);
  return glm::dot(glm::cross(g.e1, g.e2), glm::cross(g.e1, g.e2)) != 0;  // zero area: false
}

void compile_triangle(const Triangle& tri, const Object& object, int id, TriangleStore& s) {
  const auto c = static_cast<std::int32_t>(s.vertices.size());
  for (const Vec3& p : tri.vertices) {
    s.vertices.push_back(transform_point(object.transform, p));
    s.vertex_normals.push_back(Vec3(0.0));  // lone triangles have none
  }
  TrianglePrim t;
  if (!make_triangle(s, c, c + 1, c + 2, t)) return;
  t.owner = static_cast<std::int32_t>(s.owners.size());
  s.owners.push_back({.info = {object.material, id}});  // flat
  s.lone.push_back(t);
}

void compile_mesh(const Mesh& m, const Object& object, int id, TriangleStore& s) {
  const auto base = static_cast<std::int32_t>(s.vertices.size());
  for (const Vec3& p : m.positions) s.vertices.push_back(transform_point(object.transform, p));
  // The normals stay in object space: the shading blends them there and maps the blend
  // (smooth_normal), as POV-Ray does. Mapping each normal to world space first would blend
  // different directions with different weights whenever A is not a similarity.
  std::int32_t smooth_matrix = kUntransformedNormals;
  if (m.normals.empty()) {
    s.vertex_normals.resize(s.vertices.size(), Vec3(0.0));
  } else {
    s.vertex_normals.insert(s.vertex_normals.end(), m.normals.begin(), m.normals.end());
    const glm::dmat3 a = linear_part(object.transform);
    if (a != glm::dmat3(1.0)) {
      smooth_matrix = static_cast<std::int32_t>(s.normal_matrices.size());
      s.normal_matrices.push_back(normal_matrix(a));
    }
  }
  // The mesh's flat and smooth owners, made at their first triangle. A triangle is smooth where
  // the mesh has normals and its corners' differ (as POV-Ray's mesh2 decides, on the object's
  // own data), flat where they are equal.
  std::int32_t owners[2] = {-1, -1};
  for (const glm::ivec3& f : m.indices) {
    TrianglePrim t;
    if (!make_triangle(s, base + f.x, base + f.y, base + f.z, t)) continue;
    const Vec3 &n0 = s.vertex_normals[static_cast<std::size_t>(t.corner[0])],
               &n1 = s.vertex_normals[static_cast<std::size_t>(t.corner[1])],
               &n2 = s.vertex_normals[static_cast<std::size_t>(t.corner[2])];
    const bool smooth = !m.normals.empty() && !(n0 == n1 && n1 == n2);
    std::int32_t& owner = owners[smooth];
    if (owner < 0) {
      owner = static_cast<std::int32_t>(s.owners.size());
      s.owners.push_back({.info = {object.material, id}, .normal_matrix = smooth ? smooth_matrix : kFlatTriangle});
    }
    t.owner = owner;
    s.prims.push_back(t);
  }
}

}  // namespace phong
