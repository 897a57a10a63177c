// FrameValidator::measure, one named step per group of metrics: the frame's problems, edge
// strain, distances to the reference, self-intersections, volume, Hausdorff distance and the
// joints (distance ratio, dihedral angle), then the joint summaries and the count of null
// metrics. The geometric predicates and constructions live in surface_geometry.cpp (CGAL);
// the edge metrics here are plain arithmetic on the frame's positions. The bind-time
// preparation is in frame_validator_bind.cpp.
#include <fmt/format.h>

#include <algorithm>
#include <ccm/core/errors.hpp>
#include <ccm/validators/frame_validator.hpp>
#include <cmath>
#include <limits>
#include <optional>
#include <string_view>
#include <utility>

#include "frame_validator_state.hpp"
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

// A frame without a surface to measure: every surface metric is null for the frame's reason.
void mark_surface_unmeasured(const Rig& rig, const detail::FrameProblems& problems,
                             FrameMetrics& m) {
  m.volume = m.volume_ratio = m.self_intersections = Metric::undefined(problems.frame);
  m.hausdorff_to_reference =
      Metric::undefined(problems.reference.empty() ? problems.frame : problems.reference);
  for (const Joint& j : rig.joints)
    m.joints.push_back(
        {j.name, Metric::undefined(problems.frame), Metric::undefined(problems.frame)});
}

// The joint summaries: the worst joint. Undefined if any joint is (no silent partial minimum).
void summarise_joints(FrameMetrics& m) {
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
}

// A null metric for a reason other than a missing reference is counted, so a report shows
// how many frames could not be measured and why.
void warn_about_undefined_metrics(const Rig& rig, FrameMetrics& m) {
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
}

}  // namespace

FrameValidator::FrameValidator(const Rig& rig, ValidatorOptions options)
    : state_(std::make_unique<State>(rig, options)) {
  validate_mesh(rig.bind_mesh, rig.name);  // indices in range: CGAL must never see bad ones
  if (!(rig.limb_radius > 0.0))
    throw InputError(fmt::format("{}: limb_radius must be positive", rig.name));
  state_->prepare_surface();
  state_->surface_distances.emplace(rig.bind_mesh.triangles, rig.bind_mesh.vertex_count());
  if (state_->surface)
    state_->shared_faces.emplace(state_->surface->face_triangles(), rig.bind_mesh.vertex_count());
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
  const detail::FrameProblems problems = s.find_problems(positions, reference, m);
  s.measure_edge_strain(positions, problems, m);
  const std::optional<double> max_vertex_distance =
      s.measure_reference_distances(positions, reference, problems, m);
  if (problems.frame.empty()) {
    detail::SurfaceGeometry frame(*s.surface);
    frame.set_points(positions);
    const detail::SelfIntersections si = s.measure_self_intersections(frame, m);
    s.measure_volume(frame, si, m);
    s.measure_hausdorff(frame, si, positions, reference, problems, max_vertex_distance, m);
    s.measure_joints(frame, positions, skinning, m);
  } else {
    mark_surface_unmeasured(rig, problems, m);
  }
  summarise_joints(m);
  warn_about_undefined_metrics(rig, m);
  return m;
}

// A frame with NaN or infinite positions (a broken deformer) has no geometry to measure.
detail::FrameProblems FrameValidator::State::find_problems(std::span<const Vec3> positions,
                                                           std::span<const Vec3> reference,
                                                           FrameMetrics& m) const {
  detail::FrameProblems problems;
  problems.frame = surface_problem;
  if (const long bad = first_non_finite(positions); bad >= 0) {
    problems.finite_positions = false;
    problems.frame = fmt::format("{}: frame position of vertex {} is not finite", rig.name, bad);
    m.warnings.add("non_finite_positions", problems.frame);
  }
  problems.reference = reference.empty() ? "no reference shape for this pose" : "";
  if (const long bad = first_non_finite(reference); bad >= 0) {
    problems.reference =
        fmt::format("{}: reference position of vertex {} is not finite", rig.name, bad);
    m.warnings.add("non_finite_positions", problems.reference);
  }
  return problems;
}

