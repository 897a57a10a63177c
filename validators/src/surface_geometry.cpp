// The one translation unit that compiles CGAL's Polygon Mesh Processing (volume, orientation,
// self-intersections, hole filling, Hausdorff, AABB distances). Keep it that way: CGAL 5.5
// is header-only and each extra unit costs minutes of compile time on the CI machine.
#include "surface_geometry.hpp"

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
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
#include <CGAL/box_intersection_d.h>
#include <tbb/concurrent_vector.h>

#include <algorithm>
#include <array>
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

// The parallel box intersection when CGAL was built with TBB (it is: the target links
// CGAL::TBB_support); sequential otherwise. The pairs are sorted afterwards, so the result
// does not depend on the thread schedule.
using SelfIntersectionConcurrency = CGAL::Parallel_if_available_tag;
using FaceBox =
    CGAL::Box_intersection_d::Box_with_info_d<double, 3, FaceIndex,
                                              CGAL::Box_intersection_d::ID_FROM_BOX_ADDRESS>;
using Interval = CGAL::Interval_nt<false>;  // under Protect_FPU_rounding only
using IPoint = std::array<Interval, 3>;

IPoint to_interval(const Point& p) {
  return {Interval(p.x()), Interval(p.y()), Interval(p.z())};
}
IPoint minus(const IPoint& a, const IPoint& b) {
  return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}
