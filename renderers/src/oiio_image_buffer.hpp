#pragma once
// Private bridge between ccm::render::Image and OpenImageIO's ImageBuf (not installed as a
// public header: OpenImageIO stays out of the renderers' interface).
#include <OpenImageIO/imagebuf.h>

#include <ccm/renderers/image.hpp>
#include <cstdint>

namespace ccm::render::detail {

// An ImageBuf that reads and writes the image's own pixels (no copy).
inline OIIO::ImageBuf wrap(Image& image) {
  OIIO::ImageSpec spec(image.width, image.height, 3, OIIO::TypeDesc::FLOAT);
  return OIIO::ImageBuf(spec, image.pixels.data());
}

inline Image copy_from(const OIIO::ImageBuf& buffer) {
  const OIIO::ImageSpec& spec = buffer.spec();
  Image image(spec.width, spec.height);
  OIIO::ROI roi = buffer.roi();
  roi.chbegin = 0;
  roi.chend = 3;
  buffer.get_pixels(roi, OIIO::TypeDesc::FLOAT, image.pixels.data());
  return image;
}

float srgb_to_linear(float encoded);
float linear_to_srgb(float linear);
// The byte OpenImageIO's float-to-8-bit conversion gives linear_to_srgb(linear), without
// computing it (see srgb.cpp).
std::uint8_t linear_to_srgb_byte(float linear);

}  // namespace ccm::render::detail
