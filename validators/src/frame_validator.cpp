// FrameValidator: the bind-time preparation and the per-frame bookkeeping. The geometric
// predicates and constructions live in surface_geometry.cpp (CGAL); the edge metrics here
// are plain arithmetic on the frame's positions.
#include <fmt/format.h>

#include <algorithm>
#include <ccm/kernel/errors.hpp>
#include <ccm/kernel/mesh_edges.hpp>
#include <ccm/kernel/mesh_topology.hpp>
#include <ccm/validators/frame_validator.hpp>
#include <cmath>
#include <limits>
#include <optional>
#include <string_view>

#include "surface_geometry.hpp"

namespace ccm::validators {
namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

// Index of the first non-finite position, or -1.
long first_non_finite(std::span<const Vec3> points) {
  for (std::size_t i = 0; i < points.size(); ++i)
    if (!points[i].allFinite()) return static_cast<long>(i);
  return -1;
}

Vec3 face_normal(std::span<const Vec3> p, const Triangle& t) {
  return (p[t[1]] - p[t[0]]).cross(p[t[2]] - p[t[0]]);
}

struct JointBind {
  double bind_distance = 0.0;
  std::vector<std::size_t> region_edges;  // indices into State::edges, interior edges only
  std::string problem;                    // non-empty: this joint's metrics are undefined
};

}  // namespace

struct FrameValidator::State {
  State(const Rig& r, ValidatorOptions o) : rig(r), options(o) {}

  const Rig& rig;
  ValidatorOptions options;
  // Non-empty when the surface metrics cannot be measured at all (non-manifold, ...).
  std::string surface_problem;
  // Non-empty when the volume cannot be measured (open and not capped, ...).
  std::string volume_problem;
  std::vector<Triangle> caps;
  std::optional<detail::SurfaceGeometry> surface;  // bind triangles then caps
  std::size_t original_faces = 0;
  bool volume_capped = false;
  double orientation_sign = 1.0;  // -1 when the bind mesh is inward oriented
  Metric bind_volume;
  std::vector<MeshEdge> edges;
  std::vector<std::size_t> strain_edges;  // edges with a non-zero rest length
  std::vector<double> rest_length;        // per edge
  std::vector<JointBind> joints;
  WarningLog bind_warnings;

  void prepare_surface();
  void prepare_volume();
  void prepare_edges();
  void prepare_joints();
};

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
    JointBind& jb = joints[k];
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

FrameValidator::FrameValidator(const Rig& rig, ValidatorOptions options)
    : state_(std::make_unique<State>(rig, options)) {
  validate_mesh(rig.bind_mesh, rig.name);  // indices in range: CGAL must never see bad ones
  if (!(rig.limb_radius > 0.0))
    throw InputError(fmt::format("{}: limb_radius must be positive", rig.name));
  state_->prepare_surface();
  state_->prepare_volume();
  state_->prepare_edges();
  state_->prepare_joints();
}

FrameValidator::~FrameValidator() = default;
FrameValidator::FrameValidator(FrameValidator&&) noexcept = default;
FrameValidator& FrameValidator::operator=(FrameValidator&&) noexcept = default;

const Metric& FrameValidator::bind_volume() const {
  return state_->bind_volume;
}
const std::vector<Triangle>& FrameValidator::cap_triangles() const {
  return state_->caps;
}
const WarningLog& FrameValidator::bind_warnings() const {
  return state_->bind_warnings;
}

