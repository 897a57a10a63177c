#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imageio.h>
#include <fmt/format.h>

#include <ccm/core/errors.hpp>
#include <ccm/renderers/image_io.hpp>

#include "oiio_image_buffer.hpp"

namespace ccm::render {
namespace {

void require_pixels(const Image& image, const std::filesystem::path& path) {
  if (image.empty())
    throw InputError(fmt::format("{}: cannot write an empty image ({}x{})", path.string(),
                                 image.width, image.height));
  if (image.pixels.size() != image.pixel_count() * 3)
    throw InputError(fmt::format("{}: image claims {}x{} pixels but holds {} values", path.string(),
                                 image.width, image.height, image.pixels.size()));
}

void write_with_format(Image pixels, const std::filesystem::path& path, Overwrite overwrite,
                       OIIO::TypeDesc format, const char* colour_space) {
  write_atomically(path, overwrite, [&](const std::filesystem::path& temporary) {
    OIIO::ImageBuf buffer = detail::wrap(pixels);
    buffer.specmod().attribute("oiio:ColorSpace", colour_space);
    buffer.set_write_format(format);
    if (!buffer.write(temporary.string()))
      throw InputError(fmt::format("{}: cannot write image: {}", path.string(), buffer.geterror()));
  });
}

}  // namespace

Image encode_srgb(const Image& linear) {
  Image encoded = linear;
  for (float& value : encoded.pixels) value = detail::linear_to_srgb(value);
  return encoded;
}

EncodedImage quantise_srgb(const Image& linear) {
  EncodedImage encoded{linear.width, linear.height, {}};
  encoded.bytes.resize(linear.pixels.size());
  for (std::size_t i = 0; i < linear.pixels.size(); ++i)
    encoded.bytes[i] = detail::linear_to_srgb_byte(linear.pixels[i]);
  return encoded;
}

void write_png(const Image& image, const std::filesystem::path& path, Overwrite overwrite) {
  require_pixels(image, path);
  write_png(quantise_srgb(image), path, overwrite);
}

void write_png(const EncodedImage& image, const std::filesystem::path& path, Overwrite overwrite) {
  if (image.width <= 0 || image.height <= 0)
    throw InputError(fmt::format("{}: cannot write an empty image ({}x{})", path.string(),
                                 image.width, image.height));
  if (image.bytes.size() !=
      static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height) * 3)
    throw InputError(fmt::format("{}: image claims {}x{} pixels but holds {} values", path.string(),
                                 image.width, image.height, image.bytes.size()));
  write_atomically(path, overwrite, [&](const std::filesystem::path& temporary) {
    OIIO::ImageSpec spec(image.width, image.height, 3, OIIO::TypeDesc::UINT8);
    spec.attribute("oiio:ColorSpace", "sRGB");
    // ImageBuf wants a writable buffer; writing a file only reads it.
    OIIO::ImageBuf buffer(spec, const_cast<std::uint8_t*>(image.bytes.data()));
    buffer.set_write_format(OIIO::TypeDesc::UINT8);
    if (!buffer.write(temporary.string()))
      throw InputError(fmt::format("{}: cannot write image: {}", path.string(), buffer.geterror()));
  });
}

void write_exr(const Image& image, const std::filesystem::path& path, Overwrite overwrite) {
  require_pixels(image, path);
  write_with_format(image, path, overwrite, OIIO::TypeDesc::HALF, "Linear");
}

Image read_image(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw InputError(fmt::format("{}: no such image file", path.string()));
  // ImageInput directly, not ImageBuf: ImageBuf reads through OpenImageIO's shared image
  // cache, which would hand back a stale picture after a file is replaced (a new baseline).
  auto input = OIIO::ImageInput::open(path.string());
  if (!input)
    throw InputError(fmt::format("{}: cannot read image: {}", path.string(), OIIO::geterror()));
  const OIIO::ImageSpec spec = input->spec();
  if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0)
    throw InputError(fmt::format("{}: image has no pixels", path.string()));
  std::vector<float> values(static_cast<std::size_t>(spec.width) * spec.height * spec.nchannels);
  const bool ok = input->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, values.data());
  const std::string error = ok ? std::string() : input->geterror();
  input->close();
  if (!ok) throw InputError(fmt::format("{}: cannot read image: {}", path.string(), error));
  Image image(spec.width, spec.height);
  for (std::size_t i = 0; i < image.pixel_count(); ++i) {
    const float* p = values.data() + i * spec.nchannels;
    for (int c = 0; c < 3; ++c) image.pixels[i * 3 + c] = spec.nchannels >= 3 ? p[c] : p[0];
  }
  return image;
}

}  // namespace ccm::render
