// FrameValidator's bind-time preparation: the topology checks, hole caps and bind volume,
// the rest edge lengths and the joints' regions, each done once per rig.
#include <fmt/format.h>

#include <ccm/core/errors.hpp>
#include <ccm/io/mesh_topology.hpp>
#include <cmath>

#include "frame_validator_state.hpp"

namespace ccm::validators {

void FrameValidator::State::prepare_surface() {
  const Mesh& mesh = rig.bind_mesh;
  const TopologyReport topology = analyse_topology(mesh);
  if (!topology.manifold) {
    surface_problem = fmt::format("{}: bind mesh is non-manifold ({} non-manifold elements)",
                                  rig.name, topology.non_manifold_elements);
    bind_warnings.add("mesh_non_manifold", surface_problem);
    return;
  }
  if (!topology.consistently_oriented) {
    surface_problem = fmt::format("{}: bind mesh faces are not consistently oriented", rig.name);
    bind_warnings.add("mesh_inconsistent_orientation", surface_problem);
    return;
  }
  detail::SurfaceGeometry original(mesh.triangles, mesh.vertex_count());
  if (original.rejected_faces() > 0) {
    surface_problem = fmt::format("{}: CGAL refused {} faces of the bind mesh (non-manifold)",
                                  rig.name, original.rejected_faces());
    bind_warnings.add("mesh_non_manifold", surface_problem);
    return;
  }
  original.set_points(mesh.positions);
  original_faces = original.face_count();
  if (original.isolated_vertices() > 0)
    bind_warnings.add("isolated_vertices",
                      fmt::format("{}: {} vertices lie on no face and are not measured", rig.name,
                                  original.isolated_vertices()));
  if (original.is_closed()) {
    surface.emplace(original);
    return;
  }
  if (!options.cap_open_meshes) {
    surface.emplace(original);
    volume_problem = fmt::format("{}: mesh is open ({} boundary edges); volume is undefined",
                                 rig.name, topology.boundary_edges);
    bind_warnings.add("mesh_open", volume_problem);
    return;
  }
  // Close the holes once, in the bind pose, and reuse the caps in every frame: the caps
  // move with their (boundary) vertices, so every frame is measured with the same lids.
  caps = original.hole_filling_triangles();
  std::vector<Triangle> all = mesh.triangles;
  all.insert(all.end(), caps.begin(), caps.end());
  surface.emplace(all, mesh.vertex_count());
  surface->set_points(mesh.positions);
  if (surface->rejected_faces() > 0 || !surface->is_closed()) {
    surface.emplace(original);
    caps.clear();
    volume_problem =
        fmt::format("{}: mesh is open ({} boundary edges) and hole filling could not close it",
                    rig.name, topology.boundary_edges);
    bind_warnings.add("mesh_open", volume_problem);
    return;
  }
  volume_capped = true;
  bind_warnings.add(
      "volume_capped",
      fmt::format("{}: {} holes' worth of boundary ({} edges) closed with {} "
                  "cap triangles; volumes are capped volumes",
                  rig.name, topology.boundary_edges, topology.boundary_edges, caps.size()));
}

void FrameValidator::State::prepare_volume() {
  if (!surface_problem.empty()) {
    volume_problem = surface_problem;
  }
  if (!volume_problem.empty()) {
    bind_volume = Metric::undefined(volume_problem);
    return;
  }
  const detail::SelfIntersections si = surface->self_intersections(original_faces);
  const double signed_volume = surface->signed_volume();
  if (si.pairs > 0 || si.degenerate_faces > 0) {
    bind_warnings.add("bind_self_intersections",
                      fmt::format("{}: bind mesh has {} intersecting face pairs and {} "
                                  "degenerate faces; volumes are winding-number volumes",
                                  rig.name, si.pairs, si.degenerate_faces));
  } else if (signed_volume > 0.0 && !surface->does_bound_a_volume()) {
    volume_problem = fmt::format(
        "{}: bind mesh does not bound a volume (components nested with inconsistent "
        "orientation)",
        rig.name);
    bind_warnings.add("mesh_does_not_bound_a_volume", volume_problem);
    bind_volume = Metric::undefined(volume_problem);
    return;
  }
  if (!(std::abs(signed_volume) > 0.0)) {
    volume_problem = fmt::format("{}: bind mesh encloses zero volume", rig.name);
    bind_warnings.add("mesh_zero_volume", volume_problem);
    bind_volume = Metric::undefined(volume_problem);
    return;
  }
  if (signed_volume < 0.0) {
    // The faces point inward. The enclosed volume is still well defined; what is reported
    // is that volume (positive), and the orientation is flagged, never a negative ratio.
    orientation_sign = -1.0;
    bind_warnings.add("mesh_inward_oriented",
                      fmt::format("{}: bind mesh faces point inward (signed volume {:.6g})",
                                  rig.name, signed_volume));
  }
  bind_volume = Metric::of(orientation_sign * signed_volume);
}

void FrameValidator::State::prepare_edges() {
  const Mesh& mesh = rig.bind_mesh;
  edges = mesh_edges(mesh.triangles);
  rest_length.resize(edges.size());
  std::size_t zero = 0;
  for (std::size_t e = 0; e < edges.size(); ++e) {
    rest_length[e] = (mesh.positions[edges[e].a] - mesh.positions[edges[e].b]).norm();
    if (rest_length[e] > 0.0)
      strain_edges.push_back(e);
    else
      ++zero;
  }
  if (zero > 0)
    bind_warnings.add("zero_length_rest_edges",
                      fmt::format("{}: {} edges have zero rest length and are left out of the "
                                  "edge strain",
                                  rig.name, zero));
}

void FrameValidator::State::prepare_joints() {
  const Mesh& mesh = rig.bind_mesh;
  const auto bones = static_cast<int>(rig.skeleton.bone_count());
  std::vector<Vec3> centres;
  for (const Joint& j : rig.joints) {
    if (j.parent_bone < 0 || j.parent_bone >= bones)
      throw InputError(fmt::format("{}: joint '{}' has parent bone {} but the skeleton has {}",
                                   rig.name, j.name, j.parent_bone, bones));
    centres.push_back(j.centre);
  }
  std::vector<double> distances(centres.size(), 0.0);
  if (surface_problem.empty() && !centres.empty())
    distances = surface->distances_to_surface(centres, original_faces);
  joints.resize(rig.joints.size());
  for (std::size_t k = 0; k < rig.joints.size(); ++k) {
    const Joint& j = rig.joints[k];
    detail::JointBind& jb = joints[k];
    if (!surface_problem.empty()) {
      jb.problem = surface_problem;
      continue;
    }
    jb.bind_distance = distances[k];
    if (!(jb.bind_distance > 0.0) || !std::isfinite(jb.bind_distance)) {
      jb.problem = fmt::format("{}: joint '{}' centre lies on the bind surface", rig.name, j.name);
      bind_warnings.add("joint_on_surface", jb.problem);
      continue;
    }
    const double axis_norm = j.limb_axis.norm();
    if (!(axis_norm > 0.0) || !(j.region_half_width > 0.0)) {
      jb.problem = fmt::format("{}: joint '{}' has no limb axis or region width", rig.name, j.name);
      bind_warnings.add("joint_region_empty", jb.problem);
      continue;
    }
    const Vec3 axis = j.limb_axis / axis_norm;
    auto inside = [&](std::uint32_t v) {
      return std::abs((mesh.positions[v] - j.centre).dot(axis)) < j.region_half_width;
    };
    for (std::size_t e = 0; e < edges.size(); ++e)
      if (edges[e].interior() && inside(edges[e].a) && inside(edges[e].b))
        jb.region_edges.push_back(e);
    if (jb.region_edges.empty()) {
      jb.problem =
          fmt::format("{}: no interior edge lies in the region of joint '{}'", rig.name, j.name);
      bind_warnings.add("joint_region_empty", jb.problem);
    }
  }
}

}  // namespace ccm::validators
