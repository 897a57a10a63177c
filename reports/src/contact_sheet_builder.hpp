#pragma once
// Collects the frames of one scene/animation/view into a contact sheet (methods as rows,
// poses as columns). Frames are kept as thumbnails only, so a long sweep at 512x512 does not
// hold every full-size picture in memory. (internal)
#include <ccm/renderers/contact_sheet.hpp>
#include <ccm/reports/report.hpp>
#include <filesystem>
#include <string>
#include <vector>

namespace ccm::reports::detail {

class ContactSheetBuilder {
 public:
  ContactSheetBuilder(std::string title, std::vector<std::string> row_labels,
                      std::vector<std::string> column_labels, int thumbnail_size);
  void add(std::size_t row, std::size_t column, const render::Image& frame,
           const FrameRecord& record);
  // The same with a caption of the caller's (a heat map's range, the reference's figures).
  void add(std::size_t row, std::size_t column, const render::Image& frame, std::string caption);
  render::Image assemble() const;
  void write(const std::filesystem::path& path) const;
  // No cell holds a picture yet (every frame failed): there is no sheet to write.
  bool empty() const { return cells_ == 0; }

 private:
  render::ContactSheet sheet_;
  int thumbnail_size_;
  std::size_t cells_ = 0;
};

// The caption of a cell: the key metrics of the frame.
std::string contact_sheet_caption(const FrameRecord& record);
// The same for the reference's row: its own volume ratio and self-intersections.
std::string reference_caption(const FrameRecord& record);

// Box-filtered copy whose longer side is `size` pixels (never enlarges).
render::Image downscale(const render::Image& image, int size);

}  // namespace ccm::reports::detail
