#pragma once
// Private to validators: the as-rigid-as-possible energy of a deformed mesh relative to its
// bind shape (Sorkine and Alexa 2007, eq. 3), with the cotangent weights of the bind mesh
// and each vertex's optimal rotation. CGAL's Surface_mesh_deformation minimises this energy
// but keeps its own value private, so the convergence test recomputes it here.
#include <ccm/core/mesh.hpp>
#include <cstdint>
#include <span>
#include <vector>

namespace ccm::validators::detail {

class ArapEnergy {
 public:
  explicit ArapEnergy(const Mesh& bind);
  // E = sum_i sum_j w_ij |(p'_i - p'_j) - R_i (p_i - p_j)|^2, R_i the best rotation of i.
  double operator()(std::span<const Vec3> deformed) const;
  // The same sum restricted to the terms of `vertices` (in the given order).
  double partial(std::span<const std::uint32_t> vertices, std::span<const Vec3> deformed) const;
  // sum_ij w_ij |p_i - p_j|^2: the energy's natural scale (an energy below ~1e-14 of this
  // is a rigid motion, where a relative change means nothing).
  double scale() const { return scale_; }

 private:
  double vertex_term(std::size_t i, std::span<const Vec3> deformed) const;

  struct Spoke {
    std::uint32_t j;
    double w;
  };
  std::vector<Vec3> bind_;
  std::vector<std::uint32_t> offsets_;  // compressed rows of spokes per vertex
  std::vector<Spoke> spokes_;
  double scale_ = 0.0;
};

}  // namespace ccm::validators::detail
