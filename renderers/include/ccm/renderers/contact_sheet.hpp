#pragma once
// Contact sheets: a grid of pictures with labels, e.g. methods as rows and poses as columns,
// each cell captioned with its key metrics (volume ratio, self-intersections). Cells are
// pasted with OpenImageIO's ImageBufAlgo::paste and labelled with render_text.
#include <ccm/renderers/image.hpp>
#include <ccm/renderers/text.hpp>
#include <filesystem>
#include <string>
#include <vector>

namespace ccm::render {

struct SheetCell {
  Image image;        // may be empty: the cell stays blank (a missing frame)
  std::string label;  // caption under the picture; newlines allowed
};

struct ContactSheet {
  std::string title;                         // optional, across the top
  std::vector<std::string> row_labels;       // one per row (e.g. "LBS", "CCM")
  std::vector<std::string> column_labels;    // one per column (e.g. "90 deg")
  std::vector<std::vector<SheetCell>> rows;  // rows[r][c]
};

struct SheetStyle {
  int font_size = 16;
  int caption_font_size = 13;
  int padding = 8;
  Rgb background = {1.0f, 1.0f, 1.0f};
  Rgb ink = {0.0f, 0.0f, 0.0f};
  std::filesystem::path font = default_font();
};

// Throws LogicError when the grid is empty or ragged or its labels do not match it (the
// caller built it); InputError when no cell holds an image or the font is missing.
Image make_contact_sheet(const ContactSheet& sheet, const SheetStyle& style = {});

}  // namespace ccm::render
