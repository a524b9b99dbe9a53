// Internal to image/: copies an OpenImageIO buffer into phong's plain ImageData (float,
// interleaved, as stored: no colour conversion).
#pragma once

#include <OpenImageIO/imagebuf.h>

#include "image/image_io.h"

namespace phong {

inline ImageData to_image_data(const OIIO_NAMESPACE::ImageBuf& buf) {
  ImageData out;
  const OIIO_NAMESPACE::ImageSpec& spec = buf.spec();
  out.width = spec.width;
  out.height = spec.height;
  out.x = spec.x;
  out.y = spec.y;
  out.full_width = spec.full_width;
  out.full_height = spec.full_height;
  out.channels = spec.nchannels;
  out.channel_names = spec.channelnames;
  out.pixels.resize(static_cast<std::size_t>(spec.width) * static_cast<std::size_t>(spec.height) *
                    static_cast<std::size_t>(spec.nchannels));
  buf.get_pixels(OIIO_NAMESPACE::ROI::All(), OIIO_NAMESPACE::TypeDesc::FLOAT, out.pixels.data());
  return out;
}

}  // namespace phong
