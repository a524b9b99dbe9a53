// The exporter's table of object kinds (kinds.cpp): for every kind of scene.h's Shape, its world
// bounds, its distance lower bound, its POV-Ray shape, the checks that decide whether POV-Ray can
// take it, and its lines of the fidelity report. Each is one std::visit over the Shape, so a kind
// without its row in the table does not compile. object_bounds and distance_lower_bound, also
// rows of the table, are declared in pov_model.h. Internal to povexport.
#pragma once

#include <functional>
#include <optional>
#include <string>

#include "povexport/pov_model.h"

namespace phong::pov {

// A kind's POV-Ray shape, in the coordinates of `frame`: object coordinates = frame × the
// written ones. A frame is a permutation of the axes times a power of two, so composing it with
// the object's matrix (pov_matrix) is exact; kinds use it where POV-Ray's own arithmetic would
// change the shape written in object coordinates (see the cylinder, cone and disc rows).
struct ConvertedShape {
  PovShape shape;
  std::optional<Mat4> frame;
};
ConvertedShape convert_shape(const Object& object, double scale);

// The matrix written for an object: scaled_matrix(transform, scale) × frame, exactly.
Mat4 pov_matrix(const Mat4& transform, const std::optional<Mat4>& frame, double scale);

// Whether the object is written at all (a mesh without triangles is invisible in both renderers
// and is not).
bool is_exported(const Object& object);

// Errors of one object that its kind finds (indices out of range, a shape POV-Ray would reject),
// reported as error(where relative to the scene's root, message).
using ErrorSink = std::function<void(const std::string& where, const std::string& message)>;
void check_shape(const Object& object, int index, double scale, const ErrorSink& error);

// The object's lines of the fidelity report, and those of each kind the scene has (once each).
void describe_shape(const Scene& scene, const ScenePlan& plan, int index, Fidelity& fidelity);
void describe_kinds(const Scene& scene, Fidelity& fidelity);

}  // namespace phong::pov
