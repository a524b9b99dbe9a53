// Names of the scene's enumerations, as they are spelled in the JSON format.
#include "scene/scene.h"

namespace phong {

const char* to_string(ObjectKind kind) {
  switch (kind) {
    case ObjectKind::sphere: return "sphere";
    case ObjectKind::plane: return "plane";
    case ObjectKind::box: return "box";
    case ObjectKind::triangle: return "triangle";
    case ObjectKind::mesh: return "mesh";
  }
  return "?";
}

const char* to_string(AttenuationModel model) {
  switch (model) {
    case AttenuationModel::none: return "none";
    case AttenuationModel::inverse_square: return "inverse_square";
    case AttenuationModel::windowed: return "windowed";
    case AttenuationModel::pov_fade: return "pov_fade";
  }
  return "?";
}

}  // namespace phong
