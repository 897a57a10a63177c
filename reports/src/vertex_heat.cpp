#include <fmt/format.h>

#include <algorithm>
#include <ccm/core/errors.hpp>
#include <ccm/reports/vertex_heat.hpp>
#include <ccm/validators/surface_distance.hpp>
#include <cmath>

namespace ccm::reports {

std::vector<double> vertex_surface_distances(const Mesh& bind, std::span<const Vec3> positions,
                                             std::span<const Vec3> reference, double unit) {
  if (positions.size() != bind.vertex_count() || reference.size() != bind.vertex_count())
    throw InputError(fmt::format(
        "vertex_surface_distances: {} positions and {} reference positions for a mesh of {} "
        "vertices",
        positions.size(), reference.size(), bind.vertex_count()));
  if (!(unit > 0.0)) throw InputError("vertex_surface_distances: the unit must be positive");
  // The faces around each vertex are prepared per call: one pass over the faces, small beside
  // the query itself.
  const validators::SurfaceDistances shape(bind.triangles, bind.vertex_count());
  std::vector<double> out = shape.to_surface(positions, reference);
  for (double& d : out) d /= unit;
  return out;
}

std::vector<double> vertex_edge_strain(const Mesh& bind, std::span<const Vec3> positions) {
  if (positions.size() != bind.vertex_count())
    throw InputError(fmt::format("vertex_edge_strain: {} positions for a mesh of {} vertices",
                                 positions.size(), bind.vertex_count()));
  std::vector<double> out(positions.size(), 0.0);
  // Each interior edge is seen from both of its triangles; the max makes that harmless.
  for (const Triangle& t : bind.triangles)
    for (int k = 0; k < 3; ++k) {
      const auto a = static_cast<std::size_t>(t[k]);
      const auto b = static_cast<std::size_t>(t[(k + 1) % 3]);
      const double rest = (bind.positions[a] - bind.positions[b]).norm();
      if (!(rest > 0.0)) continue;
      const double strain = std::abs((positions[a] - positions[b]).norm() / rest - 1.0);
      out[a] = std::max(out[a], strain);
      out[b] = std::max(out[b], strain);
    }
  return out;
}

double nice_scale_max(double largest) {
  if (!std::isfinite(largest) || largest <= 1e-6) return 1e-6;
  const double power = std::pow(10.0, std::floor(std::log10(largest)));
  for (double step : {1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 8.0, 10.0})
    if (step * power >= largest * (1.0 - 1e-12)) return step * power;
  return 10.0 * power;
}

}  // namespace ccm::reports
