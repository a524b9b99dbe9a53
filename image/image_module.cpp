// The entry point of libphong-oiio.so (image_library.h): the real, OIIO-linked functions.
#include "image/image_library.h"
#include "scene/file_io.h"

namespace phong {

extern "C" __attribute__((visibility("default"))) const ImageFunctions* phong_image_functions() {
  static const ImageFunctions functions{&write_image,          &read_image,         &compare_images,
                                        &box_downsample,       &write_heatmap,      &encode_image,
                                        &image_library_version, &check_image_output, &check_image_encoding,
                                        &undo_unfinished_replacements};
  return &functions;
}

}  // namespace phong
