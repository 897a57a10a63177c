#pragma once
// Private to validators: the symmetric Hausdorff distance between two surfaces with the same
// faces (vertex i of one is vertex i of the other): a deformed frame and its reference shape.
// It keeps the contract of CGAL's bounded_error_symmetric_Hausdorff_distance (the result is
// a distance some point attains, at most error_bound below the true one) and follows the
// same idea (per-triangle bounds, refined where they leave the answer open), but the shared
// faces give it close bounds almost everywhere before any search: the faces around a
// vertex's own counterpart, and the counterpart face itself. docs/validators.md defines it
// and docs/bench.md has its figures; tests/validators/test_hausdorff_methods.cpp holds it
// within the error bound of CGAL's.
#include <ccm/core/geometry_types.hpp>
#include <cstdint>
#include <span>
#include <vector>

namespace ccm::validators::detail {

// The faces two surfaces share, and the faces around each vertex.
class SharedFaces {
 public:
  SharedFaces(std::vector<Triangle> faces, std::size_t vertex_count);

  std::span<const Triangle> faces() const { return faces_; }
  std::span<const std::uint32_t> faces_around(std::uint32_t vertex) const;
  std::size_t vertex_count() const { return start_.size() - 1; }

 private:
  std::vector<Triangle> faces_;
  std::vector<std::uint32_t> start_;  // CSR over vertices
  std::vector<std::uint32_t> around_;
};

// Both position sets have shared.vertex_count() entries; error_bound > 0, in their units.
// Returns a distance some point attains, at most error_bound below the true one.
double same_faces_symmetric_hausdorff(const SharedFaces& shared, std::span<const Vec3> a,
                                      std::span<const Vec3> b, double error_bound);

}  // namespace ccm::validators::detail
