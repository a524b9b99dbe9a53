// Triangulation of the OBJ loader's polygons (internal to phong_scene).
#pragma once

#include <cstddef>
#include <vector>

#include <glm/vec3.hpp>

#include "scene/scene.h"

namespace phong::obj_detail {

// Ear clipping of one polygon (corners are indices into positions) in the plane of its Newell
// normal. Always emits exactly n − 2 triangles; where no ear exists (a self-intersecting or
// degenerate polygon) it clips the next corner anyway. A convex polygon becomes the fan from
// corner 0, because the search for an ear starts at corner 1.
//
// Ear clipping costs O(n²) per clip where no ear exists, O(n³) in all: one degenerate face of
// 10^4 corners ("f 1 2 3 1 2 3 …", a hand-made fuzz input) took hours. So polygons of more
// than kSmallPolygon corners draw their work from `budget`, shared by the whole file and far
// beyond what real files need; once it is spent, such polygons become the fan from their
// first remaining corner. Smaller polygons cost at most kSmallPolygon³ steps each and are
// always ear-clipped, so real meshes triangulate the same however large they are.
inline constexpr std::size_t kSmallPolygon = 16;
inline constexpr std::size_t kTriangulationBudget = std::size_t{1} << 25;


// A polygon of more than 3 corners (see triangulate).
void triangulate_polygon(const std::vector<int>& corners, const std::vector<Vec3>& positions,
                         std::vector<glm::ivec3>& out, std::size_t& budget);

// Appends the triangles of one polygon to `out`; a triangle, nearly every face of a real file,
// is appended here without a call.
inline void triangulate(const std::vector<int>& corners, const std::vector<Vec3>& positions,
                        std::vector<glm::ivec3>& out, std::size_t& budget) {
  if (corners.size() == 3) {
    out.emplace_back(corners[0], corners[1], corners[2]);
    return;
  }
  triangulate_polygon(corners, positions, out, budget);
}

}  // namespace phong::obj_detail
