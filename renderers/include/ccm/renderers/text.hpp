#pragma once
// Text on images through OpenImageIO's render_text. Debian ships no DroidSans (OpenImageIO's
// default), so the font is always named explicitly: DejaVuSans from fonts-dejavu-core.
#include <ccm/renderers/image.hpp>
#include <filesystem>
#include <string>

namespace ccm::render {

const std::filesystem::path& default_font();  // /usr/share/fonts/truetype/dejavu/DejaVuSans.ttf

// Throws InputError naming the font and the Debian package when the file is missing.
void require_font(const std::filesystem::path& font);

enum class TextAlign { kLeft, kCentre, kRight };

// Draws `text` (newlines start new lines) with its first baseline at y, aligned at x.
// Throws InputError when the font is missing or OpenImageIO cannot use it.
void draw_text(Image& image, int x, int y, const std::string& text, int font_size,
               const Rgb& colour, TextAlign align = TextAlign::kLeft,
               const std::filesystem::path& font = default_font());

// Width and height in pixels that draw_text would cover (same errors).
struct TextExtent {
  int width = 0, height = 0;
};
TextExtent measure_text(const std::string& text, int font_size,
                        const std::filesystem::path& font = default_font());

}  // namespace ccm::render
