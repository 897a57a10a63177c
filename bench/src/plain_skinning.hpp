#pragma once
// Plain, single-threaded LBS and DQS written independently of the kernel's hot loops, so a
// benchmark can prove once that the fast kernel it times computes the right positions.
#include <ccm/core/rig.hpp>
#include <span>
#include <vector>

namespace ccm::bench {

// v' = sum_i w_i (S_i v): transforms by each bone first, then blends the points.
std::vector<Vec3> plain_linear_blend_skinning(const Rig& rig, const Pose& pose);
// The same loop into `out` (one position per vertex): the baseline_lbs benchmark times it.
void plain_linear_blend_skinning(const Rig& rig, const Pose& pose, std::span<Vec3> out);

// Per vertex: blend the bones' dual quaternions written out with Eigen's quaternions (none of
// the kernel's DQS code), convert to a rotation and a translation and apply them.
std::vector<Vec3> plain_dual_quaternion_skinning(const Rig& rig, const Pose& pose);

}  // namespace ccm::bench
