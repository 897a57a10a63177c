#pragma once
// Knot parameters of a Catmull-Rom / cardinal spline (Yuksel, Schaefer and Keyser 2009):
//   t_{k+1} = t_k + |P_{k+1} - P_k|^alpha
// alpha = 0 is uniform, 0.5 centripetal, 1 chord length (the paper's choice).
#include <ccm/core/geometry_types.hpp>
#include <cmath>
#include <span>
#include <vector>

namespace ccm {

namespace knot_alpha {
inline constexpr double kUniform = 0.0;
inline constexpr double kCentripetal = 0.5;
inline constexpr double kChordLength = 1.0;
}  // namespace knot_alpha

// |b - a|^alpha with 0^0 = 1, so a uniform interval never vanishes even on coincident knots.
// Chord length and centripetal intervals are 0 for coincident knots; callers must cope.
// Inline: CCM computes one per chain segment per frame.
inline double knot_interval(const Vec3& a, const Vec3& b, double alpha) {
  // The three named parameterisations avoid std::pow.
  if (alpha == knot_alpha::kUniform) return 1.0;
  const double chord = (b - a).norm();
  if (alpha == knot_alpha::kChordLength) return chord;
  if (alpha == knot_alpha::kCentripetal) return std::sqrt(chord);
  return chord == 0.0 ? 0.0 : std::pow(chord, alpha);
}

// t_0 = 0 and the running sum of knot_interval over consecutive knots.
std::vector<double> knot_parameters(std::span<const Vec3> knots, double alpha);

}  // namespace ccm
