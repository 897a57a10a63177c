#pragma once
// The space in which PSD interpolates its samples: the rotation vectors (log map) of the
// local pose rotations of a set of non-root bones. A root's local rotation is the whole
// character's orientation, not a joint angle: leaving it out keeps corrective shapes
// unchanged under a rigid motion of the skeleton.
#include <Eigen/Core>
#include <ccm/core/rig.hpp>
#include <span>
#include <vector>

namespace ccm {

class PoseSpace {
 public:
  // The non-root bones that influence any of `vertices` (all non-root bones when none do).
  static PoseSpace for_vertices(const Rig& rig, std::span<const std::uint32_t> vertices);
  explicit PoseSpace(std::vector<int> bones) : bones_(std::move(bones)) {}

  const std::vector<int>& bones() const { return bones_; }
  std::size_t dimension() const { return 3 * bones_.size(); }
  // Three coordinates per bone: angle times axis of R_i's rotation, angle in [0, pi]. A local
  // transform with scale or translation contributes its rotation only.
  Eigen::VectorXd coordinates(const Pose& pose) const;

 private:
  std::vector<int> bones_;
};

}  // namespace ccm
