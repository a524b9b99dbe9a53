# Warnings for likely mistakes in a scene (scene_warnings.h): pure analysis of the Scene
# description, reusing the exporter's world bounds and surface-distance bounds of each kind.
add_library(phong_lint scene_warnings.cpp)
target_link_libraries(phong_lint PUBLIC phong_scene phong_warnings PRIVATE phong_povexport)
