# Image files through OpenImageIO (linked PRIVATE: no OIIO type crosses this library's API).
add_library(phong_image image_io.cpp compare.cpp)
target_link_libraries(phong_image PUBLIC phong_renderer phong_warnings PRIVATE PkgConfig::OpenImageIO)
