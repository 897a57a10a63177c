#pragma once
// Private to validators: a triangle mesh held in CGAL's Surface_mesh (pimpl, so only
// surface_geometry.cpp compiles CGAL's Polygon Mesh Processing). The topology is fixed at
// construction; points are replaced per frame. Copying is cheap (flat arrays), which is how
// concurrent measure() calls each get their own mesh.
#include <ccm/core/geometry_types.hpp>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <utility>
#include <vector>

namespace ccm::validators::detail {

struct SelfIntersections {
  std::size_t pairs = 0;             // intersecting pairs of distinct faces
  std::size_t degenerate_faces = 0;  // collinear faces (CGAL cannot test these)
  std::vector<std::uint32_t> faces;  // triangle indices in a pair, ascending and unique
};

class SurfaceGeometry {
 public:
  // Adds the triangles in order; faces CGAL's halfedge structure refuses (non-manifold) are
  // counted in rejected_faces(). Points start at the origin until set_points().
  SurfaceGeometry(std::span<const Triangle> triangles, std::size_t vertex_count);
  SurfaceGeometry(const SurfaceGeometry& other);
  SurfaceGeometry& operator=(const SurfaceGeometry&) = delete;
  ~SurfaceGeometry();

  std::size_t rejected_faces() const;
  std::size_t isolated_vertices() const;  // on no face; left out of every CGAL computation
  std::size_t face_count() const;
  // The faces CGAL's structure holds, in its order (the triangles minus the refused ones).
  std::vector<Triangle> face_triangles() const;
  void set_points(std::span<const Vec3> points);

  bool is_closed() const;
  // Precondition: closed and free of self-intersections (CGAL's own precondition).
  bool does_bound_a_volume() const;
  double signed_volume() const;  // PMP::volume; positive when outward oriented
  // Pairs among the first `face_limit` faces (the original faces; caps come after).
  SelfIntersections self_intersections(std::size_t face_limit) const;
  // Triangulates every hole (no new vertices) and returns the new triangles.
  std::vector<Triangle> hole_filling_triangles() const;
  // Symmetric bounded-error Hausdorff distance to a mesh (sequential: deterministic).
  double symmetric_hausdorff(const SurfaceGeometry& other, double error_bound) const;
  // Distance from each query point to the first `face_limit` faces (CGAL AABB tree).
  std::vector<double> distances_to_surface(std::span<const Vec3> queries,
                                           std::size_t face_limit) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ccm::validators::detail
