# The POV-Ray exporter: Scene -> POV model (pov_model.h: plan, conversion, passes, fidelity, with
# the kinds and attenuation tables) -> SDL text (sdl_writer) -> files (exporter). It reads only
# the Scene description, never the renderer.
add_library(phong_povexport
  plan.cpp
  conversion.cpp
  passes.cpp
  fidelity.cpp
  kinds.cpp
  attenuation.cpp
  geometry.cpp
  sdl_writer.cpp
  exporter.cpp
)
target_link_libraries(phong_povexport
  PUBLIC phong_scene
  PRIVATE phong_warnings)
