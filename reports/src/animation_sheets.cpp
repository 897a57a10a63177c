#include "animation_sheets.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <ccm/deform/lbs.hpp>
#include <ccm/reports/interrupt.hpp>
#include <chrono>
#include <cmath>

#include "contact_sheet_builder.hpp"
#include "paper_sheets.hpp"
#include "viewer_assets.hpp"
#include "viewer_data.hpp"

namespace ccm::reports::detail {

namespace {

// One of the paper's figures (paper_sheets.hpp) of this view of this animation, from the same
// thumbnails as the main sheet. Writes nothing when the run has none of its methods, the
// animation none of its poses, or every frame of it failed.
void write_paper_sheet(const PaperSheet& paper, const AnimationSheetInput& input,
                       const std::filesystem::path& folder, std::vector<ContactSheetRecord>& sheets,
                       BackgroundWrites& writes) {
  const std::vector<std::size_t> frames = paper_sheet_frames(paper, input.angles_deg);
  const std::vector<std::string> rows = paper_sheet_rows(paper, input.methods);
  if (frames.empty() || rows.empty()) return;
  std::vector<std::string> labels;
  for (const std::size_t f : frames) labels.push_back(input.column_labels[f]);
  ContactSheetBuilder builder(fmt::format("{}: {}", input.scene, paper.title), rows, labels,
                              kThumbnailSize);
  for (std::size_t m = 0; m < input.methods.size(); ++m) {
    const auto row = std::find(rows.begin(), rows.end(), input.methods[m]);
    if (row == rows.end()) continue;
    for (std::size_t c = 0; c < frames.size(); ++c)
      if (const render::Image* image = input.thumbnail(m, frames[c]))
        builder.add(static_cast<std::size_t>(row - rows.begin()), c, *image,
                    input.record(m, frames[c]));
  }
  if (builder.empty()) return;
  const std::string path =
      fmt::format("images/{}/{}/{}_{}.png", input.scene, input.animation, paper.name, input.view);
  writes.png(builder.assemble(), folder / path);
  sheets.push_back(
      {input.scene, input.animation, fmt::format("{} {}", paper.name, input.view), path});
}

}  // namespace

void write_animation_sheets(const AnimationSheetInput& input, const std::filesystem::path& folder,
                            std::vector<ContactSheetRecord>& sheets, BackgroundWrites& writes) {
  const std::vector<std::string>& methods = input.methods;
  const std::size_t frame_count = input.column_labels.size();
  std::vector<std::string> rows = methods;
  rows.push_back("reference");
  std::vector<std::string> sheet_labels;
  std::vector<int> column_of(frame_count, -1);
  for (std::size_t c = 0; c < input.columns.size(); ++c) {
    sheet_labels.push_back(input.column_labels[input.columns[c]]);
    column_of[input.columns[c]] = static_cast<int>(c);
  }
  ContactSheetBuilder sheet(fmt::format("{} / {} / {}", input.scene, input.animation, input.view),
                            rows, sheet_labels, kThumbnailSize);
  for (std::size_t m = 0; m < methods.size(); ++m)
    for (std::size_t f = 0; f < frame_count; ++f) {
      if (column_of[f] < 0) continue;
      const render::Image* image = input.thumbnail(m, f);
      if (!image) continue;  // a failed frame leaves its cell blank
      sheet.add(m, static_cast<std::size_t>(column_of[f]), *image, input.record(m, f));
    }
  for (std::size_t c = 0; c < input.columns.size(); ++c)
    if (const render::Image* image = input.thumbnail(methods.size(), input.columns[c]))
      sheet.add(methods.size(), c, *image, input.reference_caption(input.columns[c]));
  const std::string sheet_path =
      fmt::format("images/{}/{}/contact_sheet_{}.png", input.scene, input.animation, input.view);
  throw_if_interrupted();
  // A sheet whose every frame failed has nothing to show (and none is listed).
  if (!sheet.empty()) {
    writes.png(sheet.assemble(), folder / sheet_path);
    sheets.push_back({input.scene, input.animation, input.view, sheet_path});
  }
  for (const PaperSheet& paper : paper_sheets())
    if (paper.animation == input.animation && paper.view == input.view)
      write_paper_sheet(paper, input, folder, sheets, writes);
}

Eigen::AlignedBox3d animation_box(const Rig& rig, const Animation& animation,
                                  const std::vector<std::vector<Vec3>>& references,
                                  std::vector<std::vector<Vec3>>& lbs_frames) {
  Eigen::AlignedBox3d bounds;
  for (const std::vector<Vec3>& frame : references)
    for (const Vec3& p : frame) bounds.extend(p);
  if (bounds.isEmpty())
    for (const Vec3& p : rig.bind_mesh.positions) bounds.extend(p);
  lbs_frames.clear();
  for (const Frame& frame : animation.frames) {
    if (!references.empty() && !references.front().empty()) break;
    std::vector<Vec3>& lbs = lbs_frames.emplace_back(rig.bind_mesh.vertex_count());
    LinearBlendSkinning(rig).deform(frame.pose, lbs);
    for (const Vec3& p : lbs) bounds.extend(p);
  }
  return bounds;
}

std::vector<std::size_t> viewer_frames(std::size_t frame_count, std::size_t rows,
                                       std::size_t vertices,
                                       const std::vector<std::size_t>& columns) {
  if (frame_count * rows * vertices * 3 > kViewerFullValueLimit) return columns;
  std::vector<std::size_t> shown(frame_count);
  for (std::size_t f = 0; f < frame_count; ++f) shown[f] = f;
  return shown;
}

void write_animation_views(const AnimationViewsInput& input, render::MeshRenderer& renderer,
                           const std::filesystem::path& folder, std::string& viewer_scripts,
                           Report& report, BackgroundWrites& writes, SheetViewsTimes& times) {
  const Scene& scene = *input.scene;
  const Animation& animation = *input.animation;
  const std::vector<std::vector<Vec3>>& references = *input.subjects.back().positions;
  SheetViewsInput views;
  views.scene = &scene;
  views.animation = &animation;
  views.subjects = input.subjects;
  views.references = &references;
  views.framing = references.empty() || references.front().empty() ? input.lbs_frames : &references;
  views.columns = input.columns;
  for (const std::size_t f : input.columns) views.column_labels.push_back(input.column_labels[f]);
  views.view_name = input.view_name;
  views.view = render::parse_view(input.view_name);
  views.full_bounds = input.bounds;
  views.max_size = kSheetViewSize;
  views.thumbnail_size = kThumbnailSize;
  views.margin = kFramingMargin;
  views.folder = folder;
  for (ContactSheetRecord& record : render_sheet_views(views, renderer, writes, times))
    report.contact_sheets.push_back(std::move(record));

  // The 3D viewer's data.
  if (viewer_scripts.empty()) {
    const auto start = std::chrono::steady_clock::now();
    const std::string why_not = install_viewer_scripts(folder);
    viewer_scripts = why_not.empty() ? "ok" : why_not;
    times.write_s +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  if (viewer_scripts == "ok") {
    const std::vector<std::size_t> shown =
        viewer_frames(animation.frames.size(), input.subjects.size(),
                      scene.rig.bind_mesh.vertex_count(), input.columns);
    std::vector<std::string> labels;
    for (const std::size_t f : shown) labels.push_back(input.column_labels[f]);
    const std::string path = fmt::format("viewer/data/{}_{}.js", scene.name, animation.name);
    // Reads the rows' positions: they outlive the writes (the caller waits for them first).
    writes.run([&bind = scene.rig.bind_mesh, subjects = input.subjects, shown,
                labels = std::move(labels), file = folder / path,
                key = fmt::format("{}/{}", scene.name, animation.name)] {
      write_viewer_data(file, key, bind, subjects, shown, labels);
    });
    report.viewers.push_back({scene.name, animation.name, path});
  } else {
    ++report.warnings["viewer_without_three_js"];
  }
}

}  // namespace ccm::reports::detail
