// The sRGB transfer function (IEC 61966-2-1): images are shaded in linear light and encoded
// only when written to 8-bit files, so lighting adds up physically.
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <limits>

#include "oiio_image_buffer.hpp"

namespace ccm::render::detail {

float srgb_to_linear(float encoded) {
  const float c = std::clamp(encoded, 0.0f, 1.0f);
  return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}

float linear_to_srgb(float linear) {
  const float c = std::clamp(linear, 0.0f, 1.0f);
  return c <= 0.0031308f ? c * 12.92f : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
}

namespace {

// The byte a PNG stores for a linear value the long way: the transfer function, then
// OpenImageIO's conversion (a block of copies, so that it takes the vector path a picture's
// rows take).
std::uint8_t reference_byte(float linear) {
  std::array<float, 16> encoded;
  encoded.fill(linear_to_srgb(linear));
  std::array<unsigned char, 16> bytes{};
  OIIO::convert_pixel_values(OIIO::TypeDesc::FLOAT, encoded.data(), OIIO::TypeDesc::UINT8,
                             bytes.data(), static_cast<int>(encoded.size()));
  return bytes[0];
}

// linear_to_srgb_byte as a step function of the value's bits. For floats in [0, 1] the bits
// order like the values, and the byte never decreases with the value (the transfer function
// and the rounding both are monotonic; the renderers tests check every step's neighbourhood),
// so 255 thresholds settle every value: byte k from the first value whose byte is k. A coarse
// table on the high bits gives the byte at the start of each bucket; at most a few thresholds
// fall inside one.
class ByteTable {
 public:
  ByteTable() {
    const std::uint32_t one = std::bit_cast<std::uint32_t>(1.0f);
    at_zero_ = reference_byte(0.0f);
    at_one_ = reference_byte(1.0f);
    not_a_number_ = reference_byte(std::numeric_limits<float>::quiet_NaN());
    first_.fill(one + 1);  // beyond [0, 1]: never reached
    for (int k = at_zero_ + 1; k <= at_one_; ++k) {
      std::uint32_t low = 0, high = one;  // reference_byte(high) >= k
      while (low < high) {
        const std::uint32_t mid = low + (high - low) / 2;
        if (reference_byte(std::bit_cast<float>(mid)) >= k)
          high = mid;
        else
          low = mid + 1;
      }
      first_[k] = low;
    }
    std::uint8_t k = at_zero_;
    for (std::uint32_t b = 0; b < bucket_.size(); ++b) {
      const std::uint32_t start = b << kBucketShift;
      while (k < at_one_ && start >= first_[k + 1]) ++k;
      bucket_[b] = k;
    }
  }

  std::uint8_t byte(float linear) const {
    if (!(linear > 0.0f)) return std::isnan(linear) ? not_a_number_ : at_zero_;
    if (linear >= 1.0f) return at_one_;
    const std::uint32_t bits = std::bit_cast<std::uint32_t>(linear);
    std::uint8_t k = bucket_[bits >> kBucketShift];
    while (k < at_one_ && bits >= first_[k + 1]) ++k;
    return k;
  }

 private:
  static constexpr int kBucketShift = 15;
  std::array<std::uint32_t, 256> first_{};
  std::array<std::uint8_t, (0x3f800000u >> kBucketShift) + 1> bucket_{};
  std::uint8_t at_zero_ = 0, at_one_ = 255, not_a_number_ = 0;
};

}  // namespace

std::uint8_t linear_to_srgb_byte(float linear) {
  static const ByteTable table;
  return table.byte(linear);
}

}  // namespace ccm::render::detail
