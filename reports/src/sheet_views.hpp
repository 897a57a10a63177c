#pragma once
// The pictures of an animation that exist only for its contact sheets' columns: the close-up
// of the joint that moves most, for every method and the reference, and heat maps of each
// method's distance to the reference and of the edge strain on the surface. Rendered only in
// the sheets' columns and at a modest size, so they add little to the report's time. (internal)
#include <Eigen/Geometry>
#include <ccm/core/scene.hpp>
#include <ccm/renderers/camera.hpp>
#include <ccm/renderers/mesh_renderer.hpp>
#include <ccm/reports/report.hpp>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "background_writes.hpp"

namespace ccm::reports::detail {

// One row of the sheets: a method's frames, or the reference's.
struct SheetSubject {
  std::string label;                                // "lbs", ..., "reference"
  const std::vector<std::vector<Vec3>>* positions;  // per frame; an empty frame is skipped
  // Per frame: the faces to highlight (self-intersections), empty for none.
  std::vector<std::vector<std::uint32_t>> highlighted;
  std::vector<bool> skipped;          // per frame: failed, or no positions
  std::vector<std::string> captions;  // per frame
  bool is_reference = false;
};

struct SheetViewsInput {
  const Scene* scene = nullptr;
  const Animation* animation = nullptr;
  std::vector<SheetSubject> subjects;
  // Per frame: the reference shapes (empty when there is none) and the method-independent
  // shapes the close-up is framed on (the reference, else LBS).
  const std::vector<std::vector<Vec3>>* references = nullptr;
  const std::vector<std::vector<Vec3>>* framing = nullptr;
  std::vector<std::size_t> columns;  // frame indices
  std::vector<std::string> column_labels;
  render::View view = render::View::kSide;
  std::string view_name;
  Eigen::AlignedBox3d full_bounds;  // the animation's, as the full view is framed
  int max_size = 320;               // longer side of every picture
  int thumbnail_size = 160;
  double margin = 0.05;
  std::filesystem::path folder;  // the report folder
};

struct SheetViewsTimes {
  double render_s = 0.0;
  double write_s = 0.0;
};

// Writes the pictures and their sheets below input.folder/images/<scene>/<animation>/ (through
// `writes`: the files are complete once it is waited for) and returns the sheets written (in
// the order close-up, heat_distance, heat_strain). A picture that cannot be rendered
// (non-finite positions) leaves its cell blank. `times` gets the rendering; the writes' cost
// is writes.caller_seconds().
std::vector<ContactSheetRecord> render_sheet_views(const SheetViewsInput& input,
                                                   render::MeshRenderer& renderer,
                                                   BackgroundWrites& writes,
                                                   SheetViewsTimes& times);

}  // namespace ccm::reports::detail
