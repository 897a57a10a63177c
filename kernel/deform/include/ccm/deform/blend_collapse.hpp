#pragma once
// How far LBS collapses a vertex: 1 - sqrt(det(sum_i w_i A_i) / sum_i w_i det(A_i)), where A_i
// are the linear parts of the vertex's skinning matrices. Two bones at weights w and 1 - w
// rotated by theta about a common axis blend to a matrix whose two singular values across the
// axis are |1 - w + w e^(i theta)| (cos(theta / 2) at w = 1/2) and 1 along it, so the measure
// is the fraction of the vertex's distance from the joint that LBS loses: 0 for a rigidly
// bound vertex or the bind pose, 1 - cos(theta / 2) at the middle of a hinge, the same for a
// twist (the candy wrapper). Scaled bones are divided out by the blended determinants; a
// blend that mirrors or flattens the vertex gives 1. CCM's sample clusters scale their
// correction by it (ccm.hpp).
#include <ccm/core/geometry_types.hpp>
#include <ccm/core/skin_weights.hpp>
#include <span>

namespace ccm {

// In [0, 1]; 0 when the influences are empty.
double blend_collapse(std::span<const Influence> influences, std::span<const Mat34> skinning);

}  // namespace ccm
