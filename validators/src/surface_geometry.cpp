// The one translation unit that compiles CGAL's Polygon Mesh Processing (volume, orientation,
// self-intersections, hole filling, Hausdorff, AABB distances). Keep it that way: CGAL 5.5
// is header-only and each extra unit costs minutes of compile time on the CI machine.
#include "surface_geometry.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/FPU.h>
#include <CGAL/Interval_nt.h>
#include <CGAL/Polygon_mesh_processing/border.h>
#include <CGAL/Polygon_mesh_processing/distance.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Polygon_mesh_processing/triangulate_hole.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/helpers.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <iterator>
#include <limits>

#include "overlapping_boxes.hpp"
#include "touch_certificate.hpp"

namespace ccm::validators::detail {
namespace {

namespace PMP = CGAL::Polygon_mesh_processing;
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using SurfaceMesh = CGAL::Surface_mesh<Point>;
using VertexIndex = SurfaceMesh::Vertex_index;
using FaceIndex = SurfaceMesh::Face_index;

// CGAL's intervals for the certificate's second pass, under Protect_FPU_rounding only.
struct IntervalArithmetic {
  using Number = CGAL::Interval_nt<false>;
  static Number exact(double x) { return Number(x); }
  static bool positive(const Number& x) { return x.inf() > 0.0; }
  static bool negative(const Number& x) { return x.sup() < 0.0; }
  static double approximate(const Number& x) { return CGAL::to_double(x); }
  static Number lower(const Number& x, const Number& y) { return CGAL::min(x, y); }
  static Number upper(const Number& x, const Number& y) { return CGAL::max(x, y); }
};

}  // namespace

struct SurfaceGeometry::Impl {
  SurfaceMesh mesh;
  // Surface_mesh face index -> position in the triangle list (faces it refused are skipped).
  std::vector<std::uint32_t> face_to_triangle;
  // Surface_mesh face index -> its vertices (the self-intersection filter reads them flat).
  std::vector<std::array<std::uint32_t, 3>> face_vertices;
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
    impl_->face_vertices.push_back(tri);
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

std::vector<Triangle> SurfaceGeometry::face_triangles() const {
  return {impl_->face_vertices.begin(), impl_->face_vertices.end()};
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

// PMP::self_intersections' steps (CGAL 5.5): one box per face, collinear faces reported
// alone, the pairs of intersecting boxes, and do_faces_intersect on each. Two steps differ,
// neither in its answer: the box pairs come from a grid (overlapping_boxes.hpp, the same
// pairs as box_self_intersection_d), and a certificate runs in front of do_faces_intersect
// that answers "no" only where CGAL's exact test does. So the pairs are CGAL's, one for one
// (tests/validators pin it). Certificates run in chunks under one rounding-mode switch; the
// chunks' results are joined in order, so nothing depends on the thread count.
SelfIntersections SurfaceGeometry::self_intersections(std::size_t face_limit) const {
  const SurfaceMesh& m = impl_->mesh;
  const std::size_t limit = std::min<std::size_t>(face_limit, face_count());
  const auto& corners = impl_->face_vertices;
  SelfIntersections result;
  std::vector<AxisBox> boxes;
  std::vector<std::uint32_t> box_face;
  boxes.reserve(limit);
  box_face.reserve(limit);
  for (std::size_t i = 0; i < limit; ++i) {
    const auto point = [&](int k) -> const Point& { return m.point(VertexIndex(corners[i][k])); };
    const Point &p = point(0), &q = point(1), &r = point(2);
    if (CGAL::collinear(p, q, r)) {
      ++result.degenerate_faces;  // CGAL cannot test these: it reports each with itself
      continue;
    }
    const Vec3 a(p.x(), p.y(), p.z()), b(q.x(), q.y(), q.z()), c(r.x(), r.y(), r.z());
    boxes.push_back({a.cwiseMin(b).cwiseMin(c), a.cwiseMax(b).cwiseMax(c)});
    box_face.push_back(static_cast<std::uint32_t>(i));
  }
  const auto candidates = overlapping_box_pairs(boxes);

  const Kernel kernel;
  const auto construct_segment = kernel.construct_segment_3_object();
  const auto construct_triangle = kernel.construct_triangle_3_object();
  const auto do_intersect = kernel.do_intersect_3_object();
  constexpr std::size_t kChunk = 1 << 14;
  const std::size_t chunks = (candidates.size() + kChunk - 1) / kChunk;
  std::vector<std::vector<std::pair<std::uint32_t, std::uint32_t>>> found(chunks);
  tbb::parallel_for(std::size_t{0}, chunks, [&](std::size_t chunk) {
    const std::size_t first = chunk * kChunk;
    const std::size_t last = std::min(candidates.size(), first + kChunk);
    // Doubles with error bounds first (default rounding), intervals on what they leave.
    const auto double_point = [&](std::uint32_t v) {
      const Point& q = m.point(VertexIndex(v));
      return std::array<ErrorBounded, 3>{{{q.x(), 0.0}, {q.y(), 0.0}, {q.z(), 0.0}}};
    };
    std::vector<std::pair<std::uint32_t, std::uint32_t>> uncertain, open;
    for (std::size_t k = first; k < last; ++k) {
      const std::uint32_t fa = box_face[candidates[k].first];
      const std::uint32_t fb = box_face[candidates[k].second];
      if (!TouchCertificate<ErrorBoundedArithmetic>::touch_only(corners[fa], corners[fb],
                                                                double_point))
        uncertain.emplace_back(fa, fb);
    }
    {
      CGAL::Protect_FPU_rounding<true> rounding;
      const auto interval_point = [&](std::uint32_t v) {
        const Point& q = m.point(VertexIndex(v));
        using I = IntervalArithmetic::Number;
        return std::array<I, 3>{I(q.x()), I(q.y()), I(q.z())};
      };
      for (const auto& [fa, fb] : uncertain)
        if (!TouchCertificate<IntervalArithmetic>::touch_only(corners[fa], corners[fb],
                                                              interval_point))
          open.emplace_back(fa, fb);
    }
    for (const auto& [fa, fb] : open) {
      const FaceIndex a(static_cast<SurfaceMesh::size_type>(fa));
      const FaceIndex b(static_cast<SurfaceMesh::size_type>(fb));
      if (PMP::internal::do_faces_intersect<Kernel>(m.halfedge(a), m.halfedge(b), m, m.points(),
                                                    construct_segment, construct_triangle,
                                                    do_intersect))
        found[chunk].push_back(
            std::minmax(impl_->face_to_triangle[fa], impl_->face_to_triangle[fb]));
    }
  });
  for (const auto& pairs : found) {
    result.pairs += pairs.size();
    for (const auto& [a, b] : pairs) {
      result.faces.push_back(a);
      result.faces.push_back(b);
    }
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

// Every face, no tree: a handful of joint centres per frame cost less than building a tree
// over a fine mesh (docs/bench.md has the figures). Each distance is CGAL's point-to-triangle
// distance, minimised over the faces.
std::vector<double> SurfaceGeometry::distances_to_surface(std::span<const Vec3> queries,
                                                          std::size_t face_limit) const {
  const SurfaceMesh& m = impl_->mesh;
  const std::size_t limit = std::min<std::size_t>(face_limit, face_count());
  const auto& corners = impl_->face_vertices;
  std::vector<double> distances;
  distances.reserve(queries.size());
  const auto squared_distance = Kernel().compute_squared_distance_3_object();
  for (const Vec3& q : queries) {
    const Point p(q.x(), q.y(), q.z());
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t f = 0; f < limit; ++f) {
      const auto& c = corners[f];
      const Kernel::Triangle_3 t(m.point(VertexIndex(c[0])), m.point(VertexIndex(c[1])),
                                 m.point(VertexIndex(c[2])));
      best = std::min(best, squared_distance(p, t));
    }
    distances.push_back(std::sqrt(best));
  }
  return distances;
}

}  // namespace ccm::validators::detail
