#pragma once
// Private to validators: every pair of axis-aligned boxes that intersect (closed boxes:
// touching counts), which is the candidate-pair step of the self-intersection test. It
// finds the same pairs as CGAL's box_self_intersection_d with closed boxes, through a
// uniform grid: on an even mesh each box meets a handful of cells and each cell a handful of
// boxes, so the pass is linear, where the segment tree sorts (docs/bench.md has the
// figures). Boxes spanning many cells (a long cap triangle) are kept apart.
#include <ccm/core/geometry_types.hpp>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

namespace ccm::validators::detail {

struct AxisBox {
  Vec3 low, high;
};

// Pairs (i, j), i < j, of boxes that intersect, each once, in a fixed order (the result does
// not depend on the thread count). Boxes with a non-finite corner must not be passed.
std::vector<std::pair<std::uint32_t, std::uint32_t>> overlapping_box_pairs(
    std::span<const AxisBox> boxes);

}  // namespace ccm::validators::detail
