// Rays and the minimal hit record of the first intersection phase: which primitive, how far.
// Point, normal and material are computed once, for the closest hit only (see trace.h).
#pragma once

#include <limits>

#include "scene/scene.h"

namespace phong {

struct Ray {
  Vec3 origin{0, 0, 0};
  Vec3 direction{0, 0, -1};  // unit length
};

// What kind of compiled primitive a hit refers to. Meshes and triangles are compiled into one
// triangle array; transformed spheres and boxes keep their own arrays.
enum class PrimKind : unsigned char { sphere, ellipsoid, box, oriented_box, triangle, plane };

struct Hit {
  double t = std::numeric_limits<double>::infinity();
  PrimKind kind = PrimKind::sphere;
  int prim = -1;     // index in the array of that kind; -1: no hit
  double u = 0, v = 0;  // triangles: barycentric coordinates of vertices 1 and 2
  int face = 0;         // boxes: axis·2 + 1 for the max side, 0 for the min side

  bool found() const { return prim >= 0; }
};

}  // namespace phong
