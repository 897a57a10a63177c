#pragma once
// The paper's figures as contact sheets: which animation and view each is drawn on, at which
// poses, with which methods as rows. A table, so that a figure is added or changed here and
// not inside the code that assembles sheets (animation_sheets.cpp). (internal)
#include <string>
#include <string_view>
#include <vector>

namespace ccm::reports::detail {

struct PaperSheet {
  // The sheet's file is images/<scene>/<animation>/<name>_<view>.png, its record's view
  // "<name> <view>".
  std::string_view name;
  // After "<scene>: " in the sheet's title.
  std::string_view title;
  std::string_view animation;
  std::string_view view;
  // Columns: the animation's frames at whole multiples of this angle.
  double angle_step_deg = 0.0;
  // Rows: the methods of `candidates` the run has, in this order; with `first_only`, only the
  // first of them the run has (a figure of one method, with a fallback).
  std::vector<std::string_view> candidates;
  bool first_only = false;
};

// In the order their sheets are written and listed.
const std::vector<PaperSheet>& paper_sheets();

// The rows of `sheet` for a run of `methods`.
std::vector<std::string> paper_sheet_rows(const PaperSheet& sheet,
                                          const std::vector<std::string>& methods);

// The frames (indices into `angles_deg`) that are whole multiples of the sheet's angle step.
std::vector<std::size_t> paper_sheet_frames(const PaperSheet& sheet,
                                            const std::vector<double>& angles_deg);

}  // namespace ccm::reports::detail
