// The exporter's table of attenuation models (attenuation.cpp): for every alternative of scene.h's
// Attenuation, its POV-Ray form (fade, colour compensation, or a window pattern in a pass of its
// own), what POV-Ray cannot take, and its fidelity lines. Each is one std::visit, so a model
// without its row does not compile. All of it is about point lights: directional lights are
// never attenuated. Internal to povexport.
#pragma once

#include <optional>

#include "povexport/kinds.h"
#include "povexport/pov_model.h"

namespace phong::pov {

// Sets the fade (and compensates the colour) of point light `index` for its model and names the
// model in the light's comment. l.color must already hold the colour / range.
void convert_attenuation(const Scene& scene, const ScenePlan& plan, int index, PovLight& l);

// The window pattern that blends every texture in the light's own pass, for a model POV-Ray's
// fade cannot express (windowed), in POV units; nothing for the others.
std::optional<PovWindow> attenuation_window(const Light& light, double scale);

// Whether a point light of this model needs a pass of its own (its window applies to every
// texture of the pass).
bool needs_own_pass(const Attenuation& attenuation);

// The fade_distance ε an inverse-square light needs (inverse_square_epsilon), 0 for the others.
double fade_epsilon(const Attenuation& attenuation, double clearance_pov, double extent_pov);

// What POV-Ray cannot take of point light `index`'s attenuation, as error(where, message).
void check_attenuation(const Light& light, int index, double scale, const ErrorSink& error);

// The point light's lines of the fidelity report.
void describe_attenuation(const Scene& scene, const ScenePlan& plan, int index, Fidelity& fidelity);

}  // namespace phong::pov
