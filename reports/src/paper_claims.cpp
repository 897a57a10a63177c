#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <ccm/reports/frame_label.hpp>
#include <ccm/reports/frame_range.hpp>
#include <ccm/reports/paper_claims.hpp>
#include <cmath>
#include <limits>
#include <map>

namespace ccm::reports {
namespace {

// The runs of one scene: method -> its runs (one per animation).
using SceneRuns = std::map<std::string, std::vector<const RunRecord*>>;

const RunRecord* run_of(const SceneRuns& runs, const std::string& method,
                        const std::string& animation) {
  const auto it = runs.find(method);
  if (it == runs.end()) return nullptr;
  for (const RunRecord* run : it->second)
    if (run->animation == animation) return run;
  return nullptr;
}

// The worst (largest) score of a method over the claim's frames.
struct Extreme {
  std::optional<double> value;
  std::string where;
  std::string null_reason;
  std::size_t frames = 0;
};

template <typename Score>
Extreme largest(const SceneRuns& runs, const std::string& method, const FrameRange& range,
                Score&& score) {
  Extreme extreme;
  const auto it = runs.find(method);
  if (it == runs.end()) return extreme;
  for (const RunRecord* run : it->second) {
    for (const FrameRecord& frame : run->frames) {
      if (!in_range(range, *run, frame)) continue;
      ++extreme.frames;
      const std::optional<double> value = score(*run, frame);
      if (!value) {
        if (extreme.null_reason.empty())
          extreme.null_reason = fmt::format("{} @ {} has no value", run->animation,
                                            frame_label(frame, is_clip(*run)));
        continue;
      }
      if (!extreme.value || *value > *extreme.value) {
        extreme.value = value;
        extreme.where = fmt::format("{} @ {}", run->animation, frame_label(frame, is_clip(*run)));
      }
    }
  }
  if (extreme.frames == 0) extreme.null_reason = "no frame in the claim's range";
  return extreme;
}

std::optional<double> volume_loss(const RunRecord&, const FrameRecord& frame) {
  const auto ratio = frame_metric(frame, "volume_ratio");
  if (!ratio) return std::nullopt;
  return std::abs(*ratio - 1.0);
}

// The same frame of another method's run of the same animation.
const FrameRecord* paired_frame(const SceneRuns& runs, const std::string& method,
                                const RunRecord& run, const FrameRecord& frame) {
  const RunRecord* other = run_of(runs, method, run.animation);
  if (!other) return nullptr;
  for (const FrameRecord& candidate : other->frames)
    if (candidate.index == frame.index) return &candidate;
  return nullptr;
}

class ClaimEvaluation {
 public:
  ClaimEvaluation(const ClaimSpec& claim, const std::string& scene, const SceneRuns& runs)
      : claim_(claim), runs_(runs) {
    record_.scene = scene;
    record_.method = fmt::format("{}", fmt::join(claim.methods, ", "));
    record_.check = claim.id;
    record_.kind = CheckKind::kClaim;
    record_.statement = claim.statement;
    bool clip = false;
    for (const auto& [method, method_runs] : runs)
      for (const RunRecord* run : method_runs) clip = clip || is_clip(*run);
    record_.range = describe_range(claim.range, clip);
  }

  CheckRecord evaluate() {
    std::vector<std::string> needed = claim_.methods;
    if (!claim_.against.empty()) needed.push_back(claim_.against);
    for (const std::string& method : needed)
      if (!runs_.count(method)) return skip(fmt::format("{} is not in this run", method));
    switch (claim_.kind) {
      case ClaimKind::kVolumeKept:
        return volume_kept();
      case ClaimKind::kFewerSampleVertices:
        return fewer_sample_vertices();
      case ClaimKind::kLessCollapse:
        return less_collapse();
      case ClaimKind::kCusp:
        return cusp();
      case ClaimKind::kVolumeLike:
        return volume_like();
      case ClaimKind::kSmootherJoint:
        return smoother_joint();
    }
    return skip("unknown claim kind");
  }

 private:
  CheckRecord skip(const std::string& reason) {
    record_.outcome = CheckOutcome::kSkipped;
    record_.message = "not evaluated: " + reason;
    return record_;
  }
  CheckRecord verdict(bool holds, std::optional<double> margin, std::string message) {
    record_.outcome = holds ? CheckOutcome::kPass : CheckOutcome::kFail;
    record_.margin = margin;
    record_.message = std::move(message);
    return record_;
  }

