# The POV-Ray exporter: Scene -> POV model (pov_model) -> SDL text (sdl_writer) -> files
# (exporter). It reads only the Scene description, never the renderer.
add_library(phong_povexport
  pov_model.cpp
  sdl_writer.cpp
  exporter.cpp
)
target_link_libraries(phong_povexport
  PUBLIC phong_scene
  PRIVATE phong_warnings)
