// The one translation unit that compiles CGAL's Polygon Mesh Processing (volume, orientation,
// self-intersections, hole filling, Hausdorff, AABB distances). Keep it that way: CGAL 5.5
// is header-only and each extra unit costs minutes of compile time on the CI machine.
#include "surface_geometry.hpp"

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/border.h>
#include <CGAL/Polygon_mesh_processing/distance.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Polygon_mesh_processing/triangulate_hole.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/helpers.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>

namespace ccm::validators::detail {
namespace {

namespace PMP = CGAL::Polygon_mesh_processing;
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using SurfaceMesh = CGAL::Surface_mesh<Point>;
using VertexIndex = SurfaceMesh::Vertex_index;
using FaceIndex = SurfaceMesh::Face_index;
using Primitive = CGAL::AABB_face_graph_triangle_primitive<SurfaceMesh>;
using AabbTree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;

// The parallel self-intersection test when CGAL was built with TBB (it is: the target links
// CGAL::TBB_support); sequential otherwise. The face list is sorted afterwards, so the result
// does not depend on the thread schedule.
using SelfIntersectionConcurrency = CGAL::Parallel_if_available_tag;

}  // namespace

struct SurfaceGeometry::Impl {
  SurfaceMesh mesh;
  // Surface_mesh face index -> position in the triangle list (faces it refused are skipped).
  std::vector<std::uint32_t> face_to_triangle;
  std::size_t rejected = 0;
  std::size_t isolated = 0;
};

SurfaceGeometry::SurfaceGeometry(std::span<const Triangle> triangles, std::size_t vertex_count)
    : impl_(std::make_unique<Impl>()) {
  SurfaceMesh& m = impl_->mesh;
  m.reserve(static_cast<SurfaceMesh::size_type>(vertex_count),
            static_cast<SurfaceMesh::size_type>(3 * triangles.size() / 2),
            static_cast<SurfaceMesh::size_type>(triangles.size()));
  for (std::size_t v = 0; v < vertex_count; ++v) m.add_vertex(Point(0, 0, 0));
  impl_->face_to_triangle.reserve(triangles.size());
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    const Triangle& tri = triangles[t];
    const FaceIndex f = m.add_face(VertexIndex(tri[0]), VertexIndex(tri[1]), VertexIndex(tri[2]));
    if (f == SurfaceMesh::null_face()) {
      ++impl_->rejected;
      continue;
    }
    impl_->face_to_triangle.push_back(static_cast<std::uint32_t>(t));
  }
  // Vertices on no face (an imported mesh's strays, a removed cap's centre) are marked
  // removed: CGAL's volume and orientation code assumes every vertex has a halfedge and
  // crashes otherwise. Removal without garbage collection keeps every index in place.
  std::vector<VertexIndex> isolated;
  for (const VertexIndex v : m.vertices())
    if (m.is_isolated(v)) isolated.push_back(v);
  for (const VertexIndex v : isolated) m.remove_vertex(v);
  impl_->isolated = isolated.size();
}

SurfaceGeometry::SurfaceGeometry(const SurfaceGeometry& other)
    : impl_(std::make_unique<Impl>(*other.impl_)) {}

SurfaceGeometry::~SurfaceGeometry() = default;

std::size_t SurfaceGeometry::rejected_faces() const {
  return impl_->rejected;
}
std::size_t SurfaceGeometry::isolated_vertices() const {
  return impl_->isolated;
}
std::size_t SurfaceGeometry::face_count() const {
  return impl_->mesh.number_of_faces();
}

void SurfaceGeometry::set_points(std::span<const Vec3> points) {
  auto& pmap = impl_->mesh.points();
  for (std::size_t v = 0; v < points.size(); ++v)
    pmap[VertexIndex(static_cast<SurfaceMesh::size_type>(v))] =
        Point(points[v].x(), points[v].y(), points[v].z());
}

bool SurfaceGeometry::is_closed() const {
  return CGAL::is_closed(impl_->mesh);
}

bool SurfaceGeometry::does_bound_a_volume() const {
  return PMP::does_bound_a_volume(impl_->mesh);
}

double SurfaceGeometry::signed_volume() const {
  return PMP::volume(impl_->mesh);
}

SelfIntersections SurfaceGeometry::self_intersections(std::size_t face_limit) const {
  const SurfaceMesh& m = impl_->mesh;
  const auto all = faces(m);
  const auto end = std::next(
      all.begin(), static_cast<std::ptrdiff_t>(std::min<std::size_t>(face_limit, face_count())));
  std::vector<std::pair<FaceIndex, FaceIndex>> pairs;
  PMP::self_intersections<SelfIntersectionConcurrency>(CGAL::make_range(all.begin(), end), m,
                                                       std::back_inserter(pairs));
  SelfIntersections result;
  for (const auto& [a, b] : pairs) {
    // CGAL reports a collinear (degenerate) face as a pair with itself.
    if (a == b) {
      ++result.degenerate_faces;
      continue;
    }
    ++result.pairs;
    result.faces.push_back(impl_->face_to_triangle[static_cast<std::size_t>(a)]);
    result.faces.push_back(impl_->face_to_triangle[static_cast<std::size_t>(b)]);
  }
  std::sort(result.faces.begin(), result.faces.end());
  result.faces.erase(std::unique(result.faces.begin(), result.faces.end()), result.faces.end());
  return result;
}

std::vector<Triangle> SurfaceGeometry::hole_filling_triangles() const {
  SurfaceMesh m = impl_->mesh;  // filled on a copy: this geometry keeps its own faces
  std::vector<SurfaceMesh::Halfedge_index> borders;
  PMP::extract_boundary_cycles(m, std::back_inserter(borders));
  std::vector<FaceIndex> patch;
  for (const auto h : borders) PMP::triangulate_hole(m, h, std::back_inserter(patch));
  std::vector<Triangle> triangles;
  triangles.reserve(patch.size());
  for (const FaceIndex f : patch) {
    Triangle t{};
    int k = 0;
    for (const VertexIndex v : CGAL::vertices_around_face(m.halfedge(f), m))
      if (k < 3) t[k++] = static_cast<std::uint32_t>(v.idx());
    triangles.push_back(t);
  }
  return triangles;
}

double SurfaceGeometry::symmetric_hausdorff(const SurfaceGeometry& other,
                                            double error_bound) const {
  return PMP::bounded_error_symmetric_Hausdorff_distance<CGAL::Sequential_tag>(
      impl_->mesh, other.impl_->mesh, error_bound);
}

std::vector<double> SurfaceGeometry::distances_to_surface(std::span<const Vec3> queries,
                                                          std::size_t face_limit) const {
  const SurfaceMesh& m = impl_->mesh;
  const auto all = faces(m);
  const auto end = std::next(
      all.begin(), static_cast<std::ptrdiff_t>(std::min<std::size_t>(face_limit, face_count())));
  std::vector<double> distances;
  distances.reserve(queries.size());
  if (all.begin() == end) {
    distances.assign(queries.size(), std::numeric_limits<double>::infinity());
    return distances;
  }
  // No accelerate_distance_queries(): its k-d tree costs more to build than a handful of
  // joint-centre queries save.
  AabbTree tree(all.begin(), end, m);
  for (const Vec3& q : queries)
    distances.push_back(std::sqrt(tree.squared_distance(Point(q.x(), q.y(), q.z()))));
  return distances;
}

}  // namespace ccm::validators::detail