  CheckRecord volume_kept() {
    std::vector<std::string> parts;
    bool holds = true;
    double margin = std::numeric_limits<double>::infinity();
    std::optional<double> against_loss;
    if (!claim_.against.empty()) {
      const Extreme against = largest(runs_, claim_.against, claim_.range, volume_loss);
      if (!against.value) return skip(fmt::format("{}: {}", claim_.against, against.null_reason));
      against_loss = against.value;
      parts.push_back(fmt::format("{} loses {:.2f} % (at {})", claim_.against,
                                  100.0 * *against.value, against.where));
    }
    for (const std::string& method : claim_.methods) {
      const Extreme own = largest(runs_, method, claim_.range, volume_loss);
      if (!own.value) return skip(fmt::format("{}: {}", method, own.null_reason));
      const bool within = *own.value <= claim_.max_loss;
      const bool less = !against_loss || *own.value < *against_loss;
      holds = holds && within && less;
      margin = std::min(margin, claim_.max_loss - *own.value);
      parts.push_back(fmt::format("{} worst {:.2f} % (at {}){}{}", method, 100.0 * *own.value,
                                  own.where, within ? "" : ", beyond the limit",
                                  less ? "" : fmt::format(", not less than {}", claim_.against)));
    }
    return verdict(holds, margin,
                   fmt::format("volume within {:g} % of bind: {}", 100.0 * claim_.max_loss,
                               fmt::join(parts, "; ")));
  }

  std::optional<std::size_t> sample_vertices(const std::string& method) const {
    for (const RunRecord* run : runs_.at(method))
      if (run->sample_vertices) return run->sample_vertices;
    return std::nullopt;
  }

  CheckRecord fewer_sample_vertices() {
    const auto against = sample_vertices(claim_.against);
    if (!against) return skip(fmt::format("{} reports no sample vertices", claim_.against));
    std::vector<std::string> parts;
    bool holds = true;
    double margin = std::numeric_limits<double>::infinity();
    for (const std::string& method : claim_.methods) {
      const auto own = sample_vertices(method);
      if (!own) return skip(fmt::format("{} reports no sample vertices", method));
      holds = holds && *own <= static_cast<std::size_t>(claim_.max_vertices) && *own < *against;
      margin = std::min(margin, static_cast<double>(claim_.max_vertices) - *own);
      parts.push_back(fmt::format("{} {}", method, *own));
    }
    return verdict(holds, margin,
                   fmt::format("sculpted vertices: {} (at most {}), {} {}", fmt::join(parts, ", "),
                               claim_.max_vertices, claim_.against, *against));
  }

  CheckRecord less_collapse() {
    std::vector<std::string> parts;
    bool holds = true;
    double margin = std::numeric_limits<double>::infinity();
    for (const std::string& method : claim_.methods) {
      // The smallest lead of `method` over `against` (joint ratio, higher is wider).
      const Extreme deficit =
          largest(runs_, method, claim_.range,
                  [&](const RunRecord& run, const FrameRecord& frame) -> std::optional<double> {
                    const FrameRecord* other = paired_frame(runs_, claim_.against, run, frame);
                    if (!other) return std::nullopt;
                    const auto own = frame_metric(frame, "joint_min_distance_ratio");
                    const auto theirs = frame_metric(*other, "joint_min_distance_ratio");
                    if (!own || !theirs) return std::nullopt;
                    return *theirs - *own;
                  });
      if (!deficit.value) return skip(fmt::format("{}: {}", method, deficit.null_reason));
      const double lead = -*deficit.value;
      holds = holds && lead > 0.0;
      margin = std::min(margin, lead);
      parts.push_back(fmt::format("{} leads {} by at least {:.4f} (at {}, over {} frames)", method,
                                  claim_.against, lead, deficit.where, deficit.frames));
    }
    return verdict(holds, margin,
                   fmt::format("joint_min_distance_ratio: {}", fmt::join(parts, "; ")));
  }

  CheckRecord cusp() {
    std::vector<std::string> parts;
    bool holds = true;
    for (const std::string& method : claim_.methods) {
      // The flattest frame (the crease the claim needs everywhere in the range) ...
      const Extreme flattest =
          largest(runs_, method, claim_.range,
                  [](const RunRecord&, const FrameRecord& frame) -> std::optional<double> {
                    const auto dihedral = frame_metric(frame, "max_dihedral_deg");
                    if (!dihedral) return std::nullopt;
                    return -*dihedral;
                  });
      // ... and the frame that passes through itself most beyond the reference.
      const Extreme extra =
          largest(runs_, method, claim_.range,
                  [](const RunRecord&, const FrameRecord& frame) -> std::optional<double> {
                    const auto own = frame_metric(frame, "self_intersections");
                    const auto reference = frame_metric(frame, "reference_self_intersections");
                    if (!own || !reference) return std::nullopt;
                    return *own - *reference;
                  });
      if (!flattest.value) return skip(fmt::format("{}: {}", method, flattest.null_reason));
      if (!extra.value)
        return skip(fmt::format("{}: self-intersections beside the reference's: {}", method,
                                extra.null_reason));
      const double sharpest_min = -*flattest.value;
      const bool creased = sharpest_min >= claim_.min_dihedral_deg;
      const bool clean = *extra.value <= claim_.max_extra_pairs;
      holds = holds && creased && clean;
      parts.push_back(fmt::format(
          "{}: crease of at least {:.1f} deg (at {}; needs {:g}), at most {:g} self-intersecting "
          "pairs beyond the reference's (at {}; allowed {})",
          method, sharpest_min, flattest.where, claim_.min_dihedral_deg,
          std::max(0.0, *extra.value), extra.where, claim_.max_extra_pairs));
    }
    return verdict(holds, std::nullopt, fmt::format("{}", fmt::join(parts, "; ")));
  }

