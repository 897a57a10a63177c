#include <fmt/format.h>

#include <ccm/reports/frame_label.hpp>
#include <ccm/reports/quality_checks.hpp>
#include <cmath>
#include <map>

namespace ccm::reports {
namespace {

struct Worst {
  double value = 0.0;
  std::string where;  // "bend @ 150 deg"
  std::size_t defined = 0;
  std::size_t frames = 0;
  std::size_t count_over = 0;  // frames over a limit (self-intersections)
  std::string null_reason;
};

}  // namespace

std::vector<CheckRecord> evaluate_checks(const Report& report, const CheckSettings& settings) {
  // Group runs (one per animation) by scene and method, in report order.
  std::vector<std::pair<std::string, std::string>> order;
  std::map<std::pair<std::string, std::string>, std::vector<const RunRecord*>> groups;
  for (const RunRecord& run : report.runs) {
    auto key = std::make_pair(run.scene, run.method);
    if (!groups.count(key)) order.push_back(key);
    groups[key].push_back(&run);
  }
  std::vector<CheckRecord> checks;
  for (const auto& key : order) {
    Worst finite, volume, si, rms;
    std::size_t frame_count = 0;
    std::vector<std::string> failures;  // "bend @ 60 deg (validate: message)"
    for (const RunRecord* run : groups[key]) {
      const bool clip = is_clip(*run);
      for (const FrameRecord& frame : run->frames) {
        const std::string where = fmt::format("{} @ {}", run->animation, frame_label(frame, clip));
        ++frame_count;
        if (frame.failed())
          failures.push_back(fmt::format("{} ({}: {})", where, frame.failed_stage, frame.error));
        auto visit = [&](const std::string& name, Worst& worst, auto&& score) {
          ++worst.frames;
          auto it = frame.metrics.find(name);
          if (it == frame.metrics.end() || !it->second) {
            auto reason = frame.null_reasons.find(name);
            if (worst.null_reason.empty())
              worst.null_reason =
                  reason != frame.null_reasons.end() ? reason->second : "not measured";
            return;
          }
          const double value = score(*it->second);
          if (worst.defined == 0 || value > worst.value) {
            worst.value = value;
            worst.where = where;
          }
          ++worst.defined;
        };
        visit("non_finite_vertices", finite, [](double v) { return v; });
        visit("volume_ratio", volume, [](double v) { return std::abs(v - 1.0); });
        visit("self_intersections", si, [&](double v) {
          if (v > 0.0) ++si.count_over;
          return v;
        });
        visit("rms_to_reference", rms, [](double v) { return v; });
      }
    }
    auto add = [&](const std::string& check, const Worst& worst, bool passed,
                   const std::string& message) {
      CheckRecord record{key.first, key.second, check, passed, worst.defined == 0, message};
      if (record.skipped) {
        record.passed = true;
        record.message = "skipped: " + worst.null_reason;
      }
      checks.push_back(record);
    };
    std::string failed_list;
    for (const std::string& failure : failures)
      failed_list += (failed_list.empty() ? "" : "; ") + failure;
    checks.push_back({key.first, key.second, "frames", failures.empty(), false,
                      failures.empty() ? fmt::format("all {} frames completed", frame_count)
                                       : fmt::format("{} of {} frames failed: {}", failures.size(),
                                                     frame_count, failed_list)});
    add("finite", finite, finite.value == 0.0,
        finite.value == 0.0 ? "every vertex of every frame is finite"
                            : fmt::format("non-finite vertices at {}", finite.where));
    add("volume", volume, volume.value <= settings.max_volume_loss,
        fmt::format("worst |volume_ratio - 1| = {:.4f} at {} (limit {:g})", volume.value,
                    volume.where, settings.max_volume_loss));
    add("self_intersections", si,
        si.count_over <= static_cast<std::size_t>(settings.max_self_intersection_frames),
        fmt::format("{} of {} frames self-intersect (limit {}); worst {:g} pairs at {}",
                    si.count_over, si.frames, settings.max_self_intersection_frames, si.value,
                    si.where));
    add("distance_to_reference", rms, rms.value <= settings.max_rms_to_reference,
        fmt::format("worst rms_to_reference = {:.4f} limb radii at {} (limit {:g})", rms.value,
                    rms.where, settings.max_rms_to_reference));
  }
  return checks;
}

}  // namespace ccm::reports
