#include "paper_sheets.hpp"

#include <algorithm>
#include <cmath>

namespace ccm::reports::detail {

const std::vector<PaperSheet>& paper_sheets() {
  // Both on the side view of a bend, every 30 degrees as far as the sweep has such frames.
  // Fig. 2 compares LBS, PSD and CCM across the bend, without bulging (CCM's default);
  // Fig. 3 is CCM alone with its biceps bulge: ccm_bulge when the run has it, else plain CCM.
  static const std::vector<PaperSheet> sheets = {
      {.name = "paper_fig2",
       .title = "the paper's Fig. 2 (LBS | PSD | CCM, side view)",
       .animation = "bend",
       .view = "side",
       .angle_step_deg = 30.0,
       .candidates = {"lbs", "psd", "ccm"},
       .first_only = false},
      {.name = "paper_fig3",
       .title = "the paper's Fig. 3 (CCM with the biceps bulge)",
       .animation = "bend",
       .view = "side",
       .angle_step_deg = 30.0,
       .candidates = {"ccm_bulge", "ccm"},
       .first_only = true},
  };
  return sheets;
}

std::vector<std::string> paper_sheet_rows(const PaperSheet& sheet,
                                          const std::vector<std::string>& methods) {
  std::vector<std::string> rows;
  for (const std::string_view wanted : sheet.candidates) {
    if (std::find(methods.begin(), methods.end(), wanted) == methods.end()) continue;
    rows.emplace_back(wanted);
    if (sheet.first_only) break;
  }
  return rows;
}

std::vector<std::size_t> paper_sheet_frames(const PaperSheet& sheet,
                                            const std::vector<double>& angles_deg) {
  std::vector<std::size_t> frames;
  for (std::size_t f = 0; f < angles_deg.size(); ++f) {
    const double steps = angles_deg[f] / sheet.angle_step_deg;
    if (std::abs(steps - std::round(steps)) < 1e-9) frames.push_back(f);
  }
  return frames;
}

}  // namespace ccm::reports::detail
