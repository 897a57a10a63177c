#include <ccm/deform/knot_parameterization.hpp>
#include <cmath>

namespace ccm {

std::vector<double> knot_parameters(std::span<const Vec3> knots, double alpha) {
  std::vector<double> t(knots.size(), 0.0);
  for (std::size_t k = 1; k < knots.size(); ++k)
    t[k] = t[k - 1] + knot_interval(knots[k - 1], knots[k], alpha);
  return t;
}

}  // namespace ccm
