#pragma once
// Private to validators: a uniform grid over the faces of a triangle mesh, for exact
// nearest-face queries that start from a known bound. Building it is one pass over the faces,
// far cheaper than an AABB tree (docs/bench.md, "The measuring after the shared-faces
// Hausdorff distance"), which is what the shared-faces Hausdorff distance needs: two fresh
// surfaces per frame, and only a few thousand queries, each with a close starting bound.
#include <ccm/core/geometry_types.hpp>
#include <cstdint>
#include <span>
#include <vector>

#include "cell_grid.hpp"

namespace ccm::validators::detail {

struct NearestFace {
  double distance;
  std::uint32_t face;
};

class FaceGrid {
 public:
  // Keeps references to both spans, which must outlive the grid. Indices must be in range.
  FaceGrid(std::span<const Triangle> faces, std::span<const Vec3> points);

  // The face nearest to p, given one no farther than `bound` (bound.distance may be
  // infinite). Every face closer than the bound is examined; of equally near faces the one
  // with the lowest index is returned, so the answer does not depend on the grid's layout.
  NearestFace nearest(const Vec3& p, NearestFace bound) const;

  double distance_to_face(const Vec3& p, std::uint32_t face) const;
  // `face` in place of `best` when nearer to p, or as near with a lower index: the rule of
  // nearest(), for callers that try faces of their own.
  void consider(const Vec3& p, std::uint32_t face, NearestFace& best) const;

 private:
  struct Box {
    Vec3 low, high;
  };
  double squared_distance_to_box(const Vec3& p, const Box& box) const;

  std::span<const Triangle> faces_;
  std::span<const Vec3> points_;
  CellGrid grid_;
  std::vector<std::uint32_t> cell_start_;  // CSR: faces of cell c in [start[c], start[c+1])
  std::vector<std::uint32_t> cell_faces_;
  // Faces whose box spans many cells (a cap's long fan triangles): kept out of the cells and
  // tested against their own box on every query.
  std::vector<std::uint32_t> large_faces_;
  std::vector<Box> large_boxes_;
};

}  // namespace ccm::validators::detail
