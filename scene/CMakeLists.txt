# The scene description, its camera frame, and the JSON/OBJ loaders. nlohmann-json and
# tinyobjloader stay private to this library: nothing downstream sees the file formats.
# tinyobjloader_double is the same library built with double coordinates (geometry is double).
add_library(phong_scene
  scene.cpp
  camera.cpp
  loader.cpp
  obj_loader.cpp
)
target_include_directories(phong_scene PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(phong_scene
  PUBLIC glm::glm phong_warnings
  PRIVATE nlohmann_json::nlohmann_json tinyobjloader::tinyobjloader_double)
