#include <fmt/format.h>

#include <algorithm>
#include <ccm/reports/frame_label.hpp>
#include <ccm/reports/frame_range.hpp>
#include <ccm/reports/metric_table.hpp>
#include <ccm/reports/quality_checks.hpp>
#include <cmath>
#include <map>

namespace ccm::reports {
namespace {

using RunGroup = std::vector<const RunRecord*>;  // one scene x method, one run per animation

// The largest score over the frames of a range, and where it was.
struct Worst {
  double value = 0.0;
  std::string where;           // "bend @ 150 deg"
  std::size_t defined = 0;     // frames in range with a value
  std::size_t frames = 0;      // frames in range
  std::size_t count_over = 0;  // frames whose score is > 0 (self-intersection frames)
  std::string null_reason;
  bool clip = false;
};

// score(frame) -> nullopt when the frame has no value (its null reason is kept).
template <typename Score>
Worst worst_over(const RunGroup& runs, const FrameRange& range, const std::string& metric,
                 Score&& score) {
  Worst worst;
  for (const RunRecord* run : runs) {
    const bool clip = is_clip(*run);
    worst.clip = worst.clip || clip;
    for (const FrameRecord& frame : run->frames) {
      if (!in_range(range, *run, frame)) continue;
      ++worst.frames;
      const std::optional<double> value = score(*run, frame);
      if (!value) {
        if (worst.null_reason.empty()) {
          const auto reason = frame.null_reasons.find(metric);
          worst.null_reason = reason != frame.null_reasons.end()
                                  ? reason->second
                                  : fmt::format("{} not measured", metric);
        }
        continue;
      }
      if (*value > 0.0) ++worst.count_over;
      if (worst.defined == 0 || *value > worst.value) {
        worst.value = *value;
        worst.where = fmt::format("{} @ {}", run->animation, frame_label(frame, clip));
      }
      ++worst.defined;
    }
  }
  if (worst.frames == 0) worst.null_reason = "no frame in the check's range";
  return worst;
}

CheckRecord record_of(const std::string& scene, const std::string& method, const std::string& check,
                      CheckKind kind, CheckOutcome outcome, std::string message) {
  CheckRecord record;
  record.scene = scene;
  record.method = method;
  record.check = check;
  record.kind = kind;
  record.outcome = outcome;
  record.message = std::move(message);
  return record;
}

CheckRecord limit_record(const std::string& scene, const std::string& method,
                         const std::string& check, CheckKind kind, const LimitCheck& limit,
                         const Worst& worst, double measured, const std::string& message) {
  CheckRecord record;
  record.scene = scene;
  record.method = method;
  record.check = check;
  record.kind = kind;
  record.range = describe_range(limit.range, worst.clip);
  if (worst.defined == 0) {
    record.outcome = CheckOutcome::kSkipped;
    record.message = "skipped: " + worst.null_reason;
    return record;
  }
  record.margin = *limit.max - measured;
  record.outcome = measured <= *limit.max ? CheckOutcome::kPass : CheckOutcome::kFail;
  record.message = message;
  return record;
}

std::optional<double> volume_loss(const FrameRecord& frame) {
  const std::optional<double> ratio = frame_metric(frame, metric::kVolumeRatio);
  if (!ratio) return std::nullopt;
  return std::abs(*ratio - 1.0);
}

void apply_expectations(std::vector<CheckRecord>& checks,
                        const std::vector<ExpectedFailure>& expected) {
  for (CheckRecord& check : checks) {
    for (const ExpectedFailure& entry : expected) {
      if (entry.check != check.check || entry.method != check.method) continue;
      if (!entry.scene.empty() && entry.scene != check.scene) continue;
      check.expected_reason = entry.reason;
      if (check.outcome == CheckOutcome::kFail)
        check.outcome = CheckOutcome::kExpectedFailure;
      else if (check.outcome == CheckOutcome::kPass)
        check.outcome = CheckOutcome::kUnexpectedPass;
      break;
    }
  }
}

}  // namespace

std::vector<CheckRecord> evaluate_checks(const Report& report, const CheckSettings& settings) {
  // Group runs (one per animation) by scene and method, in report order.
  std::vector<std::pair<std::string, std::string>> order;
  std::map<std::pair<std::string, std::string>, RunGroup> groups;
  for (const RunRecord& run : report.runs) {
    auto key = std::make_pair(run.scene, run.method);
    if (!groups.count(key)) order.push_back(key);
    groups[key].push_back(&run);
  }
  const FrameRange every_frame;
  std::vector<CheckRecord> checks;
  for (const auto& key : order) {
    const auto& [scene, method] = key;
    const RunGroup& runs = groups[key];

    std::size_t frame_count = 0;
    std::vector<std::string> failures;  // "bend @ 60 deg (validate: message)"
    for (const RunRecord* run : runs)
      for (const FrameRecord& frame : run->frames) {
        ++frame_count;
        if (frame.failed())
          failures.push_back(fmt::format("{} @ {} ({}: {})", run->animation,
                                         frame_label(frame, is_clip(*run)), frame.failed_stage,
                                         frame.error));
      }
    std::string failed_list;
    for (const std::string& failure : failures)
      failed_list += (failed_list.empty() ? "" : "; ") + failure;
    CheckRecord frames = record_of(
        scene, method, "frames", CheckKind::kIntegrity,
        failures.empty() ? CheckOutcome::kPass : CheckOutcome::kFail,
        failures.empty()
            ? fmt::format("all {} frames completed", frame_count)
            : fmt::format("{} of {} frames failed: {}", failures.size(), frame_count, failed_list));
    frames.range = "every frame";
    checks.push_back(frames);

    const Worst finite = worst_over(runs, every_frame, "non_finite_vertices",
                                    [](const RunRecord&, const FrameRecord& frame) {
                                      return frame_metric(frame, "non_finite_vertices");
                                    });
    const LimitCheck none{0.0, {}};
    CheckRecord finite_record =
        limit_record(scene, method, "finite", CheckKind::kIntegrity, none, finite, finite.value,
                     finite.value == 0.0 ? "every vertex of every frame is finite"
                                         : fmt::format("non-finite vertices at {}", finite.where));
    finite_record.margin.reset();
    checks.push_back(finite_record);

    if (const LimitCheck& limit = settings.volume; limit.max) {
      const Worst worst =
          worst_over(runs, limit.range, "volume_ratio",
                     [](const RunRecord&, const FrameRecord& f) { return volume_loss(f); });
      checks.push_back(
          limit_record(scene, method, "volume", CheckKind::kAbsolute, limit, worst, worst.value,
                       fmt::format("worst |volume_ratio - 1| = {:.4f} at {} (limit {:g})",
                                   worst.value, worst.where, *limit.max)));
    }
    if (const LimitCheck& limit = settings.self_intersection_frames; limit.max) {
      const Worst worst = worst_over(runs, limit.range, "self_intersections",
                                     [](const RunRecord&, const FrameRecord& f) {
                                       return frame_metric(f, metric::kSelfIntersections);
                                     });
      const double frames_over = static_cast<double>(worst.count_over);
      checks.push_back(limit_record(
          scene, method, "self_intersection_frames", CheckKind::kAbsolute, limit, worst,
          frames_over,
          fmt::format("{} of {} frames self-intersect (limit {:g}); worst {:g} pairs at {}",
                      worst.count_over, worst.frames, *limit.max, worst.value, worst.where)));
    }
    if (const LimitCheck& limit = settings.distance_to_reference; limit.max) {
      // The shape distance: the vertex-to-vertex one also counts skin that slides along the
      // limb, which says nothing about the shape a viewer sees.
      const Worst worst = worst_over(runs, limit.range, "surface_distance_rms",
                                     [](const RunRecord&, const FrameRecord& f) {
                                       return frame_metric(f, metric::kSurfaceDistanceRms);
                                     });
      checks.push_back(limit_record(
          scene, method, "distance_to_reference", CheckKind::kRelative, limit, worst, worst.value,
          fmt::format("worst surface_distance_rms = {:.4f} limb radii at {} (limit {:g})",
                      worst.value, worst.where, *limit.max)));
    }
    if (const LimitCheck& limit = settings.volume_loss_vs_lbs; limit.max && method != "lbs") {
      const auto lbs_group = groups.find({scene, "lbs"});
      const Worst own =
          worst_over(runs, limit.range, "volume_ratio",
                     [](const RunRecord&, const FrameRecord& f) { return volume_loss(f); });
      if (lbs_group == groups.end()) {
        CheckRecord record = record_of(scene, method, "volume_loss_vs_lbs", CheckKind::kRelative,
                                       CheckOutcome::kSkipped, "skipped: lbs is not in this run");
        record.range = describe_range(limit.range, own.clip);
        checks.push_back(record);
      } else {
        const Worst lbs =
            worst_over(lbs_group->second, limit.range, "volume_ratio",
                       [](const RunRecord&, const FrameRecord& f) { return volume_loss(f); });
        Worst both = own;
        if (lbs.defined == 0) {
          both.defined = 0;
          both.null_reason = "lbs: " + lbs.null_reason;
        } else if (lbs.value <= 0.0) {
          both.defined = 0;
          both.null_reason = "lbs loses no volume in this range";
        }
        const double fraction = both.defined ? own.value / lbs.value : 0.0;
        checks.push_back(limit_record(
            scene, method, "volume_loss_vs_lbs", CheckKind::kRelative, limit, both, fraction,
            fmt::format("worst volume loss {:.4f} at {} = {:.3f} of LBS's {:.4f} at {} (limit "
                        "{:g})",
                        own.value, own.where, fraction, lbs.value, lbs.where, *limit.max)));
      }
    }
    if (const LimitCheck& limit = settings.self_intersections_vs_reference; limit.max) {
      const Worst worst =
          worst_over(runs, limit.range, "reference_self_intersections",
                     [](const RunRecord&, const FrameRecord& f) -> std::optional<double> {
                       const auto own = frame_metric(f, metric::kSelfIntersections);
                       const auto reference = frame_metric(f, "reference_self_intersections");
                       if (!own || !reference) return std::nullopt;
                       return *own - *reference;
                     });
      checks.push_back(limit_record(
          scene, method, "self_intersections_vs_reference", CheckKind::kRelative, limit, worst,
          worst.value,
          fmt::format("worst {:g} self-intersecting pairs beyond the reference's own at {} "
                      "(limit {:g})",
                      worst.value, worst.where, *limit.max)));
    }
  }
  apply_expectations(checks, settings.expected);
  return checks;
}

CheckTally tally_checks(const std::vector<CheckRecord>& checks) {
  CheckTally tally;
  for (const CheckRecord& check : checks) {
    switch (check.outcome) {
      case CheckOutcome::kPass:
        ++tally.pass;
        break;
      case CheckOutcome::kFail:
        ++tally.fail;
        break;
      case CheckOutcome::kExpectedFailure:
        ++tally.xfail;
        break;
      case CheckOutcome::kUnexpectedPass:
        ++tally.xpass;
        break;
      case CheckOutcome::kSkipped:
        ++tally.skipped;
        break;
    }
  }
  return tally;
}

}  // namespace ccm::reports
