# The ray caster: compiles a Scene into a render plan and renders it into float image layers.
# No file formats here: scene/ loads, image/ writes. One file per compiled kind in kinds/,
# listed once in kinds.h.
add_library(phong_renderer
  kinds/common.cpp
  kinds/sphere.cpp
  kinds/box.cpp
  kinds/triangle.cpp
  kinds/round.cpp
  kinds/cylinder.cpp
  kinds/cone.cpp
  kinds/disc.cpp
  bvh.cpp
  light_buffer.cpp
  render_plan.cpp
  trace.cpp
  shade_lanes.cpp
  shading.cpp
  render.cpp
  explain.cpp
  worker_pool.cpp
)
target_link_libraries(phong_renderer PUBLIC phong_scene phong_warnings PRIVATE Threads::Threads)
# The camera rays and the shading in lanes (render.cpp, shade_lanes.cpp): without -fno-math-errno
# GCC keeps each lane's square root a scalar one guarded by a call that would set errno
# (renderer/lanes.h lanes_sqrt); nothing reads errno. Only there: project-wide it measured mixed
# (spheres100-noshadow 3 % slower once).
set_source_files_properties(render.cpp shade_lanes.cpp PROPERTIES COMPILE_OPTIONS -fno-math-errno)
