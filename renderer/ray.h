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

// What kind of compiled primitive a hit refers to: the position of its type in the renderer's
// one list of kinds (renderer/kinds.h: Kinds, kind_of<P>). It has no named values on purpose:
// code reaches a kind's routines through visit_kind, never through a switch of its own.
enum class PrimKind : unsigned char {};

struct Hit {
  double t = std::numeric_limits<double>::infinity();
  PrimKind kind{};
  int prim = -1;     // index in the array of that kind; -1: no hit
  double u = 0, v = 0;  // triangles: barycentric coordinates of vertices 1 and 2
  int face = 0;         // boxes: axis·2 + 1 for the max side, 0 for the min side; round kinds:
                        // kLateral, kBaseCap or kTopCap (renderer/kinds/round.h)

  bool found() const { return prim >= 0; }
};

}  // namespace phong
