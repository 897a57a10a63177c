#pragma once
// Baseline regression checks: metrics with direction-aware tolerances, images with
// OpenImageIO's comparison, and every scene/method/animation/frame that appeared or vanished.
#include <ccm/reports/report.hpp>
#include <ccm/reports/scenario.hpp>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace ccm::reports {

enum class Verdict { kRegression, kImprovement, kChanged };
const char* to_string(Verdict verdict);

struct MetricChange {
  std::string run;  // "scene/method/animation"
  int frame = 0;
  double angle_deg = 0.0;
  std::string metric;
  std::optional<double> baseline;
  std::optional<double> current;
  double allowed = 0.0;  // max(abs, rel * |baseline|)
  Verdict verdict = Verdict::kChanged;
};

struct ImageChange {
  std::string run;
  int frame = 0;
  std::string view;
  std::string baseline_path;  // absolute
  std::string current_path;   // relative to the current report folder
  std::string diff_path;      // relative to the current report folder; empty when identical
  bool passed = true;
  // A copy of the baseline image inside the current report (compare/baseline/...), so the
  // comparison page keeps working when the baseline moves; empty if it could not be copied.
  std::string baseline_copy_path;
  bool warned = false;
  std::size_t failing_pixels = 0;
  double max_error = 0.0;
  std::string summary;
};

// Something present on one side only. `missing` true: in the baseline, not in the current
// run (a regression: coverage was lost); false: new in the current run (reported only).
struct PresenceChange {
  std::string what;  // "run" or "frame" or "metric" or "image"
  std::string item;  // e.g. "arm/ccm/twist" or "arm/ccm/twist frame 3"
  bool missing = true;
};

// A frame that failed (a stage threw) in either report; its metrics and images are not
// compared. A regression when it failed in CURRENT but not in the baseline (or is new there);
// one that failed in both is reported as still failing, one that failed only in the baseline
// as recovered.
struct FailedFrameChange {
  std::string run;
  int frame = 0;
  double angle_deg = 0.0;
  std::string stage;  // of the current failure (of the baseline's when only that one failed)
  std::string error;
  bool failed_in_baseline = false;
  bool failed_in_current = false;

  bool regression() const { return failed_in_current && !failed_in_baseline; }
  const char* verdict() const {
    return regression() ? "regression" : failed_in_current ? "still_failing" : "recovered";
  }
};

// A check or claim whose outcome differs from the baseline's. A regression when it has an
// unexpected result now (fail, xpass) and had none in the baseline: a claim that held and no
// longer does is a regression even when every metric moved within its tolerance. A check the
// baseline did not have (a run new in CURRENT) is reported, never a regression.
struct VerdictChange {
  std::string item;                      // "cylinder claim volume_kept", "arm/ccm volume"
  std::optional<CheckOutcome> baseline;  // none: not in the baseline
  CheckOutcome current = CheckOutcome::kPass;
  std::string message;  // the current measured values

  bool regression() const {
    auto unexpected = [](CheckOutcome o) {
      return o == CheckOutcome::kFail || o == CheckOutcome::kUnexpectedPass;
    };
    return baseline && unexpected(current) && !unexpected(*baseline);
  }
};

struct ComparisonResult {
  std::string baseline_folder;
  std::string current_folder;
  std::size_t metrics_compared = 0;
  std::size_t images_compared = 0;
  std::vector<MetricChange> metric_changes;  // regressions, improvements, changes
  std::vector<ImageChange> images;           // only images that differ at all
  std::vector<PresenceChange> presence;
  std::vector<FailedFrameChange> failed_frames;
  std::vector<VerdictChange> verdicts;  // checks and claims whose outcome changed

  std::size_t regression_count() const;
  bool regressed() const { return regression_count() > 0; }
};

// The tolerance of a metric: exact entries first, then a per-joint metric borrows its
// all-joint entry ("elbow_min_distance_ratio" -> "joint_min_distance_ratio"); anything else
// must stay equal to 1e-9 (the run is deterministic). Timings are never compared.
MetricTolerance tolerance_for(const Tolerances& tolerances, const std::string& metric);
bool is_timing_metric(const std::string& metric);

// Compares CURRENT against BASELINE. Diff images are written under
// <current_folder>/compare/diff/. Throws InputError when an image cannot be read.
ComparisonResult compare_reports(const Report& baseline,
                                 const std::filesystem::path& baseline_folder,
                                 const Report& current, const std::filesystem::path& current_folder,
                                 const Tolerances& tolerances);

// The checks and claims of CURRENT whose outcome differs from BASELINE's (by scene, method
// and check; a claim by scene and id).
std::vector<VerdictChange> compare_verdicts(const Report& baseline, const Report& current);

std::string comparison_to_json_text(const ComparisonResult& result);

}  // namespace ccm::reports
