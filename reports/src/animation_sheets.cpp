#include "animation_sheets.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <ccm/reports/interrupt.hpp>
#include <cmath>
#include <tuple>

#include "contact_sheet_builder.hpp"

namespace ccm::reports::detail {

void write_animation_sheets(const AnimationSheetInput& input, const std::filesystem::path& folder,
                            std::vector<ContactSheetRecord>& sheets) {
  const std::vector<std::string>& methods = input.methods;
  const std::size_t frame_count = input.column_labels.size();
  ContactSheetBuilder sheet(fmt::format("{} / {} / {}", input.scene, input.animation, input.view),
                            methods, input.column_labels, kThumbnailSize);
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
      sheet.add(m, f, *image, record);
      const auto column = std::find(figure_frames.begin(), figure_frames.end(), f);
      if (paper_figures && column != figure_frames.end()) {
        const auto c = static_cast<std::size_t>(column - figure_frames.begin());
        if (const int r = figure_row(fig2_rows, methods[m]); r >= 0)
          fig2.add(static_cast<std::size_t>(r), c, *image, record);
        if (const int r = figure_row(fig3_rows, methods[m]); r >= 0)
          fig3.add(static_cast<std::size_t>(r), c, *image, record);
      }
    }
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

}  // namespace ccm::reports::detail
