// What the export reproduces exactly and what it approximates, with a bound for each: the
// general lines here, the lines of each kind of object (kinds.cpp) and of each attenuation model
// (attenuation.cpp) from their tables.
#include "povexport/pov_model.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <string>

#include "povexport/attenuation.h"
#include "povexport/kinds.h"
#include "povexport/pov_math.h"
#include "scene/text.h"

namespace phong::pov {

namespace {

void describe_output(const Scene& scene, double s, double range, Fidelity& fid) {
  auto& exact = fid.exact;
  exact.push_back("camera: make_camera_frame's D, R, U written as direction/right/up with no look_at, angle or sky: "
                  "POV-Ray shoots the same rays through the same pixel centres");
  exact.push_back("output: #version 3.7, assumed_gamma 1.0, +FN16 File_Gamma=1.0: linear 16-bit PNG, round to nearest");
  exact.push_back("sampling: " + std::to_string(scene.output.samples) + "x" + std::to_string(scene.output.samples) +
                  " samples per pixel are the pixel centres of a render " + std::to_string(scene.output.samples) +
                  "x larger with -A; the harness box-averages");
  exact.push_back("scale: every length x " + format_number(s) + " (a power of two, exact in binary floating point), "
                  "inverse-square intensities x scale^2: the image is unchanged");
  if (range != 1)
    exact.push_back("range: light colours, ambient_light and background divided by " + format_number(range) + "; the harness multiplies back");
}

void describe_materials(const Scene& scene, Fidelity& fid) {
  auto& exact = fid.exact;
  auto& approx = fid.approximations;
  exact.push_back("ambient term Ia*Ka*O: global ambient_light Ia, finish ambient Ka, pigment O");
  exact.push_back("background: background { color rgb } in the pass that carries the ambient term, black elsewhere");
  exact.push_back("diffuse term Kd*O*max(L.N,0): finish diffuse Kd, brilliance 1; normals face-forwarded against the ray in both");

  bool any_positive_n = false, any_zero_n = false;
  for (const Material& m : scene.materials) (m.n > 0 ? any_positive_n : any_zero_n) = true;
  if (any_positive_n)
    exact.push_back("specular Ks*max(V.R,0)^n, n > 0: phong Ks phong_size n (POV-Ray's (R.L)^n with R the mirrored eye ray "
                    "equals (V.R)^n; both take the light's colour and vanish where L.N <= 0)");
  if (any_zero_n)
    exact.push_back("specular with n = 0 (Ks wherever L.N > 0): specular Ks roughness 1e30, i.e. Blinn exponent 1e-30, "
                    "pow(N.H, 1e-30) = 1 exactly and N.H > 0 wherever N.L > 0 (phong would need R.L > 0)");

  for (std::size_t m = 0; m < scene.materials.size(); ++m) {
    const Material& mat = scene.materials[m];
    const std::string name = "material " + std::to_string(m);
    if (mat.kd < 0 || mat.ks < 0)
      approx.push_back({name + ": negative Kd or Ks", "POV-Ray ignores a negative diffuse, phong or specular coefficient: that term is 0 there"});
    if (!(mat.n > 0) || mat.ks == 0) continue;
    const double stored = static_cast<double>(static_cast<float>(std::min(mat.n, static_cast<double>(FLT_MAX))));
    if (mat.n > FLT_MAX)
      approx.push_back({name + ": n = " + format_number(mat.n) + " exceeds float32, written as " + format_number(FLT_MAX),
                        "differs only where V.R = 1 exactly"});
    else if (stored != mat.n)
      approx.push_back({name + ": POV-Ray stores phong_size n = " + format_number(mat.n) + " in float32",
                        "absolute <= Ks*Ip*|dn/n|/e = Ks*Ip*" + format_number(std::abs(stored - mat.n) / mat.n / std::exp(1.0))});
    if (stored >= 60)
      approx.push_back({name + ": POV-Ray drops phong where R.L <= 8e-4 (phong_size >= 60)",
                        "dropped value <= Ks*Ip*8e-4^n = Ks*Ip*" + format_number(std::pow(8e-4, stored))});
  }
}

void describe_lights(const Scene& scene, const ScenePlan& plan, Fidelity& fid) {
  for (std::size_t i = 0; i < scene.lights.size(); ++i) {
    const Light& light = scene.lights[i];
    const std::string name = "light " + std::to_string(i);
    fid.exact.push_back(name + (light.shadows ? ": shadows on (shadow rays as ours)"
                                              : ": shadows off via no_shadow on every object of its pass (never shadowless, which drops highlights)"));
    if (light.type == LightType::directional) {
      fid.exact.push_back(name + ": directional, parallel point_at; location " + format_number(plan.parallel_distance) +
                          " POV units behind the scene centre, so no occluder POV-Ray can trace lies behind its light plane; never attenuated");
      continue;
    }
    describe_attenuation(scene, plan, static_cast<int>(i), fid);
  }
}

// POV-Ray's tolerances and float32 arithmetic, which apply to every scene with objects.
void describe_tolerances(const Scene& scene, double s, double range, Fidelity& fid) {
  auto& approx = fid.approximations;
  bool any_shadows = false;
  for (const Light& light : scene.lights) any_shadows = any_shadows || light.shadows;
  if (!scene.lights.empty() && !scene.objects.empty()) {
    approx.push_back({"POV-Ray colour arithmetic (pigments, finish coefficients, light colours, image) is float32",
                      "relative 2^-24 = 6e-8 per operation: at most 1 LSB16 at a rounding tie"});
    approx.push_back({"POV-Ray skips a light entirely where 0 < N.L < 1e-10",
                      "only samples within 1e-10 rad of a light's terminator; there ours adds at most Ip*f*(Kd*1e-10 + Ks)"});
    approx.push_back({"POV-Ray skips a light whose colour x attenuation (/range) is below 1e-10 in every channel",
                      "the skipped value is below 1e-10*(Kd+Ks) in image units (1e-5 LSB16)"});
    if (any_shadows)
      approx.push_back({"POV-Ray counts shadow occluders only at 1e-3 < t < d - 1e-3 POV units (its shadow cache may accept 1e-4 < t)",
                        "only occluders within " + format_number(pov_shadow_tolerance / s) + " scene units of the shaded point or the light (contact points)"});
  } else if (!scene.objects.empty()) {
    approx.push_back({"POV-Ray colour arithmetic is float32", "relative 6e-8: at most 1 LSB16 at a rounding tie"});
  }
  if (!scene.objects.empty()) {
    approx.push_back({"POV-Ray ignores primary hits closer than 1e-4 POV units",
                      "only surfaces within " + format_number(pov_min_isect_depth / s) + " scene units of the camera"});
    approx.push_back({"grazing rays: POV-Ray needs sphere half-chord^2 > 1e-10 and abs(N.D) >= 1e-10 for planes and triangles; "
                      "its bounding boxes are float32",
                      "only rays within about 1e-5 (relative) of a silhouette or of a surface's plane"});
  }
  approx.push_back({"PNG16 clips every pass at 1, i.e. at range = " + format_number(range) + " in scene units",
                    "exact while every pass stays <= range; the harness treats 65535 as clipped"});
}

}  // namespace

Fidelity describe_fidelity(const Scene& scene, const ScenePlan& plan, double range) {
  Fidelity fid;
  describe_output(scene, plan.scale, range, fid);
  describe_materials(scene, fid);
  describe_lights(scene, plan, fid);
  for (std::size_t k = 0; k < scene.objects.size(); ++k) describe_shape(scene, plan, static_cast<int>(k), fid);
  describe_tolerances(scene, plan.scale, range, fid);
  describe_kinds(scene, fid);
  return fid;
}

}  // namespace phong::pov