// Edge strain needs only the edges, so it survives a non-manifold mesh.
void FrameValidator::State::measure_edge_strain(std::span<const Vec3> positions,
                                                const detail::FrameProblems& problems,
                                                FrameMetrics& m) const {
  if (!problems.finite_positions) {
    m.edge_strain_max = m.edge_strain_rms = Metric::undefined(problems.frame);
    return;
  }
  if (strain_edges.empty()) {
    m.edge_strain_max = m.edge_strain_rms =
        Metric::undefined("mesh has no edge of non-zero length");
    return;
  }
  double max_strain = 0.0, sum_sq = 0.0;
  for (const std::size_t e : strain_edges) {
    const double l = (positions[edges[e].a] - positions[edges[e].b]).norm();
    const double strain = std::abs(l / rest_length[e] - 1.0);
    max_strain = std::max(max_strain, strain);
    sum_sq += strain * strain;
  }
  m.edge_strain_max = Metric::of(max_strain);
  m.edge_strain_rms = Metric::of(std::sqrt(sum_sq / static_cast<double>(strain_edges.size())));
}

// Distances to the reference: vertex to vertex (same topology), and the shape distance over
// the mesh's own faces. Neither needs a manifold surface, so both survive a mesh whose other
// surface metrics are null. Caps are left out of the shape distance: they are not skin, and a
// vertex next to a hole is measured against the reference's real surface.
std::optional<double> FrameValidator::State::measure_reference_distances(
    std::span<const Vec3> positions, std::span<const Vec3> reference,
    const detail::FrameProblems& problems, FrameMetrics& m) const {
  if (!problems.reference.empty() || !problems.finite_positions) {
    const std::string why = problems.reference.empty() ? problems.frame : problems.reference;
    m.rms_to_reference = m.max_to_reference = m.surface_distance_rms = m.surface_distance_max =
        Metric::undefined(why);
    return std::nullopt;
  }
  if (rig.bind_mesh.triangles.empty()) {
    m.surface_distance_rms = m.surface_distance_max = Metric::undefined("mesh has no faces");
  } else {
    const SurfaceDistance shape = surface_distances->symmetric(positions, reference);
    m.surface_distance_max = Metric::of(shape.max / rig.limb_radius);
    m.surface_distance_rms = std::isfinite(shape.rms)
                                 ? Metric::of(shape.rms / rig.limb_radius)
                                 : Metric::undefined("no face has a positive area");
  }
  const std::size_t n = positions.size();
  double max_d = 0.0, sum_sq = 0.0;
  for (std::size_t v = 0; v < n; ++v) {
    const double d = (positions[v] - reference[v]).norm();
    max_d = std::max(max_d, d);
    sum_sq += d * d;
  }
  m.rms_to_reference = Metric::of(std::sqrt(sum_sq / static_cast<double>(n)) / rig.limb_radius);
  m.max_to_reference = Metric::of(max_d / rig.limb_radius);
  return max_d;
}

detail::SelfIntersections FrameValidator::State::measure_self_intersections(
    const detail::SurfaceGeometry& frame, FrameMetrics& m) const {
  detail::SelfIntersections si = frame.self_intersections(original_faces);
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
  return si;
}

void FrameValidator::State::measure_volume(const detail::SurfaceGeometry& frame,
                                           const detail::SelfIntersections& si,
                                           FrameMetrics& m) const {
  if (!volume_problem.empty()) {
    m.volume = m.volume_ratio = Metric::undefined(volume_problem);
    return;
  }
  const double volume = orientation_sign * frame.signed_volume();
  std::string caveat;
  std::string problem;
  if (si.pairs > 0 || si.degenerate_faces > 0) {
    caveat =
        "self-intersecting surface: signed (winding-number) volume, overlaps counted with "
        "their winding";
  } else if (orientation_sign > 0.0 && volume > 0.0 && !frame.does_bound_a_volume()) {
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
    m.volume_ratio = Metric::of(volume / *bind_volume.value, caveat);
  }
}

