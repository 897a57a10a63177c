#include "output_check.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>

namespace ccm::bench {

double max_distance(std::span<const Vec3> a, std::span<const Vec3> b) {
  if (a.size() != b.size()) return std::numeric_limits<double>::infinity();
  double worst = 0.0;
  for (std::size_t v = 0; v < a.size(); ++v) {
    const double d = (a[v] - b[v]).norm();
    if (!std::isfinite(d)) return std::numeric_limits<double>::infinity();
    worst = std::max(worst, d);
  }
  return worst;
}

std::optional<std::string> compare_positions(const std::string& what, std::span<const Vec3> actual,
                                             std::span<const Vec3> expected, double tolerance) {
  if (actual.size() != expected.size())
    return fmt::format("{}: {} positions, expected {}", what, actual.size(), expected.size());
  std::size_t worst_vertex = 0;
  double worst = 0.0;
  for (std::size_t v = 0; v < actual.size(); ++v) {
    const double d = (actual[v] - expected[v]).norm();
    if (!std::isfinite(d)) return fmt::format("{}: vertex {} is not finite", what, v);
    if (d > worst) {
      worst = d;
      worst_vertex = v;
    }
  }
  if (worst <= tolerance) return std::nullopt;
  return fmt::format("{}: vertex {} is {:.3g} from the expected position (tolerance {:.1g})", what,
                     worst_vertex, worst, tolerance);
}

}  // namespace ccm::bench
