#pragma once
// The contact sheets of one view of one animation: the sheet of every method x frame and,
// on the side view of a bend, the paper's Fig. 2 and Fig. 3. Built from the frames'
// thumbnails, by a run (which has them in memory) and by `merge` (which reads the shards'
// thumbnail files): one code path, so the two give the same pictures. (internal)
#include <ccm/renderers/image.hpp>
#include <ccm/reports/report.hpp>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace ccm::reports::detail {

// Contact sheet cells: small enough that a 16-pose sweep of 4 methods stays readable.
inline constexpr int kThumbnailSize = 160;

struct AnimationSheetInput {
  std::string scene;
  std::string animation;
  std::string view;
  std::vector<std::string> methods;        // rows, in report order
  std::vector<std::string> column_labels;  // one per frame
  std::vector<double> angles_deg;          // one per frame
  // The thumbnail of method m, frame f (null: the frame has none, it failed) and its record
  // (the caption's metrics).
  std::function<const render::Image*(std::size_t m, std::size_t f)> thumbnail;
  std::function<const FrameRecord&(std::size_t m, std::size_t f)> record;
};

// Writes the sheets below `folder` and appends their records, in the report's order.
void write_animation_sheets(const AnimationSheetInput& input, const std::filesystem::path& folder,
                            std::vector<ContactSheetRecord>& sheets);

}  // namespace ccm::reports::detail