void FrameValidator::State::measure_hausdorff(const detail::SurfaceGeometry& frame,
                                              const detail::SelfIntersections& si,
                                              std::span<const Vec3> positions,
                                              std::span<const Vec3> reference,
                                              const detail::FrameProblems& problems,
                                              std::optional<double> max_vertex_distance,
                                              FrameMetrics& m) const {
  if (!problems.reference.empty()) {
    m.hausdorff_to_reference = Metric::undefined(problems.reference);
  } else if (!options.compute_hausdorff) {
    m.hausdorff_to_reference = Metric::undefined("Hausdorff distance disabled by the options");
  } else if (si.degenerate_faces > 0) {
    m.hausdorff_to_reference = Metric::undefined("frame has degenerate faces");
  } else {
    // The two surfaces share their faces (caps included), so every point of one lies
    // within the largest vertex distance of the same barycentric point of the other:
    // that distance bounds the Hausdorff distance from above. Either method's estimate is
    // only within its error bound (CGAL's read 1e-3 limb radii at a bind pose that matches
    // to 1e-14); the smaller of the two is the better estimate, and below the error bound
    // neither has anything to add. kSharedFaces is the default (same_faces_hausdorff.hpp).
    const double unit = rig.limb_radius;
    const double error_bound = options.hausdorff_error_bound * unit;
    double hausdorff = max_vertex_distance.value_or(std::numeric_limits<double>::infinity());
    if (!(hausdorff <= error_bound)) {
      if (options.hausdorff_method == HausdorffMethod::kCgal) {
        detail::SurfaceGeometry ref(*surface);
        ref.set_points(reference);
        hausdorff = std::min(hausdorff, frame.symmetric_hausdorff(ref, error_bound));
      } else {
        hausdorff = std::min(hausdorff, detail::same_faces_symmetric_hausdorff(
                                            *shared_faces, positions, reference, error_bound));
      }
    }
    m.hausdorff_to_reference = Metric::of(hausdorff / unit);
  }
}

// Joints: the centre is fixed to the parent bone, so it moves with S_parent.
void FrameValidator::State::measure_joints(const detail::SurfaceGeometry& frame,
                                           std::span<const Vec3> positions,
                                           std::span<const Mat34> skinning, FrameMetrics& m) const {
  std::vector<Vec3> centres;
  for (const Joint& j : rig.joints)
    centres.push_back(skinning[j.parent_bone] * j.centre.homogeneous());
  const std::vector<double> distances =
      centres.empty() ? std::vector<double>{} : frame.distances_to_surface(centres, original_faces);
  for (std::size_t k = 0; k < rig.joints.size(); ++k) {
    JointMetrics jm;
    jm.name = rig.joints[k].name;
    const detail::JointBind& jb = joints[k];
    if (!jb.problem.empty()) {
      jm.min_distance_ratio = jm.max_dihedral_deg = Metric::undefined(jb.problem);
      m.joints.push_back(std::move(jm));
      continue;
    }
    jm.min_distance_ratio = Metric::of(distances[k] / jb.bind_distance);
    jm.max_dihedral_deg = max_dihedral(jb, jm.name, positions, m);
    m.joints.push_back(std::move(jm));
  }
}

Metric FrameValidator::State::max_dihedral(const detail::JointBind& joint,
                                           const std::string& joint_name,
                                           std::span<const Vec3> positions, FrameMetrics& m) const {
  double max_fold = -1.0;
  std::size_t degenerate = 0;
  for (const std::size_t e : joint.region_edges) {
    const MeshEdge& edge = edges[e];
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
  if (degenerate > 0)
    m.warnings.add("degenerate_faces",
                   fmt::format("{}: joint '{}': {} region edges skipped (zero-area face)", rig.name,
                               joint_name, degenerate));
  if (max_fold < 0.0) return Metric::undefined("every face in the joint region is degenerate");
  return Metric::of(max_fold,
                    degenerate > 0
                        ? fmt::format("{} edges next to a degenerate face skipped", degenerate)
                        : std::string{});
}

}  // namespace ccm::validators
