#include <OpenImageIO/imagebuf.h>
#include <fmt/format.h>

#include <ccm/kernel/errors.hpp>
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

void write_png(const Image& image, const std::filesystem::path& path, Overwrite overwrite) {
  require_pixels(image, path);
  write_with_format(encode_srgb(image), path, overwrite, OIIO::TypeDesc::UINT8, "sRGB");
}

void write_exr(const Image& image, const std::filesystem::path& path, Overwrite overwrite) {
  require_pixels(image, path);
  write_with_format(image, path, overwrite, OIIO::TypeDesc::HALF, "Linear");
}

Image read_image(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw InputError(fmt::format("{}: no such image file", path.string()));
  OIIO::ImageBuf buffer(path.string());
  if (!buffer.read(0, 0, true, OIIO::TypeDesc::FLOAT))
    throw InputError(fmt::format("{}: cannot read image: {}", path.string(), buffer.geterror()));
  const OIIO::ImageSpec& spec = buffer.spec();
  if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0)
    throw InputError(fmt::format("{}: image has no pixels", path.string()));
  Image image(spec.width, spec.height);
  std::vector<float> row(static_cast<std::size_t>(spec.nchannels));
  for (int y = 0; y < spec.height; ++y)
    for (int x = 0; x < spec.width; ++x) {
      buffer.getpixel(spec.x + x, spec.y + y, row.data(), spec.nchannels);
      const Rgb colour =
          spec.nchannels >= 3 ? Rgb{row[0], row[1], row[2]} : Rgb{row[0], row[0], row[0]};
      image.set(x, y, colour);
    }
  return image;
}

}  // namespace ccm::render
