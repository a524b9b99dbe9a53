// MeshBuilder::finish (obj_mesh_builder.h): the one normal repair of mesh_normals.h.
#include "scene/obj_mesh_builder.h"


#include "scene/mesh_normals.h"

namespace phong::obj_detail {

void MeshBuilder::finish() { repair_normals(mesh_); }

}  // namespace phong::obj_detail
