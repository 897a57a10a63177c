#include "cgal_metric_benchmarks.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/distance.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>
#include <fmt/format.h>

#include <cmath>
#include <iterator>
#include <utility>

namespace ccm::bench {
namespace {

namespace PMP = CGAL::Polygon_mesh_processing;
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using SurfaceMesh = CGAL::Surface_mesh<Point>;
using FacePair = std::pair<SurfaceMesh::Face_index, SurfaceMesh::Face_index>;

SurfaceMesh surface_mesh(const Mesh& topology, std::span<const Vec3> positions) {
  SurfaceMesh m;
  for (const Vec3& p : positions) m.add_vertex(Point(p.x(), p.y(), p.z()));
  for (const Triangle& t : topology.triangles)
    m.add_face(SurfaceMesh::Vertex_index(t[0]), SurfaceMesh::Vertex_index(t[1]),
               SurfaceMesh::Vertex_index(t[2]));
  return m;
}

// The divergence theorem written out plainly: the check for PMP::volume.
double plain_signed_volume(const Mesh& topology, std::span<const Vec3> p) {
  double six_v = 0.0;
  for (const Triangle& t : topology.triangles) six_v += p[t[0]].dot(p[t[1]].cross(p[t[2]]));
  return six_v / 6.0;
}

template <class Tag>
std::size_t self_intersection_pairs(const SurfaceMesh& m) {
  std::vector<FacePair> pairs;
  PMP::self_intersections<Tag>(m, std::back_inserter(pairs));
  return pairs.size();
}

void counters(benchmark::State& state, const Mesh& topology) {
  state.SetItemsProcessed(state.iterations() *
                          static_cast<std::int64_t>(topology.triangle_count()));
  state.counters["triangles"] = static_cast<double>(topology.triangle_count());
}

void volume(benchmark::State& state, const Mesh& topology, std::span<const Vec3> positions,
            std::span<const Vec3>) {
  const SurfaceMesh m = surface_mesh(topology, positions);
  const double expected = plain_signed_volume(topology, positions);
  const double got = CGAL::to_double(PMP::volume(m));
  if (!(std::abs(got - expected) <= 1e-9 * std::abs(expected))) {
    state.SkipWithError(
        fmt::format("cgal_volume: {} but the plain sum is {}", got, expected).c_str());
    return;
  }
  for (auto _ : state) benchmark::DoNotOptimize(PMP::volume(m));
  counters(state, topology);
}

// Both variants must find the same pairs; the bind pose has none.
template <class Tag>
void self_intersections(benchmark::State& state, const Mesh& topology,
                        std::span<const Vec3> positions, std::span<const Vec3>) {
  const SurfaceMesh m = surface_mesh(topology, positions);
  const std::size_t sequential = self_intersection_pairs<CGAL::Sequential_tag>(m);
  const std::size_t parallel = self_intersection_pairs<CGAL::Parallel_tag>(m);
  const bool bind_pose = std::equal(positions.begin(), positions.end(), topology.positions.begin());
  if (sequential != parallel || (bind_pose && sequential != 0)) {
    state.SkipWithError(fmt::format("cgal_self_intersections: sequential {} pairs, parallel {}",
                                    sequential, parallel)
                            .c_str());
    return;
  }
  for (auto _ : state) benchmark::DoNotOptimize(self_intersection_pairs<Tag>(m));
  counters(state, topology);
  state.counters["pairs"] = static_cast<double>(sequential);
}

// Bounded by the largest per-vertex distance: corresponding points of two triangles are
// never farther apart than their farthest corresponding corners.
void hausdorff(benchmark::State& state, const Mesh& topology, std::span<const Vec3> positions,
               std::span<const Vec3> reference) {
  const SurfaceMesh a = surface_mesh(topology, positions);
  const SurfaceMesh b = surface_mesh(topology, reference);
  double max_vertex = 0.0;
  for (std::size_t v = 0; v < positions.size(); ++v)
    max_vertex = std::max(max_vertex, (positions[v] - reference[v]).norm());
  const double error_bound = 1e-3 * std::max(max_vertex, 1e-3);
  const double h =
      PMP::bounded_error_symmetric_Hausdorff_distance<CGAL::Sequential_tag>(a, b, error_bound);
  if (!(h >= 0.0 && h <= max_vertex + error_bound)) {
    state.SkipWithError(
        fmt::format("cgal_hausdorff: {} exceeds the largest vertex distance {}", h, max_vertex)
            .c_str());
    return;
  }
  for (auto _ : state)
    benchmark::DoNotOptimize(
        PMP::bounded_error_symmetric_Hausdorff_distance<CGAL::Sequential_tag>(a, b, error_bound));
  counters(state, topology);
  state.counters["hausdorff"] = h;
}

}  // namespace

const std::vector<CgalMetricBenchmark>& cgal_metric_benchmarks() {
  static const std::vector<CgalMetricBenchmark> benchmarks = {
      {"cgal_volume", volume},
      {"cgal_self_intersections_sequential", self_intersections<CGAL::Sequential_tag>},
      {"cgal_self_intersections_parallel", self_intersections<CGAL::Parallel_tag>},
      {"cgal_hausdorff_to_reference", hausdorff},
  };
  return benchmarks;
}

}  // namespace ccm::bench
