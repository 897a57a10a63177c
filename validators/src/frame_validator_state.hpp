#pragma once
// Private to validators: what a FrameValidator prepares once from the bind pose
// (frame_validator_bind.cpp) and what each measure() step reads (frame_validator.cpp).
#include <ccm/core/mesh_edges.hpp>
#include <ccm/validators/frame_validator.hpp>
#include <ccm/validators/surface_distance.hpp>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "same_faces_hausdorff.hpp"
#include "surface_geometry.hpp"

namespace ccm::validators {
namespace detail {

struct JointBind {
  double bind_distance = 0.0;
  std::vector<std::size_t> region_edges;  // indices into State::edges, interior edges only
  std::string problem;                    // non-empty: this joint's metrics are undefined
};

// Why a frame cannot be measured: non-empty messages are the reasons its metrics are null.
struct FrameProblems {
  bool finite_positions = true;
  std::string frame;      // the bind surface's problem, or a non-finite position
  std::string reference;  // no reference shape, or a non-finite reference position
};

}  // namespace detail

struct FrameValidator::State {
  State(const Rig& r, ValidatorOptions o) : rig(r), options(o) {}

  const Rig& rig;
  ValidatorOptions options;
  // Non-empty when the surface metrics cannot be measured at all (non-manifold, ...).
  std::string surface_problem;
  // Non-empty when the volume cannot be measured (open and not capped, ...).
  std::string volume_problem;
  std::vector<Triangle> caps;
  std::optional<detail::SurfaceGeometry> surface;   // bind triangles then caps
  std::optional<detail::SharedFaces> shared_faces;  // surface's faces, for the Hausdorff distance
  // The mesh's own faces (no caps), for the shape distance: needs no manifold surface.
  std::optional<SurfaceDistances> surface_distances;
  std::size_t original_faces = 0;
  bool volume_capped = false;
  double orientation_sign = 1.0;  // -1 when the bind mesh is inward oriented
  Metric bind_volume;
  std::vector<MeshEdge> edges;
  std::vector<std::size_t> strain_edges;  // edges with a non-zero rest length
  std::vector<double> rest_length;        // per edge
  std::vector<detail::JointBind> joints;
  WarningLog bind_warnings;

  // Bind time, in this order (frame_validator_bind.cpp).
  void prepare_surface();
  void prepare_volume();
  void prepare_edges();
  void prepare_joints();

  // The steps of measure(), in the order they run (frame_validator.cpp). Each fills its
  // metrics of `m` and adds its warnings to m.warnings.
  detail::FrameProblems find_problems(std::span<const Vec3> positions,
                                      std::span<const Vec3> reference, FrameMetrics& m) const;
  void measure_edge_strain(std::span<const Vec3> positions, const detail::FrameProblems& problems,
                           FrameMetrics& m) const;
  // The vertex-to-vertex and the shape distances. Returns the largest vertex distance when
  // both shapes could be compared.
  std::optional<double> measure_reference_distances(std::span<const Vec3> positions,
                                                    std::span<const Vec3> reference,
                                                    const detail::FrameProblems& problems,
                                                    FrameMetrics& m) const;
  detail::SelfIntersections measure_self_intersections(const detail::SurfaceGeometry& frame,
                                                       FrameMetrics& m) const;
  void measure_volume(const detail::SurfaceGeometry& frame, const detail::SelfIntersections& si,
                      FrameMetrics& m) const;
  void measure_hausdorff(const detail::SurfaceGeometry& frame, const detail::SelfIntersections& si,
                         std::span<const Vec3> positions, std::span<const Vec3> reference,
                         const detail::FrameProblems& problems,
                         std::optional<double> max_vertex_distance, FrameMetrics& m) const;
  void measure_joints(const detail::SurfaceGeometry& frame, std::span<const Vec3> positions,
                      std::span<const Mat34> skinning, FrameMetrics& m) const;
  // The largest dihedral angle over a joint's region edges.
  Metric max_dihedral(const detail::JointBind& joint, const std::string& joint_name,
                      std::span<const Vec3> positions, FrameMetrics& m) const;
};

}  // namespace ccm::validators
