#include <fmt/format.h>

#include <ccm/core/errors.hpp>
#include <ccm/core/skin_weights.hpp>
#include <cmath>
#include <limits>

namespace ccm {

SkinWeights SkinWeights::from_lists(const std::vector<std::vector<Influence>>& per_vertex,
                                    std::size_t bone_count, WeightPolicy policy,
                                    const std::string& source, WarningLog* warnings) {
  SkinWeights w;
  w.bone_count_ = bone_count;
  w.offsets_.reserve(per_vertex.size() + 1);
  w.offsets_.push_back(0);
  for (std::size_t v = 0; v < per_vertex.size(); ++v) {
    double sum = 0.0;
    const std::size_t first = w.influences_.size();
    for (const Influence& inf : per_vertex[v]) {
      if (inf.bone >= bone_count)
        throw WeightError(fmt::format("{}: vertex {}: bone index {} out of range ({} bones)",
                                      source, v, inf.bone, bone_count));
      if (!std::isfinite(inf.weight))
        throw WeightError(
            fmt::format("{}: vertex {}: weight for bone {} is not finite", source, v, inf.bone));
      if (inf.weight < 0.0)
        throw WeightError(fmt::format("{}: vertex {}: weight {} for bone {} is negative", source, v,
                                      inf.weight, inf.bone));
      if (inf.weight == 0.0) continue;
      sum += inf.weight;
      w.influences_.push_back(inf);
    }
    if (w.influences_.size() == first)
      throw WeightError(
          fmt::format("{}: vertex {}: no influence with a positive weight", source, v));
    // Finite weights can still overflow their sum; normalising by it would zero them all.
    if (!std::isfinite(sum))
      throw WeightError(
          fmt::format("{}: vertex {}: weights sum to {}, cannot normalise", source, v, sum));
    if (std::abs(sum - 1.0) > kSumTolerance) {
      if (policy == WeightPolicy::kStrict)
        throw WeightError(
            fmt::format("{}: vertex {}: weights sum to {:.9g}, not 1", source, v, sum));
      if (warnings)
        warnings->add("weights_normalised",
                      fmt::format("{}: vertex {}: weights summed to {:.9g}", source, v, sum));
    }
    // Normalise even within tolerance so that sums are 1 to rounding: the bind pose is then
    // reproduced to the last bits.
    for (std::size_t k = first; k < w.influences_.size(); ++k) w.influences_[k].weight /= sum;
    if (w.influences_.size() > std::numeric_limits<std::uint32_t>::max())
      throw WeightError(fmt::format("{}: too many influences", source));
    w.offsets_.push_back(static_cast<std::uint32_t>(w.influences_.size()));
  }
  return w;
}

Influence SkinWeights::dominant(std::size_t vertex) const {
  Influence best{};
  best.weight = -1.0;
  for (const Influence& inf : of(vertex))
    if (inf.weight > best.weight) best = inf;
  return best;
}

}  // namespace ccm
