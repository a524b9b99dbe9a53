// Closest-hit and any-hit queries: the BVH for bounded primitives, a loop for planes.
#include "renderer/trace.h"

#include <glm/geometric.hpp>

namespace phong {

namespace {

// `item` is the BVH item (the position in bvh_prims), or -1 for a primitive outside the BVH.
bool intersect_ref(const RenderPlan& plan, const PrimRef& ref, std::int32_t item, const Ray& ray, double t_min,
                   Hit& hit) {
  const auto i = static_cast<std::size_t>(ref.index);
  bool found = false;
  switch (ref.kind) {
    case PrimKind::sphere: found = intersect(plan.spheres[i], ray, t_min, hit); break;
    case PrimKind::ellipsoid: found = intersect(plan.ellipsoids[i], ray, t_min, hit); break;
    case PrimKind::box: found = intersect(plan.boxes[i], ray, t_min, hit); break;
    case PrimKind::oriented_box: found = intersect(plan.oriented_boxes[i], ray, t_min, hit); break;
    case PrimKind::triangle:
      found = intersect(plan.triangle_geometry[static_cast<std::size_t>(item)], ray, t_min, hit);
      break;
    case PrimKind::plane: found = intersect(plan.planes[i], ray, t_min, hit); break;
  }
  if (found) {
    hit.kind = ref.kind;
    hit.prim = ref.index;
  }
  return found;
}

}  // namespace

Hit closest_hit(const RenderPlan& plan, const Ray& ray, double t_min) {
  Hit hit;
  traverse<false>(plan.bvh, ray, t_min, hit.t, [&](std::int32_t item, double& t_max) {
    if (!intersect_ref(plan, plan.bvh_prims[static_cast<std::size_t>(item)], item, ray, t_min, hit)) return false;
    t_max = hit.t;
    return true;
  });
  for (std::size_t i = 0; i < plan.planes.size(); ++i)
    intersect_ref(plan, {PrimKind::plane, static_cast<int>(i)}, -1, ray, t_min, hit);
  return hit;
}

bool occluded(const RenderPlan& plan, const Ray& ray, double t_min, double t_max, const ShadowOrigin& origin) {
  auto blocks = [&](const PrimRef& ref, std::int32_t item) {
    if (origin.skip && ref.kind == origin.kind && ref.index == origin.prim) return false;
    Hit hit;
    hit.t = t_max;
    return intersect_ref(plan, ref, item, ray, t_min, hit);
  };
  for (std::size_t i = 0; i < plan.planes.size(); ++i)
    if (blocks({PrimKind::plane, static_cast<int>(i)}, -1)) return true;
  return traverse<true>(plan.bvh, ray, t_min, t_max, [&](std::int32_t item, double&) {
    return blocks(plan.bvh_prims[static_cast<std::size_t>(item)], item);
  });
}

Surface surface_at(const RenderPlan& plan, const Ray& ray, const Hit& hit) {
  Surface s;
  s.point = ray.origin + hit.t * ray.direction;
  const auto i = static_cast<std::size_t>(hit.prim);
  Vec3 shading{0, 0, 1};
  auto take = [&](const PrimInfo& info, const Vec3& outward, const Vec3& shading_normal) {
    s.material = info.material;
    s.object = info.object;
    s.outward = outward;
    shading = shading_normal;
  };
  switch (hit.kind) {
    case PrimKind::sphere: {
      const Vec3 n = normal_at(plan.spheres[i], s.point);
      take(plan.spheres[i], n, n);
      break;
    }
    case PrimKind::ellipsoid: {
      const Vec3 n = normal_at(plan.ellipsoids[i], s.point);
      take(plan.ellipsoids[i], n, n);
      break;
    }
    case PrimKind::box: {
      const Vec3 n = normal_at(plan.boxes[i], hit.face);
      take(plan.boxes[i], n, n);
      break;
    }
    case PrimKind::oriented_box: {
      const Vec3 n = normal_at(plan.oriented_boxes[i], hit.face);
      take(plan.oriented_boxes[i], n, n);
      break;
    }
    case PrimKind::triangle: {
      const TrianglePrim& t = plan.triangles[i];
      const TriangleGeom g = geometry_of(plan, t);
      const Vec3 face = geometric_normal(g);
      if (t.normal_matrix != kFlatTriangle) {
        const Vec3 n[3] = {plan.vertex_normals[static_cast<std::size_t>(t.corner[0])],
                           plan.vertex_normals[static_cast<std::size_t>(t.corner[1])],
                           plan.vertex_normals[static_cast<std::size_t>(t.corner[2])]};
        const glm::dmat3* to_world = t.normal_matrix == kUntransformedNormals
                                         ? nullptr
                                         : &plan.normal_matrices[static_cast<std::size_t>(t.normal_matrix)];
        take(t, face, smooth_normal(g, n, hit.u, hit.v, to_world));
      } else {
        take(t, face, face);
      }
      break;
    }
    case PrimKind::plane: take(plan.planes[i], plan.planes[i].normal, plan.planes[i].normal); break;
  }
  // Face-forward against the ray, as POV-Ray does (also for interpolated normals).
  s.normal = glm::dot(shading, ray.direction) > 0 ? -shading : shading;
  return s;
}

}  // namespace phong
