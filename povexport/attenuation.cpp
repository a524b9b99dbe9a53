// The exporter's table of attenuation models: one row, Model<A>, per alternative of scene.h's
// Attenuation, with its POV-Ray form (docs/model.md, "Attenuation (fade)") beside its checks and
// fidelity lines. POV-Ray's fade is 2/(1 + (d/fade_distance)^fade_power), applied only when
// fade_power > 0 and fade_distance > 1e-10.
#include "povexport/attenuation.h"

#include <cmath>
#include <string>
#include <type_traits>

#include "povexport/pov_math.h"
#include "scene/text.h"

namespace phong::pov {

namespace {

std::string light_name(int index) { return "light " + std::to_string(index); }

template <typename A>
struct Model;  // a model of Attenuation without its row here is a compile error in the visits below

template <>
struct Model<NoAttenuation> {
  static void convert(const NoAttenuation&, const ScenePlan&, int index, PovLight& l) {
    l.comment = light_name(index) + ": point, no attenuation";
  }
  static std::optional<PovWindow> window(const NoAttenuation&, const Light&, double) { return std::nullopt; }
  static constexpr bool own_pass = false;
  static double epsilon(const NoAttenuation&, double, double) { return 0; }
  static void check(const NoAttenuation&, double, const std::string&, const ErrorSink&) {}
  static void describe(const NoAttenuation&, const ScenePlan&, int index, Fidelity& fid) {
    fid.exact.push_back(light_name(index) + ": point, no attenuation");
  }
};

// fade_distance ε, fade_power 2 and colour × s²/(2ε²) give s²/(ε² + d²) (d in POV units, × s):
// 1/d² in scene units within a relative (ε/d)².
template <>
struct Model<InverseSquare> {
  static void convert(const InverseSquare&, const ScenePlan& plan, int index, PovLight& l) {
    const double s = plan.scale;
    const double eps = plan.fade_epsilon[static_cast<std::size_t>(index)];
    l.fade_distance = eps;
    l.fade_power = 2;
    l.color *= s * s / (2 * eps * eps);
    l.comment = light_name(index) + ": point, inverse_square via fade_distance epsilon";
  }
  static std::optional<PovWindow> window(const InverseSquare&, const Light&, double) { return std::nullopt; }
  static constexpr bool own_pass = false;
  static double epsilon(const InverseSquare&, double clearance_pov, double extent_pov) {
    return inverse_square_epsilon(clearance_pov, extent_pov);
  }
  static void check(const InverseSquare&, double, const std::string&, const ErrorSink&) {}
  static void describe(const InverseSquare& a, const ScenePlan& plan, int index, Fidelity& fid) {
    const auto i = static_cast<std::size_t>(index);
    const double eps = plan.fade_epsilon[i];
    const double clearance = plan.light_clearance[i] * plan.scale;  // POV units
    std::string bound;
    if (clearance > 0 && std::isfinite(clearance))
      bound = "relative error <= (eps/d_min)^2 = " + format_number((eps / clearance) * (eps / clearance)) + " (d_min >= " +
              format_number(plan.light_clearance[i]) + " scene units from the light to any surface)";
    else
      bound = "relative error (eps/d)^2 at distance d (POV units); a surface may touch the light, where it is unbounded";
    const std::string name = light_name(index);
    fid.approximations.push_back({name + ": inverse_square via fade_distance " + format_number(eps) + " fade_power 2, colour x scale^2/(2 eps^2)", bound});
    if (!(plan.light_clearance[i] >= a.min_distance))
      fid.approximations.push_back({name + ": surfaces may come closer than min_distance " + format_number(a.min_distance),
                                    "there ours is 1/min_distance^2, POV-Ray's 1/(eps^2+d^2) is larger"});
  }
};

// No fade: the light's own pass blends every texture with black by a function pattern that
// evaluates max(1 − (d/r0)^n, 0) at the hit point.
template <>
struct Model<Windowed> {
  static void convert(const Windowed&, const ScenePlan&, int index, PovLight& l) {
    l.comment = light_name(index) + ": point, windowed (function pattern blend)";
  }
  static std::optional<PovWindow> window(const Windowed& a, const Light& light, double scale) {
    return PovWindow{light.position * scale, a.radius * scale, a.exponent};
  }
  static constexpr bool own_pass = true;
  static double epsilon(const Windowed&, double, double) { return 0; }
  static void check(const Windowed&, double, const std::string&, const ErrorSink&) {}
  static void describe(const Windowed&, const ScenePlan&, int index, Fidelity& fid) {
    fid.exact.push_back(light_name(index) + ": windowed max(1-(d/r0)^n,0) in its own pass: every texture blended with black by a function "
                                            "pattern evaluating the attenuation at the hit point");
  }
};

// fade_distance D·s fade_power p is 2/(1 + (d/D)^p) exactly; p = 0 is the constant 1, which is
// POV-Ray's unattenuated light.
template <>
struct Model<PovFade> {
  static void convert(const PovFade& a, const ScenePlan& plan, int index, PovLight& l) {
    if (a.power > 0) {
      l.fade_distance = a.distance * plan.scale;
      l.fade_power = a.power;
    }
    l.comment = light_name(index) + ": point, pov_fade";
  }
  static std::optional<PovWindow> window(const PovFade&, const Light&, double) { return std::nullopt; }
  static constexpr bool own_pass = false;
  static double epsilon(const PovFade&, double, double) { return 0; }
  static void check(const PovFade& a, double scale, const std::string& where, const ErrorSink& error) {
    if (a.power > 0 && !(a.distance * scale > pov_epsilon))
      error(where, "pov_fade distance is at most 1e-10 POV units, which POV-Ray treats as no fade");
  }
  static void describe(const PovFade&, const ScenePlan&, int index, Fidelity& fid) {
    fid.exact.push_back(light_name(index) + ": pov_fade as fade_distance D*scale fade_power p (2/(1+(d/D)^p))");
  }
};

template <typename A>
using ModelOf = Model<std::decay_t<A>>;

}  // namespace

void convert_attenuation(const Scene& scene, const ScenePlan& plan, int index, PovLight& l) {
  std::visit([&](const auto& a) { ModelOf<decltype(a)>::convert(a, plan, index, l); },
             scene.lights[static_cast<std::size_t>(index)].attenuation);
}

std::optional<PovWindow> attenuation_window(const Light& light, double scale) {
  return std::visit([&](const auto& a) { return ModelOf<decltype(a)>::window(a, light, scale); }, light.attenuation);
}

bool needs_own_pass(const Attenuation& attenuation) {
  return std::visit([](const auto& a) { return ModelOf<decltype(a)>::own_pass; }, attenuation);
}

double fade_epsilon(const Attenuation& attenuation, double clearance_pov, double extent_pov) {
  return std::visit([&](const auto& a) { return ModelOf<decltype(a)>::epsilon(a, clearance_pov, extent_pov); }, attenuation);
}

void check_attenuation(const Light& light, int index, double scale, const ErrorSink& error) {
  const std::string where = "lights/" + std::to_string(index) + "/attenuation";
  std::visit([&](const auto& a) { ModelOf<decltype(a)>::check(a, scale, where, error); }, light.attenuation);
}

void describe_attenuation(const Scene& scene, const ScenePlan& plan, int index, Fidelity& fidelity) {
  std::visit([&](const auto& a) { ModelOf<decltype(a)>::describe(a, plan, index, fidelity); },
             scene.lights[static_cast<std::size_t>(index)].attenuation);
}

}  // namespace phong::pov
