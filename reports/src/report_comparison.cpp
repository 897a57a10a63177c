#include <fmt/format.h>

#include <algorithm>
#include <ccm/core/errors.hpp>
#include <ccm/renderers/image_comparison.hpp>
#include <ccm/reports/metric_table.hpp>
#include <ccm/reports/report_comparison.hpp>
#include <ccm/reports/report_json.hpp>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <utility>

namespace ccm::reports {
namespace {

bool ends_with(const std::string& text, const std::string& suffix) {
  return text.size() >= suffix.size() &&
         text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// How much worse `current` is than `baseline` in the metric's direction (negative: better).
double worsening(Better better, double baseline, double current) {
  switch (better) {
    case Better::kLower:
      return current - baseline;
    case Better::kHigher:
      return baseline - current;
    case Better::kCloserToOne:
      return std::abs(current - 1.0) - std::abs(baseline - 1.0);
    case Better::kEqual:
      return std::abs(current - baseline);
  }
  return std::abs(current - baseline);
}

}  // namespace

const char* to_string(Verdict verdict) {
  switch (verdict) {
    case Verdict::kRegression:
      return "regression";
    case Verdict::kImprovement:
      return "improvement";
    case Verdict::kChanged:
      return "changed";
  }
  return "changed";
}

std::size_t ComparisonResult::regression_count() const {
  std::size_t count = 0;
  for (const MetricChange& change : metric_changes) count += change.verdict == Verdict::kRegression;
  for (const ImageChange& image : images) count += !image.passed;
  for (const PresenceChange& change : presence) count += change.missing;
  for (const FailedFrameChange& change : failed_frames) count += change.regression();
  for (const VerdictChange& change : verdicts) count += change.regression();
  return count;
}

bool is_timing_metric(const std::string& metric) {
  return metric == "frame_ms" || ends_with(metric, "_ms") || ends_with(metric, "_s");
}

MetricTolerance tolerance_for(const Tolerances& tolerances, const std::string& metric) {
  if (auto it = tolerances.metrics.find(metric); it != tolerances.metrics.end()) return it->second;
  // A joint's own value is judged as the metric over all joints is.
  for (const JointMetricInfo& joint : joint_metric_table()) {
    std::string suffix(1, '_');  // "_" + suffix, spelled so that GCC 12 sees no overlap
    suffix.append(joint.suffix);
    if (ends_with(metric, suffix)) {
      if (auto it = tolerances.metrics.find(std::string(joint.all_joints));
          it != tolerances.metrics.end())
        return it->second;
    }
  }
  // The reference's own figures are judged as the methods' same metrics are.
  for (const FrameMetricInfo& info : frame_metric_table())
    if (info.reference_has_own && metric == "reference_" + std::string(info.name))
      if (auto it = tolerances.metrics.find(std::string(info.name)); it != tolerances.metrics.end())
        return it->second;
  // How the solver got there is no quality: more iterations or a residual that differs within
  // the tolerance is no regression (the shapes' metrics say whether the reference changed).
  if (metric == "reference_iterations" || metric == "reference_residual")
    return {1e300, 0.0, Better::kLower};
  return {1e-9, 0.0, Better::kEqual};
}

ComparisonResult compare_reports(const Report& baseline,
                                 const std::filesystem::path& baseline_folder,
                                 const Report& current, const std::filesystem::path& current_folder,
                                 const Tolerances& tolerances) {
  ComparisonResult result;
  result.baseline_folder = baseline_folder.string();
  result.current_folder = current_folder.string();
  std::map<std::string, const RunRecord*> current_runs;
  for (const RunRecord& run : current.runs) current_runs[run.key()] = &run;
  std::map<std::string, const RunRecord*> baseline_runs;
  for (const RunRecord& run : baseline.runs) baseline_runs[run.key()] = &run;
  const auto failed_only_now = [&](const RunRecord& run, const FrameRecord& frame) {
    if (frame.failed())
      result.failed_frames.push_back(
          {run.key(), frame.index, frame.angle_deg, frame.failed_stage, frame.error, false, true});
  };
  for (const RunRecord& run : current.runs)
    if (!baseline_runs.count(run.key())) {
      result.presence.push_back({"run", run.key(), false});
      for (const FrameRecord& frame : run.frames) failed_only_now(run, frame);
    }

  render::ComparisonThresholds thresholds;
  thresholds.fail = tolerances.images.fail;
  thresholds.fail_percent = tolerances.images.fail_percent;
  thresholds.hard_fail = tolerances.images.hard_fail;
  thresholds.warn = tolerances.images.warn;

  for (const RunRecord& base_run : baseline.runs) {
    auto found = current_runs.find(base_run.key());
    if (found == current_runs.end()) {
      result.presence.push_back({"run", base_run.key(), true});
      continue;
    }
    const RunRecord& run = *found->second;
    const std::size_t frames = std::min(base_run.frames.size(), run.frames.size());
    for (std::size_t f = frames; f < base_run.frames.size(); ++f)
      result.presence.push_back({"frame", fmt::format("{} frame {}", run.key(), f), true});
    for (std::size_t f = frames; f < run.frames.size(); ++f) {
      result.presence.push_back({"frame", fmt::format("{} frame {}", run.key(), f), false});
      failed_only_now(run, run.frames[f]);
    }
    for (std::size_t f = 0; f < frames; ++f) {
      const FrameRecord& before = base_run.frames[f];
      const FrameRecord& after = run.frames[f];
      const std::string frame_name = fmt::format("{} frame {}", run.key(), f);
      if (std::abs(before.angle_deg - after.angle_deg) > 1e-9) {
        // Same index, different pose: the frames are not comparable at all.
        result.presence.push_back(
            {"frame", fmt::format("{} ({:g} deg in the baseline)", frame_name, before.angle_deg),
             true});
        continue;
      }
      if (before.failed() || after.failed()) {
        // Null metrics and absent images against numbers would only repeat the failure.
        const FrameRecord& failure = after.failed() ? after : before;
        result.failed_frames.push_back({run.key(), static_cast<int>(f), after.angle_deg,
                                        failure.failed_stage, failure.error, before.failed(),
                                        after.failed()});
        continue;
      }
      for (const auto& [metric, base_value] : before.metrics) {
        if (is_timing_metric(metric)) continue;
        auto it = after.metrics.find(metric);
        if (it == after.metrics.end()) {
          result.presence.push_back({"metric", fmt::format("{} {}", frame_name, metric), true});
          continue;
        }
        ++result.metrics_compared;
        const std::optional<double>& value = it->second;
        MetricChange change{run.key(), static_cast<int>(f), after.angle_deg,
                            metric,    base_value,          value,
                            0.0,       Verdict::kChanged};
        if (!base_value && !value) continue;
        if (base_value && !value) {
          change.verdict = Verdict::kRegression;  // a measurable frame became unmeasurable
        } else if (!base_value && value) {
          change.verdict = Verdict::kChanged;
        } else {
          const MetricTolerance tolerance = tolerance_for(tolerances, metric);
          change.allowed = std::max(tolerance.absolute, tolerance.relative * std::abs(*base_value));
          const double worse = worsening(tolerance.better, *base_value, *value);
          if (worse > change.allowed) {
            change.verdict = Verdict::kRegression;
          } else if (tolerance.better != Better::kEqual && -worse > change.allowed) {
            change.verdict = Verdict::kImprovement;
          } else {
            continue;  // within tolerance
          }
        }
        result.metric_changes.push_back(change);
      }
      for (const auto& [metric, value] : after.metrics)
        if (!before.metrics.count(metric) && !is_timing_metric(metric))
          result.presence.push_back({"metric", fmt::format("{} {}", frame_name, metric), false});

      for (const auto& [view, base_image] : before.images) {
        auto it = after.images.find(view);
        if (it == after.images.end()) {
          result.presence.push_back({"image", fmt::format("{} {}", frame_name, view), true});
          continue;
        }
        ++result.images_compared;
        const std::string diff_relative = "compare/diff/" + it->second;
        render::ImageComparison comparison;
        try {
          comparison =
              render::compare_image_files(current_folder / it->second, baseline_folder / base_image,
                                          thresholds, current_folder / diff_relative);
        } catch (const InputError& error) {
          // An image report.json lists but that is missing or cut short: the folder is broken.
          throw ReportError(
              fmt::format("{} (an image of a report folder: the folder is incomplete or corrupt)",
                          error.what()));
        }
        if (comparison.passed && comparison.failing_pixels == 0 && comparison.warning_pixels == 0 &&
            comparison.max_error == 0.0)
          continue;
        std::error_code ec;
        const bool diff_written = std::filesystem::exists(current_folder / diff_relative, ec);
        const std::string copy_relative = "compare/baseline/" + base_image;
        std::filesystem::create_directories((current_folder / copy_relative).parent_path(), ec);
        const bool copied = !ec && std::filesystem::copy_file(
                                       baseline_folder / base_image, current_folder / copy_relative,
                                       std::filesystem::copy_options::overwrite_existing, ec);
        ImageChange change;
        change.run = run.key();
        change.frame = static_cast<int>(f);
        change.view = view;
        change.baseline_path = (baseline_folder / base_image).string();
        change.current_path = it->second;
        change.diff_path = diff_written ? diff_relative : "";
        change.passed = comparison.passed;
        change.warned = comparison.warned;
        change.failing_pixels = comparison.failing_pixels;
        change.max_error = comparison.max_error;
        change.summary = comparison.summary;
        change.baseline_copy_path = copied && !ec ? copy_relative : "";
        result.images.push_back(std::move(change));
      }
    }
  }
  result.verdicts = compare_verdicts(baseline, current);
  return result;
}

namespace {

std::string verdict_item(const CheckRecord& check) {
  return check.kind == CheckKind::kClaim
             ? fmt::format("{} claim {}", check.scene, check.check)
             : fmt::format("{}/{} {}", check.scene, check.method, check.check);
}

}  // namespace

std::vector<VerdictChange> compare_verdicts(const Report& baseline, const Report& current) {
  std::map<std::string, const CheckRecord*> before;
  for (const CheckRecord& check : baseline.checks) before[verdict_item(check)] = &check;
  std::vector<VerdictChange> changes;
  for (const CheckRecord& check : current.checks) {
    // Failed frames are compared frame by frame (FailedFrameChange): their check would count
    // the same failure twice.
    if (check.kind == CheckKind::kIntegrity && check.check == "frames") continue;
    const auto it = before.find(verdict_item(check));
    // One that vanished is not listed: the runs it covered are, as presence changes.
    const std::optional<CheckOutcome> was =
        it == before.end() ? std::nullopt : std::optional(it->second->outcome);
    if (was == check.outcome) continue;
    changes.push_back({verdict_item(check), was, check.outcome, check.message});
  }
  return changes;
}

std::string comparison_to_json_text(const ComparisonResult& result) {
  using nlohmann::json;
  auto optional = [](const std::optional<double>& v) { return v ? json(*v) : json(); };
  json metrics = json::array();
  for (const MetricChange& c : result.metric_changes)
    metrics.push_back({{"run", c.run},
                       {"frame", c.frame},
                       {"angle_deg", c.angle_deg},
                       {"metric", c.metric},
                       {"baseline", optional(c.baseline)},
                       {"current", optional(c.current)},
                       {"allowed", c.allowed},
                       {"verdict", to_string(c.verdict)}});
  json images = json::array();
  for (const ImageChange& i : result.images)
    images.push_back({{"run", i.run},
                      {"frame", i.frame},
                      {"view", i.view},
                      {"baseline", i.baseline_path},
                      {"baseline_copy", i.baseline_copy_path},
                      {"current", i.current_path},
                      {"diff", i.diff_path},
                      {"verdict", i.passed ? (i.warned ? "warning" : "changed") : "regression"},
                      {"failing_pixels", i.failing_pixels},
                      {"max_error", i.max_error},
                      {"summary", i.summary}});
  json presence = json::array();
  for (const PresenceChange& p : result.presence)
    presence.push_back(
        {{"what", p.what}, {"item", p.item}, {"status", p.missing ? "missing" : "new"}});
  json failed_frames = json::array();
  for (const FailedFrameChange& c : result.failed_frames)
    failed_frames.push_back({{"run", c.run},
                             {"frame", c.frame},
                             {"angle_deg", c.angle_deg},
                             {"stage", c.stage},
                             {"error", c.error},
                             {"failed_in_baseline", c.failed_in_baseline},
                             {"failed_in_current", c.failed_in_current},
                             {"verdict", c.verdict()}});
  json verdicts = json::array();
  for (const VerdictChange& v : result.verdicts)
    verdicts.push_back({{"item", v.item},
                        {"baseline", v.baseline ? json(to_string(*v.baseline)) : json()},
                        {"current", to_string(v.current)},
                        {"message", v.message},
                        {"verdict", v.regression() ? "regression" : "changed"}});
  json root = {{"baseline", result.baseline_folder},
               {"current", result.current_folder},
               {"regressed", result.regressed()},
               {"regressions", result.regression_count()},
               {"metrics_compared", result.metrics_compared},
               {"images_compared", result.images_compared},
               {"metrics", metrics},
               {"images", images},
               {"presence", presence},
               {"failed_frames", failed_frames},
               {"verdicts", verdicts}};
  return root.dump(1) + "\n";
}

}  // namespace ccm::reports
