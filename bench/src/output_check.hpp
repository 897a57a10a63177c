#pragma once
// The comparisons through which every benchmark checks its own output once before timing:
// a fast kernel that computes the wrong thing must fail, not win.
#include <ccm/core/geometry_types.hpp>
#include <optional>
#include <span>
#include <string>

namespace ccm::bench {

// Largest |a_v - b_v| over all vertices (infinity when a position is not finite).
double max_distance(std::span<const Vec3> a, std::span<const Vec3> b);

// Empty when every position of `actual` is within `tolerance` of `expected`; otherwise a
// message naming `what`, the worst vertex and the distance.
std::optional<std::string> compare_positions(const std::string& what, std::span<const Vec3> actual,
                                             std::span<const Vec3> expected, double tolerance);

}  // namespace ccm::bench