FrameMetrics FrameValidator::measure(const Pose& pose, std::span<const Vec3> positions,
                                     std::span<const Vec3> reference) const {
  const State& s = *state_;
  const Rig& rig = s.rig;
  const std::size_t n = rig.bind_mesh.vertex_count();
  if (positions.size() != n)
    throw LogicError(
        fmt::format("{}: frame has {} positions, the bind mesh {}", rig.name, positions.size(), n));
  if (!reference.empty() && reference.size() != n)
    throw LogicError(fmt::format("{}: reference has {} positions, the bind mesh {}", rig.name,
                                 reference.size(), n));
  const std::vector<Mat34> skinning = rig.skeleton.skinning_matrices(pose);

  FrameMetrics m;
  m.volume_capped = s.volume_capped;
  m.inward_oriented = s.orientation_sign < 0.0;
  const double unit = rig.limb_radius;

  // A frame with NaN or infinite positions (a broken deformer) has no geometry to measure.
  std::string frame_problem = s.surface_problem;
  if (const long bad = first_non_finite(positions); bad >= 0) {
    frame_problem = fmt::format("{}: frame position of vertex {} is not finite", rig.name, bad);
    m.warnings.add("non_finite_positions", frame_problem);
  }
  std::string reference_problem = reference.empty() ? "no reference shape for this pose" : "";
  if (const long bad = first_non_finite(reference); bad >= 0) {
    reference_problem =
        fmt::format("{}: reference position of vertex {} is not finite", rig.name, bad);
    m.warnings.add("non_finite_positions", reference_problem);
  }

  // Edge strain: needs only the edges, so it survives a non-manifold mesh.
  if (first_non_finite(positions) >= 0) {
    m.edge_strain_max = m.edge_strain_rms = Metric::undefined(frame_problem);
  } else if (s.strain_edges.empty()) {
    m.edge_strain_max = m.edge_strain_rms =
        Metric::undefined("mesh has no edge of non-zero length");
  } else {
    double max_strain = 0.0, sum_sq = 0.0;
    for (const std::size_t e : s.strain_edges) {
      const double l = (positions[s.edges[e].a] - positions[s.edges[e].b]).norm();
      const double strain = std::abs(l / s.rest_length[e] - 1.0);
      max_strain = std::max(max_strain, strain);
      sum_sq += strain * strain;
    }
    m.edge_strain_max = Metric::of(max_strain);
    m.edge_strain_rms = Metric::of(std::sqrt(sum_sq / static_cast<double>(s.strain_edges.size())));
  }

  // Per-vertex distances to the reference (same topology, vertex to vertex).
  std::optional<double> max_vertex_distance;
  if (reference_problem.empty() && first_non_finite(positions) < 0) {
    double max_d = 0.0, sum_sq = 0.0;
    for (std::size_t v = 0; v < n; ++v) {
      const double d = (positions[v] - reference[v]).norm();
      max_d = std::max(max_d, d);
      sum_sq += d * d;
    }
    m.rms_to_reference = Metric::of(std::sqrt(sum_sq / static_cast<double>(n)) / unit);
    m.max_to_reference = Metric::of(max_d / unit);
    max_vertex_distance = max_d;
  } else {
    const std::string why = reference_problem.empty() ? frame_problem : reference_problem;
    m.rms_to_reference = m.max_to_reference = Metric::undefined(why);
  }

  // Surface metrics.
  if (!frame_problem.empty()) {
    m.volume = m.volume_ratio = m.self_intersections = Metric::undefined(frame_problem);
    m.hausdorff_to_reference =
        Metric::undefined(reference_problem.empty() ? frame_problem : reference_problem);
  } else {
    detail::SurfaceGeometry frame(*s.surface);
    frame.set_points(positions);
    detail::SelfIntersections si = frame.self_intersections(s.original_faces);
    m.self_intersecting_faces = std::move(si.faces);
    if (si.degenerate_faces > 0) {
      const std::string why = fmt::format(
          "{} degenerate (collinear) faces: CGAL cannot test them, the count would be a lower "
          "bound",
          si.degenerate_faces);
      m.self_intersections = Metric::undefined(why);
      m.warnings.add("degenerate_faces", fmt::format("{}: {}", rig.name, why));
    } else {
      m.self_intersections = Metric::of(static_cast<double>(si.pairs));
    }

    if (!s.volume_problem.empty()) {
      m.volume = m.volume_ratio = Metric::undefined(s.volume_problem);
    } else {
      const double volume = s.orientation_sign * frame.signed_volume();
      std::string caveat;
      std::string problem;
      if (si.pairs > 0 || si.degenerate_faces > 0) {
        caveat =
            "self-intersecting surface: signed (winding-number) volume, overlaps counted with "
            "their winding";
      } else if (s.orientation_sign > 0.0 && volume > 0.0 && !frame.does_bound_a_volume()) {
        problem = "deformed mesh does not bound a volume";
      }
      if (problem.empty() && !(volume > 0.0))
        problem = fmt::format(
            "deformed mesh encloses no positive volume (signed {:.6g}): "
            "turned inside out",
            volume);
      if (!problem.empty()) {
        m.volume = m.volume_ratio = Metric::undefined(problem);
        m.warnings.add("volume_undefined", fmt::format("{}: {}", rig.name, problem));
      } else {
        m.volume = Metric::of(volume, caveat);
        m.volume_ratio = Metric::of(volume / *s.bind_volume.value, caveat);
      }
    }

    if (!reference_problem.empty()) {
      m.hausdorff_to_reference = Metric::undefined(reference_problem);
    } else if (!s.options.compute_hausdorff) {
      m.hausdorff_to_reference = Metric::undefined("Hausdorff distance disabled by the options");
    } else if (si.degenerate_faces > 0) {
      m.hausdorff_to_reference = Metric::undefined("frame has degenerate faces");
    } else {
      // The two surfaces share their faces (caps included), so every point of one lies
      // within the largest vertex distance of the same barycentric point of the other:
      // that distance bounds the Hausdorff distance from above. CGAL's estimate is only
      // within its error bound, so it can exceed it (1e-3 limb radii at a bind pose that
      // matches to 1e-14); the smaller of the two is the better estimate, and below the
      // error bound CGAL has nothing to add.
      const double error_bound = s.options.hausdorff_error_bound * unit;
      double hausdorff = max_vertex_distance.value_or(std::numeric_limits<double>::infinity());
      if (!(hausdorff <= error_bound)) {
        detail::SurfaceGeometry ref(*s.surface);
        ref.set_points(reference);
        hausdorff = std::min(hausdorff, frame.symmetric_hausdorff(ref, error_bound));
      }
      m.hausdorff_to_reference = Metric::of(hausdorff / unit);
    }

    // Joints: the centre is fixed to the parent bone, so it moves with S_parent.
    std::vector<Vec3> centres;
    for (const Joint& j : rig.joints)
      centres.push_back(skinning[j.parent_bone] * j.centre.homogeneous());
    const std::vector<double> distances =
        centres.empty() ? std::vector<double>{}
                        : frame.distances_to_surface(centres, s.original_faces);
    for (std::size_t k = 0; k < rig.joints.size(); ++k) {
      JointMetrics jm;
      jm.name = rig.joints[k].name;
      const JointBind& jb = s.joints[k];
      if (!jb.problem.empty()) {
        jm.min_distance_ratio = jm.max_dihedral_deg = Metric::undefined(jb.problem);
        m.joints.push_back(std::move(jm));
        continue;
      }
      jm.min_distance_ratio = Metric::of(distances[k] / jb.bind_distance);
      double max_fold = -1.0;
      std::size_t degenerate = 0;
      for (const std::size_t e : jb.region_edges) {
        const MeshEdge& edge = s.edges[e];
        const Vec3 n1 = face_normal(positions, rig.bind_mesh.triangles[edge.first_face]);
        const Vec3 n2 = face_normal(positions, rig.bind_mesh.triangles[edge.second_face]);
        const double l1 = n1.norm(), l2 = n2.norm();
        if (!(l1 > 0.0) || !(l2 > 0.0)) {
          ++degenerate;
          continue;
        }
        const double c = std::clamp(n1.dot(n2) / (l1 * l2), -1.0, 1.0);
        max_fold = std::max(max_fold, std::acos(c) * kRadToDeg);
      }
      if (max_fold < 0.0) {
        jm.max_dihedral_deg = Metric::undefined("every face in the joint region is degenerate");
      } else {
        jm.max_dihedral_deg = Metric::of(
            max_fold, degenerate > 0
                          ? fmt::format("{} edges next to a degenerate face skipped", degenerate)
                          : std::string{});
      }
      if (degenerate > 0)
        m.warnings.add("degenerate_faces",
                       fmt::format("{}: joint '{}': {} region edges skipped (zero-area face)",
                                   rig.name, jm.name, degenerate));
      m.joints.push_back(std::move(jm));
    }
  }
  if (m.joints.empty() && !rig.joints.empty()) {
    for (const Joint& j : rig.joints)
      m.joints.push_back(
          {j.name, Metric::undefined(frame_problem), Metric::undefined(frame_problem)});
  }

  // The joint summaries: the worst joint. Undefined if any joint is (no silent partial minimum).
  auto summarise = [&](auto pick, bool take_min) {
    if (m.joints.empty()) return Metric::undefined("rig has no joints");
    std::optional<double> best;
    for (const JointMetrics& jm : m.joints) {
      const Metric& x = pick(jm);
      if (!x.defined()) return Metric::undefined(fmt::format("joint '{}': {}", jm.name, x.reason));
      best = !best ? *x.value : (take_min ? std::min(*best, *x.value) : std::max(*best, *x.value));
    }
    return Metric::of(*best);
  };
  m.joint_min_distance_ratio =
      summarise([](const JointMetrics& j) -> const Metric& { return j.min_distance_ratio; }, true);
  m.max_dihedral_deg =
      summarise([](const JointMetrics& j) -> const Metric& { return j.max_dihedral_deg; }, false);

  // A null metric for a reason other than a missing reference is counted, so a report shows
  // how many frames could not be measured and why.
  const std::pair<const char*, const Metric*> named[] = {
      {"volume", &m.volume},
      {"self_intersections", &m.self_intersections},
      {"joint_min_distance_ratio", &m.joint_min_distance_ratio},
      {"max_dihedral_deg", &m.max_dihedral_deg},
      {"edge_strain_max", &m.edge_strain_max}};
  for (const auto& [name, metric] : named) {
    const bool joint_metric = std::string_view(name).starts_with("joint_") ||
                              std::string_view(name) == "max_dihedral_deg";
    if (!metric->defined() && !(joint_metric && rig.joints.empty()))
      m.warnings.add("metric_undefined", fmt::format("{}: {}: {}", rig.name, name, metric->reason));
  }
  return m;
}

}  // namespace ccm::validators
