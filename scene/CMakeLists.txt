# The scene description, its camera frame, and the JSON/OBJ loaders: the generic JSON reader
# (json_reader) under the phong format (loader), and the OBJ loader in its parts (obj_*). nlohmann-json and
# tinyobjloader stay private to this library: nothing downstream sees the file formats.
# assimp (PLY, STL, OFF) and tinygltf (glTF) are private too (mesh_file.h).
# tinyobjloader_double is the same library built with double coordinates (geometry is double).
add_library(phong_scene
  camera.cpp
  file_io.cpp
  json_reader.cpp
  loader.cpp
  assimp_loader.cpp
  gltf_loader.cpp
  gltf_import.cpp
  tinygltf_impl.cpp
  mesh_normals.cpp
  obj_fast_parser.cpp
  obj_general_parser.cpp
  obj_loader.cpp
  obj_mesh_builder.cpp
  obj_triangulate.cpp
  text.cpp
  read_file.cpp
)
target_include_directories(phong_scene PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(phong_scene
  PUBLIC glm::glm phong_warnings
  PRIVATE nlohmann_json::nlohmann_json tinyobjloader::tinyobjloader_double assimp::assimp)
# tinygltf is header-only here (tinygltf_impl.cpp), without image decoding.
target_compile_definitions(phong_scene PRIVATE TINYGLTF_NO_STB_IMAGE TINYGLTF_NO_STB_IMAGE_WRITE TINYGLTF_NO_EXTERNAL_IMAGE)
# Position-independent: the OIIO module (image/) links file_io.cpp's writer into a shared object.
set_target_properties(phong_scene PROPERTIES POSITION_INDEPENDENT_CODE ON)
