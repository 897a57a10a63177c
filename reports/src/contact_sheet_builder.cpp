#include "contact_sheet_builder.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <ccm/renderers/image_io.hpp>

namespace ccm::reports::detail {

ContactSheetBuilder::ContactSheetBuilder(std::string title, std::vector<std::string> row_labels,
                                         std::vector<std::string> column_labels, int thumbnail_size)
    : thumbnail_size_(thumbnail_size) {
  sheet_.title = std::move(title);
  sheet_.rows.assign(row_labels.size(), std::vector<render::SheetCell>(column_labels.size()));
  sheet_.row_labels = std::move(row_labels);
  sheet_.column_labels = std::move(column_labels);
}

void ContactSheetBuilder::add(std::size_t row, std::size_t column, const render::Image& frame,
                              const FrameRecord& record) {
  add(row, column, frame, contact_sheet_caption(record));
}

void ContactSheetBuilder::add(std::size_t row, std::size_t column, const render::Image& frame,
                              std::string caption) {
  render::SheetCell& cell = sheet_.rows.at(row).at(column);
  cell.image = downscale(frame, thumbnail_size_);
  cell.label = std::move(caption);
  ++cells_;
}

render::Image ContactSheetBuilder::assemble() const {
  return render::make_contact_sheet(sheet_);
}

void ContactSheetBuilder::write(const std::filesystem::path& path) const {
  render::write_png(assemble(), path, Overwrite::kYes);
}

namespace {

std::string caption(const FrameRecord& record, const std::string& volume,
                    const std::string& intersections) {
  auto text = [&](const std::string& name, const char* format) -> std::string {
    auto it = record.metrics.find(name);
    if (it == record.metrics.end() || !it->second) return "n/a";
    return fmt::format(fmt::runtime(format), *it->second);
  };
  return fmt::format("vol {}  SI {}", text(volume, "{:.3f}"), text(intersections, "{:.0f}"));
}

}  // namespace

std::string contact_sheet_caption(const FrameRecord& record) {
  return caption(record, "volume_ratio", "self_intersections");
}

std::string reference_caption(const FrameRecord& record) {
  return caption(record, "reference_volume_ratio", "reference_self_intersections");
}

render::Image downscale(const render::Image& image, int size) {
  const int longer = std::max(image.width, image.height);
  if (longer <= size) return image;
  const int factor = (longer + size - 1) / size;
  const int width = std::max(1, image.width / factor);
  const int height = std::max(1, image.height / factor);
  render::Image out(width, height);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      render::Rgb sum{0.0f, 0.0f, 0.0f};
      for (int dy = 0; dy < factor; ++dy)
        for (int dx = 0; dx < factor; ++dx) {
          const render::Rgb c = image.at(x * factor + dx, y * factor + dy);
          for (int k = 0; k < 3; ++k) sum[k] += c[k];
        }
      const float n = static_cast<float>(factor * factor);
      out.set(x, y, {sum[0] / n, sum[1] / n, sum[2] / n});
    }
  return out;
}

}  // namespace ccm::reports::detail
