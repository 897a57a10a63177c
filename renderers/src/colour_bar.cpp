#include <fmt/format.h>

#include <algorithm>
#include <ccm/renderers/colour_bar.hpp>
#include <ccm/renderers/text.hpp>

namespace ccm::render {

void draw_colour_bar(Image& image, const ColourMap& map, double range_min, double range_max,
                     const std::string& label, const std::filesystem::path& font) {
  require_font(font);
  if (image.empty()) return;
  const int font_size = std::max(9, image.height / 32);
  const int bar_width = std::max(4, image.width / 40);
  const int x1 = image.width - std::max(2, image.width / 64);
  const int x0 = std::max(0, x1 - bar_width);
  const int y0 = image.height / 8, y1 = image.height - image.height / 8;
  if (y1 - y0 < 2 || x1 <= x0) return;  // too small to show a legend
  for (int y = y0; y < y1; ++y) {
    const double t = 1.0 - static_cast<double>(y - y0) / static_cast<double>(y1 - y0 - 1);
    const Rgb colour = map(t);
    for (int x = x0; x < x1; ++x) image.set(x, y, colour);
  }
  const Rgb ink = {0.02f, 0.02f, 0.02f};
  const int text_x = x0 - font_size / 3;
  draw_text(image, text_x, y0 + font_size, fmt::format("{:.3g}", range_max), font_size, ink,
            TextAlign::kRight, font);
  draw_text(image, text_x, y1, fmt::format("{:.3g}", range_min), font_size, ink, TextAlign::kRight,
            font);
  if (!label.empty())
    draw_text(image, x1, std::max(font_size, y0 - font_size / 2), label, font_size, ink,
              TextAlign::kRight, font);
}

}  // namespace ccm::render
