#include <fmt/format.h>

#include <ccm/core/errors.hpp>
#include <ccm/renderers/image.hpp>

namespace ccm::render {

Image::Image(int width_, int height_, const Rgb& fill) : width(width_), height(height_) {
  if (width_ <= 0 || height_ <= 0)
    throw LogicError(
        fmt::format("image size {}x{}: width and height must be positive", width_, height_));
  pixels.resize(pixel_count() * 3);
  for (std::size_t i = 0; i < pixel_count(); ++i)
    for (int c = 0; c < 3; ++c) pixels[i * 3 + c] = fill[c];
}

Rgb Image::at(int x, int y) const {
  const std::size_t i = (static_cast<std::size_t>(y) * width + x) * 3;
  return {pixels[i], pixels[i + 1], pixels[i + 2]};
}

void Image::set(int x, int y, const Rgb& colour) {
  const std::size_t i = (static_cast<std::size_t>(y) * width + x) * 3;
  pixels[i] = colour[0];
  pixels[i + 1] = colour[1];
  pixels[i + 2] = colour[2];
}

}  // namespace ccm::render