Interval dot(const IPoint& a, const IPoint& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
IPoint cross(const IPoint& a, const IPoint& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
bool certainly_positive(const Interval& x) {
  return x.inf() > 0.0;
}

// Disjoint faces along an axis: every vertex of f beyond a value that every vertex of g stays
// below. The axis joins the centroids (rounded freely: only the comparisons are certified),
// which separates the faces of a fine mesh that only their boxes bring together (neighbours
// of neighbours on a curved or flat strip, where both planes pass through the other face).
template <class PointOf>
bool certainly_apart(const PointOf& point, const std::array<std::uint32_t, 3>& f,
                     const std::array<std::uint32_t, 3>& g) {
  std::array<IPoint, 3> pf, pg;
  IPoint cf = {Interval(0.0), Interval(0.0), Interval(0.0)}, cg = cf;
  for (int i = 0; i < 3; ++i) {
    pf[i] = point(f[i]);
    pg[i] = point(g[i]);
    for (int k = 0; k < 3; ++k) {
      cf[k] += pf[i][k];
      cg[k] += pg[i][k];
    }
  }
  const IPoint axis = {Interval(CGAL::to_double(cf[0] - cg[0])),
                       Interval(CGAL::to_double(cf[1] - cg[1])),
                       Interval(CGAL::to_double(cf[2] - cg[2]))};
  Interval f_low = dot(pf[0], axis), g_high = dot(pg[0], axis);
  for (int i = 1; i < 3; ++i) {
    f_low = CGAL::min(f_low, dot(pf[i], axis));
    g_high = CGAL::max(g_high, dot(pg[i], axis));
  }
  return certainly_positive(f_low - g_high);
}

// A certificate that two faces meet nowhere, or only in the edge or vertex they share, so
// CGAL's pair test (PMP::internal::do_faces_intersect, below) would answer "no"; false when
// it cannot tell, and the exact test decides. It replaces nothing but work: on a fine mesh
// nearly every candidate pair is a pair of neighbours, most of them coplanar or nearly (a
// cylinder's quads, its flat direction), where CGAL's filtered predicates fall back to exact
// arithmetic. Interval arithmetic makes each answer certain for the double coordinates.
//   No shared vertex: certainly_apart above.
//   Shared edge uv, apexes w and x: CGAL reports the pair only when the four points are
//   coplanar and w and x lie on the same side of uv. (v-u)x(w-u) . (v-u)x(x-u) < 0 puts them
//   on opposite sides in any plane through uv, coplanar or not.
//   Shared vertex v, others a, b and c, d: a plane through v with a, b strictly on one side and
//   c, d strictly on the other leaves v the only common point.
bool certainly_touch_only(const std::array<std::uint32_t, 3>& f,
                          const std::array<std::uint32_t, 3>& g, const SurfaceMesh& mesh) {
  int shared = 0;
  std::array<bool, 3> f_shared{}, g_shared{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (f[i] == g[j]) {
        f_shared[i] = g_shared[j] = true;
        ++shared;
      }
  if (shared == 3) return false;
  const auto point = [&](std::uint32_t v) { return to_interval(mesh.point(VertexIndex(v))); };
  if (shared == 0) return certainly_apart(point, f, g);
  std::array<IPoint, 3> fs, fo, go;  // f's shared vertices, f's own, g's own
  int nfs = 0, nfo = 0, ngo = 0;
  for (int i = 0; i < 3; ++i) {
    if (f_shared[i])
      fs[nfs++] = point(f[i]);
    else
      fo[nfo++] = point(f[i]);
    if (!g_shared[i]) go[ngo++] = point(g[i]);
  }
  if (shared == 2) {
    const IPoint e = minus(fs[1], fs[0]);
    const Interval side = dot(cross(e, minus(fo[0], fs[0])), cross(e, minus(go[0], fs[0])));
    return certainly_positive(-side);
  }
  const IPoint a = minus(fo[0], fs[0]), b = minus(fo[1], fs[0]);
  const IPoint c = minus(go[0], fs[0]), d = minus(go[1], fs[0]);
  // The normal needs no certainty, only the four signs do: it is rounded freely, from the
  // unit directions of the four edges (so a long edge does not tilt it), which separate the
  // faces of a fan whenever one face at least lies between them.
  const auto direction = [](const IPoint& x) {
    const Vec3 m(CGAL::to_double(x[0]), CGAL::to_double(x[1]), CGAL::to_double(x[2]));
    const double n = m.norm();
    return n > 0.0 ? Vec3(m / n) : Vec3::Zero();
  };
  const Vec3 n = direction(a) + direction(b) - direction(c) - direction(d);
  const IPoint normal = {Interval(n.x()), Interval(n.y()), Interval(n.z())};
  return certainly_positive(dot(a, normal)) && certainly_positive(dot(b, normal)) &&
         certainly_positive(-dot(c, normal)) && certainly_positive(-dot(d, normal));
}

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

// PMP::self_intersections' own steps (CGAL 5.5): one box per face, collinear faces reported
// alone, box_self_intersection_d for the candidate pairs and do_faces_intersect on each. Only
// the certificate in front of do_faces_intersect is added; it answers "no" only where CGAL's
// exact test does, so the pairs are CGAL's, one for one (tests/validators pin it).
SelfIntersections SurfaceGeometry::self_intersections(std::size_t face_limit) const {
  const SurfaceMesh& m = impl_->mesh;
  const std::size_t limit = std::min<std::size_t>(face_limit, face_count());
  SelfIntersections result;
  std::vector<FaceBox> boxes;
  boxes.reserve(limit);
  for (std::size_t i = 0; i < limit; ++i) {
    const FaceIndex f(static_cast<SurfaceMesh::size_type>(i));
    const auto h = m.halfedge(f);
    const Point& p = m.point(m.target(h));
    const Point& q = m.point(m.target(m.next(h)));
    const Point& r = m.point(m.target(m.prev(h)));
    if (CGAL::collinear(p, q, r)) {
      ++result.degenerate_faces;  // CGAL cannot test these: it reports each with itself
      continue;
    }
    boxes.emplace_back(p.bbox() + q.bbox() + r.bbox(), f);
  }
  std::vector<const FaceBox*> box_pointers;
  box_pointers.reserve(boxes.size());
  for (const FaceBox& b : boxes) box_pointers.push_back(&b);

  const Kernel kernel;
  const auto construct_segment = kernel.construct_segment_3_object();
  const auto construct_triangle = kernel.construct_triangle_3_object();
  const auto do_intersect = kernel.do_intersect_3_object();
  const auto& corners = impl_->face_vertices;
  tbb::concurrent_vector<std::pair<std::uint32_t, std::uint32_t>> found;
  auto test_pair = [&](const FaceBox* a, const FaceBox* b) {
    const std::size_t fa = a->info().idx(), fb = b->info().idx();
    {
      CGAL::Protect_FPU_rounding<true> rounding;
      if (certainly_touch_only(corners[fa], corners[fb], m)) return;
    }
    if (PMP::internal::do_faces_intersect<Kernel>(m.halfedge(a->info()), m.halfedge(b->info()), m,
                                                  m.points(), construct_segment, construct_triangle,
                                                  do_intersect))
      found.push_back(std::minmax(impl_->face_to_triangle[fa], impl_->face_to_triangle[fb]));
  };
  // CGAL's cutoff; the parallel run splits the boxes into ranges itself.
  constexpr std::ptrdiff_t kCutoff = 2000;
  CGAL::box_self_intersection_d<SelfIntersectionConcurrency>(
      box_pointers.begin(), box_pointers.end(), test_pair, kCutoff);
  result.pairs = found.size();
  result.faces.reserve(2 * found.size());
  for (const auto& [a, b] : found) {
    result.faces.push_back(a);
    result.faces.push_back(b);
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
