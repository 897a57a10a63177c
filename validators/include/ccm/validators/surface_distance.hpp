#pragma once
// The shape distance between two shapes of one mesh (a deformed frame and its reference share
// their faces): how far each vertex of one lies from the other's surface, in both directions.
// Unlike the vertex-to-vertex distance it does not care which point of the other surface is
// the vertex's counterpart, so a surface that only slides along itself (a limb whose skin
// moves along its length) is at distance 0: it measures shape alone.
#include <ccm/core/geometry_types.hpp>
#include <cstddef>
#include <memory>
#include <span>
#include <vector>

namespace ccm::validators {

// Both directions together, area weighted (a vertex weighs a third of the area of its faces in
// its own shape, so a finely meshed region does not outweigh a coarse one):
// rms = sqrt((sum_A w d^2 + sum_B w d^2) / (sum_A w + sum_B w)); max over both directions, of
// the vertices on at least one face. In the positions' units.
struct SurfaceDistance {
  double rms = 0.0;
  double max = 0.0;
};

class SurfaceDistances {
 public:
  // The faces both shapes share (indices below vertex_count; throws LogicError otherwise).
  // Only the faces around each vertex are prepared here; every query builds a grid over the
  // target shape, so nothing depends on a particular pair of shapes.
  SurfaceDistances(std::span<const Triangle> faces, std::size_t vertex_count);
  ~SurfaceDistances();
  SurfaceDistances(SurfaceDistances&&) noexcept;
  SurfaceDistances& operator=(SurfaceDistances&&) noexcept;

  // Distance from each vertex of `from` to the nearest point of the surface over `to` (the
  // same faces): exact (the nearest face of a uniform grid, point-triangle distance in double
  // precision), so independent of the thread count and of the order of the search. A vertex on
  // no face is measured too. Both spans have vertex_count() finite positions (LogicError on a
  // size mismatch); with no faces every distance is infinite.
  std::vector<double> to_surface(std::span<const Vec3> from, std::span<const Vec3> to) const;

  // Both directions (see SurfaceDistance). NaN rms when no face has a positive area.
  SurfaceDistance symmetric(std::span<const Vec3> a, std::span<const Vec3> b) const;

  std::size_t vertex_count() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace ccm::validators
