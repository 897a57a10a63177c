#include <ccm/kernel/knot_parameterization.hpp>
#include <cmath>

namespace ccm {

double knot_interval(const Vec3& a, const Vec3& b, double alpha) {
  // The three named parameterisations avoid std::pow: this runs per segment per frame.
  if (alpha == knot_alpha::kUniform) return 1.0;
  const double chord = (b - a).norm();
  if (alpha == knot_alpha::kChordLength) return chord;
  if (alpha == knot_alpha::kCentripetal) return std::sqrt(chord);
  return chord == 0.0 ? 0.0 : std::pow(chord, alpha);
}

std::vector<double> knot_parameters(std::span<const Vec3> knots, double alpha) {
  std::vector<double> t(knots.size(), 0.0);
  for (std::size_t k = 1; k < knots.size(); ++k)
    t[k] = t[k - 1] + knot_interval(knots[k - 1], knots[k], alpha);
  return t;
}

}  // namespace ccm
