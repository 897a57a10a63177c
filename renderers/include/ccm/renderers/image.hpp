#pragma once
// A rendered picture: linear RGB floats, row-major, top row first. The renderer's own type so
// callers never need OpenImageIO headers; image_io.hpp converts on the way to disk.
#include <array>
#include <cstddef>
#include <vector>

namespace ccm::render {

using Rgb = std::array<float, 3>;

struct Image {
  int width = 0;
  int height = 0;
  std::vector<float> pixels;  // width * height * 3, linear RGB

  Image() = default;
  // Throws LogicError when a side is not positive (an empty image is a bug).
  Image(int width, int height, const Rgb& fill = {0.0f, 0.0f, 0.0f});

  bool empty() const { return width <= 0 || height <= 0; }
  std::size_t pixel_count() const {
    return static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  }
  Rgb at(int x, int y) const;
  void set(int x, int y, const Rgb& colour);
};

}  // namespace ccm::render
