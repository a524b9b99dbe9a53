# The cross-renderer harness: phong render + POV-Ray export + real POV-Ray + OIIO comparison.
# It calls image/ but does not link it: the executable picks phong_image or phong_image_deferred.
add_library(phong_validation harness.cpp pixel_classes.cpp report.cpp povray_runner.cpp compare_image.cpp diagnose.cpp)
target_link_libraries(phong_validation
  PUBLIC phong_warnings
  PRIVATE phong_scene phong_renderer phong_povexport nlohmann_json::nlohmann_json)
