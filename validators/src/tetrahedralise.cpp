// tetrahedralise(): the one translation unit that compiles CGAL Mesh_3 (a heavy template
// stack, kept out of every other file so the build stays lean).
#include "tetrahedralise.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Mesh_complex_3_in_triangulation_3.h>
#include <CGAL/Mesh_criteria_3.h>
#include <CGAL/Mesh_triangulation_3.h>
#include <CGAL/Polyhedral_mesh_domain_3.h>
#include <CGAL/Random.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/make_mesh_3.h>
#include <fmt/format.h>

#include <ccm/validators/elastic_reference.hpp>
#include <map>

namespace ccm::validators::detail {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using SurfaceMesh = CGAL::Surface_mesh<Point>;
using Domain = CGAL::Polyhedral_mesh_domain_3<SurfaceMesh, Kernel>;
using Triangulation = CGAL::Mesh_triangulation_3<Domain, CGAL::Default, CGAL::Sequential_tag>::type;
using Complex = CGAL::Mesh_complex_3_in_triangulation_3<Triangulation>;
using Criteria = CGAL::Mesh_criteria_3<Triangulation>;

}  // namespace

TetMesh tetrahedralise(const Mesh& surface, double size, double distance, const std::string& name) {
  SurfaceMesh sm;
  for (const Vec3& p : surface.positions) sm.add_vertex(Point(p.x(), p.y(), p.z()));
  for (const Triangle& t : surface.triangles)
    if (sm.add_face(SurfaceMesh::Vertex_index(t[0]), SurfaceMesh::Vertex_index(t[1]),
                    SurfaceMesh::Vertex_index(t[2])) == SurfaceMesh::null_face())
      throw ReferenceError(
          fmt::format("{}: elastic reference: the surface is non-manifold; Mesh_3 needs a "
                      "closed manifold surface",
                      name));
  if (!CGAL::is_closed(sm))
    throw ReferenceError(
        fmt::format("{}: elastic reference: the surface is open and could not be capped", name));

  // Seeded generators: the domain's (initial points) and the thread's default one, which
  // Mesh_3's refinement may draw from; perturbation (random, time-limited) is off.
  CGAL::Random domain_random(0);
  Domain domain(sm, &domain_random);
  CGAL::get_default_random() = CGAL::Random(0);
  const Complex c3t3 = [&] {
    using namespace CGAL::parameters;  // Mesh_3's keyword arguments (boost::parameter)
    const Criteria criteria(facet_angle = 25.0, facet_size = size, facet_distance = distance,
                            cell_radius_edge_ratio = 3.0, cell_size = size);
    // Exudation's time limit defaults to the refinement's own time: a time-dependent (so
    // run-dependent) mesh. 0 is no limit: exude until done, the same mesh every run.
    return CGAL::make_mesh_3<Complex>(domain, criteria, no_perturb(), exude(time_limit = 0.0));
  }();

  TetMesh out;
  std::map<Triangulation::Vertex_handle, std::uint32_t> index;
  auto id = [&](Triangulation::Vertex_handle v) {
    const auto [it, inserted] = index.emplace(v, static_cast<std::uint32_t>(out.vertices.size()));
    if (inserted) {
      const auto& p = v->point().point();
      out.vertices.emplace_back(CGAL::to_double(p.x()), CGAL::to_double(p.y()),
                                CGAL::to_double(p.z()));
    }
    return it->second;
  };
  for (auto c = c3t3.cells_in_complex_begin(); c != c3t3.cells_in_complex_end(); ++c) {
    std::array<std::uint32_t, 4> t{id(c->vertex(0)), id(c->vertex(1)), id(c->vertex(2)),
                                   id(c->vertex(3))};
    const Vec3& a = out.vertices[t[0]];
    const double volume =
        (out.vertices[t[1]] - a).cross(out.vertices[t[2]] - a).dot(out.vertices[t[3]] - a);
    if (volume < 0.0) std::swap(t[2], t[3]);
    out.tets.push_back(t);
  }
  if (out.tets.empty())
    throw ReferenceError(
        fmt::format("{}: elastic reference: Mesh_3 produced no tetrahedron", name));
  return out;
}

}  // namespace ccm::validators::detail
