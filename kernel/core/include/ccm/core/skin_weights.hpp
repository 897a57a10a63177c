#pragma once
// Sparse per-vertex bone influences in compressed rows (one contiguous array for all
// vertices), validated once on construction so deformers never meet a bad weight.
#include <ccm/core/warnings.hpp>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace ccm {

struct Influence {
  std::uint32_t bone = 0;
  double weight = 0.0;
};

enum class WeightPolicy {
  kStrict,     // weights must sum to one within kSumTolerance, else WeightError
  kNormalise,  // rescale to sum one and count a "weights_normalised" warning per vertex
};

class SkinWeights {
 public:
  static constexpr double kSumTolerance = 1e-6;

  SkinWeights() = default;
  // Validates every vertex: at least one influence, bone index < bone_count, weights finite
  // and non-negative, sum one (or normalised under kNormalise). Throws WeightError naming
  // `source` and the vertex. Zero-weight influences are dropped.
  static SkinWeights from_lists(const std::vector<std::vector<Influence>>& per_vertex,
                                std::size_t bone_count, WeightPolicy policy,
                                const std::string& source, WarningLog* warnings = nullptr);

  std::size_t vertex_count() const { return offsets_.empty() ? 0 : offsets_.size() - 1; }
  std::size_t bone_count() const { return bone_count_; }
  std::span<const Influence> of(std::size_t vertex) const {
    return {influences_.data() + offsets_[vertex], influences_.data() + offsets_[vertex + 1]};
  }
  // The influence with the largest weight (the first one on ties).
  Influence dominant(std::size_t vertex) const;

  const std::vector<std::uint32_t>& offsets() const { return offsets_; }
  const std::vector<Influence>& influences() const { return influences_; }

 private:
  std::size_t bone_count_ = 0;
  std::vector<std::uint32_t> offsets_;
  std::vector<Influence> influences_;
};

}  // namespace ccm
