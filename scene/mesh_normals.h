// The normals a mesh object is shaded with ("shading": "file" | "flat" | "smooth").
#pragma once

#include "scene/scene.h"

namespace phong {

// Replaces the mesh's normals by angle-weighted vertex normals: for every vertex v,
//   N(v) = normalize( Σ_t α_t(v) · n_t )
// over the triangles t that have a corner at v's position (the same coordinates, so split
// vertices of STL, glTF or OBJ files are smoothed across), n_t the unit normal of t
// (cross(b − a, c − a), with the triangle's winding), α_t(v) the angle of t at that corner
// (atan2(|e1 × e2|, e1 · e2), e1, e2 its two edges from the corner). Degenerate triangles
// (zero area) add nothing. A vertex whose sum is zero (only degenerate triangles, or faces
// that cancel) takes the unit normal of its first non-degenerate triangle, or +z if it has
// none (no ray can hit such a triangle). Positions and indices are not changed.
void smooth_normals(Mesh& mesh);

// Makes every normal unit length; a zero (or non-finite) one becomes the normalised,
// area-weighted sum of the normals of the triangles around its vertex (the OBJ loader's
// repair of "vn 0 0 0"), or +z where those are all degenerate.
void repair_normals(Mesh& mesh);

}  // namespace phong
