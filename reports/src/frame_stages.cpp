#include "frame_stages.hpp"

#include <fmt/format.h>

#include <set>

#include "frame_record_from_metrics.hpp"

namespace ccm::reports::detail {
namespace {

// The names add_reference_metrics sets in every frame.
constexpr const char* kReferenceMetrics[] = {
    "reference_volume_ratio", "reference_self_intersections", "reference_joint_min_distance_ratio",
    "reference_iterations",   "reference_residual",           "reference_inverted_tets"};

}  // namespace

void add_reference_metrics(const ReferenceFrame& reference, const validators::FrameMetrics* own,
                           FrameRecord& record) {
  auto put = [&](const char* name, std::optional<double> value, const std::string& reason) {
    record.metrics[name] = value;
    if (!value) record.null_reasons[name] = reason.empty() ? "undefined" : reason;
  };
  auto measured = [&](const char* name, const validators::Metric* metric) {
    if (!own) return put(name, std::nullopt, reference.reason);
    put(name, metric->value, metric->reason);
  };
  measured("reference_volume_ratio", own ? &own->volume_ratio : nullptr);
  measured("reference_self_intersections", own ? &own->self_intersections : nullptr);
  measured("reference_joint_min_distance_ratio", own ? &own->joint_min_distance_ratio : nullptr);
  const std::string not_solved = reference.reason.empty()
                                     ? "this kind of reference is not solved (no solver figures)"
                                     : reference.reason;
  put("reference_iterations", reference.iterations, not_solved);
  put("reference_residual", reference.residual, not_solved);
  put("reference_inverted_tets", reference.inverted_tets,
      reference.reason.empty() ? "this kind of reference has no volume mesh" : reference.reason);
}

void null_failed_frames(RunRecord& record) {
  FrameRecord standard;
  add_frame_metrics(validators::FrameMetrics{}, standard);
  std::set<std::string> names = {"non_finite_vertices"};
  for (const char* name : kReferenceMetrics) names.insert(name);
  for (const auto& [name, value] : standard.metrics) names.insert(name);
  for (const FrameRecord& frame : record.frames)
    if (!frame.failed())
      for (const auto& [name, value] : frame.metrics) names.insert(name);
  for (FrameRecord& frame : record.frames) {
    if (!frame.failed()) continue;
    frame.metrics.clear();
    frame.null_reasons.clear();
    frame.images.clear();
    const std::string reason =
        fmt::format("the frame failed at the {} stage: {}", frame.failed_stage, frame.error);
    for (const std::string& name : names) {
      frame.metrics[name] = std::nullopt;
      frame.null_reasons[name] = reason;
    }
  }
}

}  // namespace ccm::reports::detail
