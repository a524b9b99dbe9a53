// tinygltf's implementation, compiled here with phong_scene's flags (Debian's libtinygltf.so
// crashed in ~Model when its inline parts were compiled here against its compiled ones). Images
// are never decoded (TINYGLTF_NO_STB_IMAGE*; gltf_loader.cpp sets an image callback that skips
// them) and external images are not even read (TINYGLTF_NO_EXTERNAL_IMAGE): see CMakeLists.txt.
#define TINYGLTF_IMPLEMENTATION
#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wall"
#pragma GCC diagnostic ignored "-Wextra"
#pragma GCC diagnostic ignored "-Wconversion"
#pragma GCC diagnostic ignored "-Wsign-conversion"
#pragma GCC diagnostic ignored "-Wshadow"
#pragma GCC diagnostic ignored "-Wold-style-cast"
#pragma GCC diagnostic ignored "-Wuseless-cast"
#pragma GCC diagnostic ignored "-Wdouble-promotion"
#endif
#include <tiny_gltf.h>
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif
