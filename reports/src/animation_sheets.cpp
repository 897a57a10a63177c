#include "animation_sheets.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <ccm/kernel/lbs.hpp>
#include <ccm/reports/interrupt.hpp>
#include <chrono>
#include <cmath>
#include <tuple>

#include "contact_sheet_builder.hpp"
#include "viewer_assets.hpp"
#include "viewer_data.hpp"

namespace ccm::reports::detail {

void write_animation_sheets(const AnimationSheetInput& input, const std::filesystem::path& folder,
                            std::vector<ContactSheetRecord>& sheets) {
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
  // The paper's figures, on the side view of a bend: Fig. 2 compares LBS, PSD and CCM across
  // the bend; Fig. 3 is CCM alone (its biceps bulge). Every 30 degrees, as far as the sweep
  // has such frames.
  const bool paper_figures = input.animation == "bend" && input.view == "side";
  std::vector<std::size_t> figure_frames;
  std::vector<std::string> figure_labels;
  for (std::size_t f = 0; f < frame_count; ++f) {
    const double a = input.angles_deg[f];
    if (std::abs(a / 30.0 - std::round(a / 30.0)) < 1e-9) {
      figure_frames.push_back(f);
      figure_labels.push_back(input.column_labels[f]);
    }
  }
  const auto figure_row = [&](const std::vector<std::string>& rows, const std::string& method) {
    const auto it = std::find(rows.begin(), rows.end(), method);
    return it == rows.end() ? -1 : static_cast<int>(it - rows.begin());
  };
  const auto has = [&](const char* method) {
    return std::find(methods.begin(), methods.end(), method) != methods.end();
  };
  std::vector<std::string> fig2_rows, fig3_rows;
  for (const char* wanted : {"lbs", "psd", "ccm"})
    if (has(wanted)) fig2_rows.push_back(wanted);
  // Fig. 2 is without bulging (CCM's default); Fig. 3 shows the bulge when the run has
  // ccm_bulge, else plain CCM.
  for (const char* wanted : {"ccm_bulge", "ccm"})
    if (fig3_rows.empty() && has(wanted)) fig3_rows.push_back(wanted);
  ContactSheetBuilder fig2(
      fmt::format("{}: the paper's Fig. 2 (LBS | PSD | CCM, side view)", input.scene), fig2_rows,
      figure_labels, kThumbnailSize);
  ContactSheetBuilder fig3(
      fmt::format("{}: the paper's Fig. 3 (CCM with the biceps bulge)", input.scene), fig3_rows,
      figure_labels, kThumbnailSize);
  for (std::size_t m = 0; m < methods.size(); ++m)
    for (std::size_t f = 0; f < frame_count; ++f) {
      const render::Image* image = input.thumbnail(m, f);
      if (!image) continue;  // a failed frame leaves its cells blank
      const FrameRecord& record = input.record(m, f);
      if (column_of[f] >= 0) sheet.add(m, static_cast<std::size_t>(column_of[f]), *image, record);
      const auto column = std::find(figure_frames.begin(), figure_frames.end(), f);
      if (paper_figures && column != figure_frames.end()) {
        const auto c = static_cast<std::size_t>(column - figure_frames.begin());
        if (const int r = figure_row(fig2_rows, methods[m]); r >= 0)
          fig2.add(static_cast<std::size_t>(r), c, *image, record);
        if (const int r = figure_row(fig3_rows, methods[m]); r >= 0)
          fig3.add(static_cast<std::size_t>(r), c, *image, record);
      }
    }
  for (std::size_t c = 0; c < input.columns.size(); ++c)
    if (const render::Image* image = input.thumbnail(methods.size(), input.columns[c]))
      sheet.add(methods.size(), c, *image, input.reference_caption(input.columns[c]));
  const std::string sheet_path =
      fmt::format("images/{}/{}/contact_sheet_{}.png", input.scene, input.animation, input.view);
  throw_if_interrupted();
  // A sheet whose every frame failed has nothing to show (and none is listed).
  if (!sheet.empty()) {
    sheet.write(folder / sheet_path);
    sheets.push_back({input.scene, input.animation, input.view, sheet_path});
  }
  if (!paper_figures || figure_frames.empty()) return;
  for (const auto& [builder, rows, name] :
       {std::tuple{&fig2, &fig2_rows, "paper_fig2"}, std::tuple{&fig3, &fig3_rows, "paper_fig3"}}) {
    if (rows->empty() || builder->empty()) continue;
    const std::string path =
        fmt::format("images/{}/{}/{}_{}.png", input.scene, input.animation, name, input.view);
    builder->write(folder / path);
    sheets.push_back({input.scene, input.animation, fmt::format("{} {}", name, input.view), path});
  }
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
                           Report& report, SheetViewsTimes& times) {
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
  for (ContactSheetRecord& record : render_sheet_views(views, renderer, times))
    report.contact_sheets.push_back(std::move(record));

  // The 3D viewer's data.
  const auto start = std::chrono::steady_clock::now();
  if (viewer_scripts.empty()) {
    const std::string why_not = install_viewer_scripts(folder);
    viewer_scripts = why_not.empty() ? "ok" : why_not;
  }
  if (viewer_scripts == "ok") {
    const std::vector<std::size_t> shown =
        viewer_frames(animation.frames.size(), input.subjects.size(),
                      scene.rig.bind_mesh.vertex_count(), input.columns);
    std::vector<std::string> labels;
    for (const std::size_t f : shown) labels.push_back(input.column_labels[f]);
    const std::string path = fmt::format("viewer/data/{}_{}.js", scene.name, animation.name);
    write_viewer_data(folder / path, fmt::format("{}/{}", scene.name, animation.name),
                      scene.rig.bind_mesh, input.subjects, shown, labels);
    report.viewers.push_back({scene.name, animation.name, path});
  } else {
    ++report.warnings["viewer_without_three_js"];
  }
  times.write_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace ccm::reports::detail
