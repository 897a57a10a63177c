#pragma once
// The contact sheets of one view of one animation: the sheet of the methods and the reference
// (rows) in the sheet's chosen columns (sheet_columns.hpp) and the paper's figures drawn on that
// view of that animation (paper_sheets.hpp: Fig. 2 and Fig. 3 on the side view of a bend). Built
// from the frames' thumbnails, by a run (which has them in memory) and by `merge` (which reads the
// shards' thumbnail files): one code path, so the two give the same pictures. (internal)
#include <Eigen/Geometry>
#include <ccm/core/scene.hpp>
#include <ccm/renderers/image.hpp>
#include <ccm/renderers/mesh_renderer.hpp>
#include <ccm/reports/report.hpp>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "sheet_views.hpp"

namespace ccm::reports::detail {

// Contact sheet cells: small enough that a 16-pose sweep of 4 methods stays readable.
inline constexpr int kThumbnailSize = 160;
// Room around the animation's box for methods that bulge or fold outside it.
inline constexpr double kFramingMargin = 0.06;
// Longer side of the close-ups and heat maps (sheet columns only): twice the thumbnail, so the
// thumbnails are box-filtered from 2x2 pixels.
inline constexpr int kSheetViewSize = 2 * kThumbnailSize;

struct AnimationSheetInput {
  std::string scene;
  std::string animation;
  std::string view;
  std::vector<std::string> methods;        // rows, in report order; then the reference's row
  std::vector<std::size_t> columns;        // the sheet's frames (sheet_columns)
  std::vector<std::string> column_labels;  // one per frame
  std::vector<double> angles_deg;          // one per frame
  // The thumbnail of row m, frame f (null: the frame has none, it failed; m ==
  // methods.size() is the reference, asked for in `columns` only) and a method's record (the
  // caption's metrics).
  std::function<const render::Image*(std::size_t m, std::size_t f)> thumbnail;
  std::function<const FrameRecord&(std::size_t m, std::size_t f)> record;
  std::function<std::string(std::size_t f)> reference_caption;
};

// Writes the sheets below `folder` through `writes` (complete once it is waited for) and
// appends their records, in the report's order.
void write_animation_sheets(const AnimationSheetInput& input, const std::filesystem::path& folder,
                            std::vector<ContactSheetRecord>& sheets, BackgroundWrites& writes);

// The box every picture of an animation is framed on: the reference shapes (not the methods'
// output: a change in one method must not move the camera of the others), else LBS's frames,
// which it then leaves in `lbs_frames` (method-independent as well), else the bind mesh.
Eigen::AlignedBox3d animation_box(const Rig& rig, const Animation& animation,
                                  const std::vector<std::vector<Vec3>>& references,
                                  std::vector<std::vector<Vec3>>& lbs_frames);

// The frames of an animation the 3D viewer shows: every frame, or the sheets' columns for a
// very large rig (`rows` subjects of `vertices` vertices).
std::vector<std::size_t> viewer_frames(std::size_t frame_count, std::size_t rows,
                                       std::size_t vertices,
                                       const std::vector<std::size_t>& columns);

// The close-ups, heat maps (sheet_views.hpp) and 3D viewer data of one animation, from its
// rows' positions: written by a run, and by `merge` from what the shards stored
// (thumbnail_file.hpp), through this one function.
struct AnimationViewsInput {
  const Scene* scene = nullptr;
  const Animation* animation = nullptr;
  // The methods in report order, then the reference (is_reference); positions of every frame
  // the sheets and the viewer show.
  std::vector<SheetSubject> subjects;
  std::vector<std::size_t> columns;                            // the sheets' frames
  std::vector<std::string> column_labels;                      // one per frame
  std::string view_name;                                       // the first of the scenario's views
  Eigen::AlignedBox3d bounds;                                  // animation_box
  const std::vector<std::vector<Vec3>>* lbs_frames = nullptr;  // animation_box's
};

// Writes below `folder` and appends to report.contact_sheets, report.viewers (or counts the
// warning viewer_without_three_js). `viewer_scripts` is "" before the first viewer of a report
// and then remembers whether its scripts could be installed. The files go through `writes`:
// the caller waits for it while the rows' positions are still alive.
void write_animation_views(const AnimationViewsInput& input, render::MeshRenderer& renderer,
                           const std::filesystem::path& folder, std::string& viewer_scripts,
                           Report& report, BackgroundWrites& writes, SheetViewsTimes& times);

}  // namespace ccm::reports::detail
