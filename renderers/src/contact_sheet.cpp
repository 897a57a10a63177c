#include <OpenImageIO/imagebufalgo.h>
#include <fmt/format.h>

#include <algorithm>
#include <ccm/core/errors.hpp>
#include <ccm/renderers/contact_sheet.hpp>

#include "oiio_image_buffer.hpp"

namespace ccm::render {
namespace {

int line_count(const std::string& text) {
  return text.empty() ? 0 : 1 + static_cast<int>(std::count(text.begin(), text.end(), '\n'));
}

void check_shape(const ContactSheet& sheet) {
  if (sheet.rows.empty()) throw LogicError("contact sheet: no rows");
  const std::size_t columns = sheet.rows.front().size();
  for (std::size_t r = 0; r < sheet.rows.size(); ++r)
    if (sheet.rows[r].size() != columns)
      throw LogicError(fmt::format("contact sheet: row {} has {} cells, row 0 has {}", r,
                                   sheet.rows[r].size(), columns));
  if (!sheet.row_labels.empty() && sheet.row_labels.size() != sheet.rows.size())
    throw LogicError(fmt::format("contact sheet: {} row labels for {} rows",
                                 sheet.row_labels.size(), sheet.rows.size()));
  if (!sheet.column_labels.empty() && sheet.column_labels.size() != columns)
    throw LogicError(fmt::format("contact sheet: {} column labels for {} columns",
                                 sheet.column_labels.size(), columns));
}

}  // namespace

Image make_contact_sheet(const ContactSheet& sheet, const SheetStyle& style) {
  require_font(style.font);
  check_shape(sheet);
  const std::size_t columns = sheet.rows.front().size();
  int cell_width = 0, cell_height = 0, caption_lines = 0;
  for (const auto& row : sheet.rows)
    for (const SheetCell& cell : row) {
      cell_width = std::max(cell_width, cell.image.width);
      cell_height = std::max(cell_height, cell.image.height);
      caption_lines = std::max(caption_lines, line_count(cell.label));
    }
  if (cell_width <= 0 || cell_height <= 0)
    throw InputError("contact sheet: no cell holds an image");

  const int line_height = style.caption_font_size * 5 / 4;
  const int header_line = style.font_size * 3 / 2;
  int label_column = 0;
  for (const std::string& label : sheet.row_labels)
    label_column = std::max(label_column, measure_text(label, style.font_size, style.font).width);
  if (label_column > 0) label_column += 2 * style.padding;
  const int title_height = sheet.title.empty() ? 0 : header_line + style.padding;
  const int column_header = sheet.column_labels.empty() ? 0 : header_line;
  const int slot_width = cell_width + style.padding;
  const int slot_height = cell_height + caption_lines * line_height + style.padding;
  const int width = label_column + static_cast<int>(columns) * slot_width + style.padding;
  const int height = title_height + column_header +
                     static_cast<int>(sheet.rows.size()) * slot_height + style.padding;

  Image out(width, height, style.background);
  OIIO::ImageBuf canvas = detail::wrap(out);
  const int top = title_height + column_header;
  if (!sheet.title.empty())
    draw_text(out, style.padding, style.padding + style.font_size, sheet.title, style.font_size,
              style.ink, TextAlign::kLeft, style.font);
  for (std::size_t c = 0; c < sheet.column_labels.size(); ++c)
    draw_text(out, label_column + style.padding + static_cast<int>(c) * slot_width + cell_width / 2,
              top - style.font_size / 3, sheet.column_labels[c], style.font_size, style.ink,
              TextAlign::kCentre, style.font);
  for (std::size_t r = 0; r < sheet.rows.size(); ++r) {
    const int y = top + static_cast<int>(r) * slot_height + style.padding;
    if (!sheet.row_labels.empty())
      draw_text(out, style.padding, y + cell_height / 2, sheet.row_labels[r], style.font_size,
                style.ink, TextAlign::kLeft, style.font);
    for (std::size_t c = 0; c < columns; ++c) {
      const SheetCell& cell = sheet.rows[r][c];
      const int x = label_column + style.padding + static_cast<int>(c) * slot_width;
      if (!cell.image.empty()) {
        Image copy = cell.image;
        const OIIO::ImageBuf source = detail::wrap(copy);
        if (!OIIO::ImageBufAlgo::paste(canvas, x, y, 0, 0, source, {}, 1))
          throw InputError(fmt::format("contact sheet: cannot paste cell ({}, {}): {}", r, c,
                                       canvas.geterror()));
      }
      if (!cell.label.empty())
        draw_text(out, x, y + cell_height + style.caption_font_size, cell.label,
                  style.caption_font_size, style.ink, TextAlign::kLeft, style.font);
    }
  }
  return out;
}

}  // namespace ccm::render
