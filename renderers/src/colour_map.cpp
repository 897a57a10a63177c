#include <OpenImageIO/imagebufalgo.h>
#include <fmt/format.h>

#include <algorithm>
#include <ccm/core/errors.hpp>
#include <ccm/renderers/colour_map.hpp>
#include <cmath>

#include "oiio_image_buffer.hpp"

namespace ccm::render {

ColourMap::ColourMap(const std::string& name, int entries) : name_(name) {
  if (entries < 2) throw LogicError("colour map: at least two entries");
  // A one-row ramp from 0 to 1 through OpenImageIO's map gives the table.
  OIIO::ImageBuf ramp(OIIO::ImageSpec(entries, 1, 1, OIIO::TypeDesc::FLOAT));
  for (int i = 0; i < entries; ++i) {
    const float t = static_cast<float>(i) / static_cast<float>(entries - 1);
    ramp.setpixel(i, 0, &t, 1);
  }
  OIIO::ImageBuf mapped;
  if (!OIIO::ImageBufAlgo::color_map(mapped, ramp, 0, name, {}, 1))
    throw InputError(
        fmt::format("colour map \"{}\": unknown to OpenImageIO ({}); use viridis, "
                    "inferno or turbo",
                    name, mapped.geterror()));
  table_.resize(entries);
  for (int i = 0; i < entries; ++i) {
    float rgb[3];
    mapped.getpixel(i, 0, rgb, 3);
    for (int c = 0; c < 3; ++c) table_[i][c] = detail::srgb_to_linear(rgb[c]);
  }
}

Rgb ColourMap::operator()(double t) const {
  if (std::isnan(t)) return {0.2f, 0.2f, 0.2f};
  const double position = std::clamp(t, 0.0, 1.0) * static_cast<double>(table_.size() - 1);
  const std::size_t below = std::min(static_cast<std::size_t>(position), table_.size() - 2);
  const float f = static_cast<float>(position - static_cast<double>(below));
  Rgb out;
  for (int c = 0; c < 3; ++c) out[c] = table_[below][c] * (1.0f - f) + table_[below + 1][c] * f;
  return out;
}

}  // namespace ccm::render
