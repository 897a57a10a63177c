#include <OpenImageIO/imagebufalgo.h>
#include <fmt/format.h>

#include <ccm/core/errors.hpp>
#include <ccm/renderers/text.hpp>

#include "oiio_image_buffer.hpp"

namespace ccm::render {

const std::filesystem::path& default_font() {
  static const std::filesystem::path font = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
  return font;
}

void require_font(const std::filesystem::path& font) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(font, ec))
    throw InputError(
        fmt::format("font {}: not found (labels need DejaVuSans; install the Debian package "
                    "fonts-dejavu-core)",
                    font.string()));
}

namespace {
OIIO::ImageBufAlgo::TextAlignX oiio_align(TextAlign align) {
  switch (align) {
    case TextAlign::kLeft:
      return OIIO::ImageBufAlgo::TextAlignX::Left;
    case TextAlign::kCentre:
      return OIIO::ImageBufAlgo::TextAlignX::Center;
    case TextAlign::kRight:
      return OIIO::ImageBufAlgo::TextAlignX::Right;
  }
  return OIIO::ImageBufAlgo::TextAlignX::Left;
}
}  // namespace

void draw_text(Image& image, int x, int y, const std::string& text, int font_size,
               const Rgb& colour, TextAlign align, const std::filesystem::path& font) {
  require_font(font);
  if (image.empty() || text.empty()) return;
  OIIO::ImageBuf buffer = detail::wrap(image);
  // One thread: text is tiny, and it keeps the output independent of the thread count.
  if (!OIIO::ImageBufAlgo::render_text(buffer, x, y, text, font_size, font.string(),
                                       {colour.data(), 3}, oiio_align(align),
                                       OIIO::ImageBufAlgo::TextAlignY::Baseline, 0, {}, 1))
    throw InputError(fmt::format("font {}: cannot draw text \"{}\": {}", font.string(), text,
                                 buffer.geterror()));
}

TextExtent measure_text(const std::string& text, int font_size, const std::filesystem::path& font) {
  require_font(font);
  if (text.empty()) return {};
  const OIIO::ROI roi = OIIO::ImageBufAlgo::text_size(text, font_size, font.string());
  if (!roi.defined())
    throw InputError(fmt::format("font {}: cannot measure text \"{}\": {}", font.string(), text,
                                 OIIO::geterror()));
  return {roi.width(), roi.height()};
}

}  // namespace ccm::render