  // The largest value of `score(own frame, against's frame)` over the claim's frames.
  template <typename Score>
  Extreme largest_against(const std::string& method, Score&& score) const {
    return largest(runs_, method, claim_.range,
                   [&](const RunRecord& run, const FrameRecord& frame) -> std::optional<double> {
                     const FrameRecord* other = paired_frame(runs_, claim_.against, run, frame);
                     if (!other) return std::nullopt;
                     return score(frame, *other);
                   });
  }

  CheckRecord volume_like() {
    std::vector<std::string> parts;
    bool holds = true;
    double margin = std::numeric_limits<double>::infinity();
    for (const std::string& method : claim_.methods) {
      const Extreme gap =
          largest_against(method, [](const FrameRecord& own, const FrameRecord& theirs) {
            const auto a = frame_metric(own, "volume_ratio");
            const auto b = frame_metric(theirs, "volume_ratio");
            return a && b ? std::optional<double>(std::abs(*a - *b)) : std::nullopt;
          });
      const Extreme extra =
          largest_against(method, [](const FrameRecord& own, const FrameRecord& theirs) {
            const auto a = frame_metric(own, "self_intersections");
            const auto b = frame_metric(theirs, "self_intersections");
            return a && b ? std::optional<double>(*a - *b) : std::nullopt;
          });
      if (!gap.value) return skip(fmt::format("{}: {}", method, gap.null_reason));
      if (!extra.value) return skip(fmt::format("{}: {}", method, extra.null_reason));
      const bool within = *gap.value <= claim_.max_loss;
      const bool fewer = *extra.value <= 0.0;
      holds = holds && within && fewer;
      margin = std::min(margin, claim_.max_loss - *gap.value);
      parts.push_back(fmt::format(
          "{}: volume ratio at most {:.3f} % from {}'s (at {}; allowed {:g} %){}, at most {:g} "
          "self-intersecting pairs more than {} (at {}){}",
          method, 100.0 * *gap.value, claim_.against, gap.where, 100.0 * claim_.max_loss,
          within ? "" : ", beyond the limit", *extra.value, claim_.against, extra.where,
          fewer ? "" : ", more"));
    }
    return verdict(holds, margin, fmt::format("{}", fmt::join(parts, "; ")));
  }

  CheckRecord smoother_joint() {
    std::vector<std::string> parts;
    bool holds = true;
    double margin = std::numeric_limits<double>::infinity();
    for (const std::string& method : claim_.methods) {
      // The smallest lead in fold angle over `against` (lower max_dihedral_deg is smoother).
      const Extreme deficit =
          largest_against(method, [](const FrameRecord& own, const FrameRecord& theirs) {
            const auto a = frame_metric(own, "max_dihedral_deg");
            const auto b = frame_metric(theirs, "max_dihedral_deg");
            return a && b ? std::optional<double>(*a - *b) : std::nullopt;
          });
      if (!deficit.value) return skip(fmt::format("{}: {}", method, deficit.null_reason));
      const double lead = -*deficit.value;
      holds = holds && lead > 0.0;
      margin = std::min(margin, lead);
      parts.push_back(
          fmt::format("{} folds the joint less than {} by at least {:.2f} deg (at {}, "
                      "over {} frames)",
                      method, claim_.against, lead, deficit.where, deficit.frames));
    }
    return verdict(holds, margin, fmt::format("max_dihedral_deg: {}", fmt::join(parts, "; ")));
  }

  const ClaimSpec& claim_;
  const SceneRuns& runs_;
  CheckRecord record_;
};

}  // namespace

std::vector<CheckRecord> evaluate_claims(const Report& report,
                                         const std::vector<ClaimSpec>& claims) {
  std::vector<std::string> scenes;
  std::map<std::string, SceneRuns> by_scene;
  for (const RunRecord& run : report.runs) {
    if (!by_scene.count(run.scene)) scenes.push_back(run.scene);
    by_scene[run.scene][run.method].push_back(&run);
  }
  std::vector<CheckRecord> records;
  for (const ClaimSpec& claim : claims)
    for (const std::string& scene : scenes) {
      if (!claim.scenes.empty() &&
          std::find(claim.scenes.begin(), claim.scenes.end(), scene) == claim.scenes.end())
        continue;
      // A claim about an animation the scene does not have is not about this scene.
      const SceneRuns& runs = by_scene[scene];
      bool any_frame = false;
      for (const auto& [method, method_runs] : runs)
        for (const RunRecord* run : method_runs)
          any_frame = any_frame || takes_animation(claim.range, *run);
      if (!any_frame) continue;
      records.push_back(ClaimEvaluation(claim, scene, runs).evaluate());
    }
  return records;
}

}  // namespace ccm::reports
