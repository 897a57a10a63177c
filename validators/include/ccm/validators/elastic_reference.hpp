#pragma once
// The default reference shapes: a quasi-static, near-incompressible volumetric deformation
// of the bind shape (CGAL Mesh_3 tets, volumetric ARAP with a volume term solved by
// projective dynamics), with the bones as rigid cores and contact at bending joints, so the
// inner elbow creases instead of passing through itself. Poses are solved in sequence, each
// warm-started from the previous one. docs/validators.md describes the model in full.
// CGAL stays behind this header.
#include <array>
#include <ccm/core/errors.hpp>
#include <ccm/core/rig.hpp>
#include <ccm/core/warnings.hpp>
#include <cstddef>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace ccm::validators {

// A reference that cannot be built for this rig (open surface that cannot be capped, no tet
// vertex in any bone's core, ...): the run leaves the reference metrics null with this
// message as the reason.
struct ReferenceError : InputError {
  using InputError::InputError;
};

struct ElasticOptions {
  double cell_size = 0.3;            // Mesh_3 tet and facet size, limb radii
  double facet_distance = 0.03;      // how far the tet boundary may stray from the surface, radii
  double core_fraction = 0.8;        // core: distance to the axis < this x (axis to surface)
  double core_taper = 0.25;          // core radius <= this x distance along the bone from a joint
  double joint_core_fraction = 0.9;  // joint core: within this x the joint's bind radius
  // Free material between a joint's core and its bones' cores, limb radii (at least one
  // tet): the joint core turns half as far as the child, so this band takes the shear, and
  // one tet of it inverts at a deep bend.
  double core_clearance = 0.6;
  double volume_weight = 2000.0;  // the det F = 1 projection's weight against the rotation's
  double contact_gap = 0.01;      // limb radii each side keeps from a bisector plane
  double contact_reach = 3.0;     // contact applies within this x (bind radius + region)
  // Contact also in the global step: a constrained vertex's pull to its feasible position,
  // times its own diagonal (0: projection only, after each global step).
  double contact_weight = 1.0;
  double max_step_deg = 10.0;      // load step: any bone's rotation grows at most this much
  unsigned max_iterations = 1000;  // local/global iterations per load step at most
  // Converged when the RMS move of the free tet vertices in an iteration (solve and contact
  // projection) is below `tolerance` limb radii.
  double tolerance = 1e-5;
  // Intermediate load steps (not a requested pose) stop at this looser tolerance.
  double step_tolerance = 1e-4;
};

struct ElasticFrame {
  std::vector<Vec3> positions;    // one per bind-mesh vertex
  unsigned iterations = 0;        // local/global iterations, all load steps of this pose
  double residual = 0.0;          // RMS free tet-vertex move of the last iteration, radii
  std::size_t inverted_tets = 0;  // tets with det F <= 0
  bool converged = false;         // residual < tolerance within max_iterations
};

class ElasticReference {
 public:
  // Keeps a reference to `rig`. Tetrahedralises and factors. Throws ReferenceError naming
  // the rig when the surface is open and cannot be capped, is non-manifold, or no tet vertex
  // lies in any bone's core.
  explicit ElasticReference(const Rig& rig, ElasticOptions options = {});
  ~ElasticReference();

  // Solves `poses` in order from the bind pose, each warm-started from the previous one's
  // solution: a pose's shape depends on the poses before it, so callers pass a whole
  // animation. Deterministic whatever the thread count. Thread-safe (no shared state).
  // `check_stop`, when given, is called before every load step and every 16 iterations of
  // one: a sequence takes seconds to minutes, so a caller that must stop (an interrupted run)
  // throws from it.
  std::vector<ElasticFrame> solve(std::span<const Pose> poses,
                                  const std::function<void()>& check_stop = {}) const;

  std::size_t tet_count() const;
  std::size_t tet_vertex_count() const;
  // The tets in the bind pose (corners positively oriented), and per bind-mesh vertex the
  // tet it moves with and its barycentric coordinates there: the tet, of those near it,
  // whose smallest coordinate is largest (the containing one, or the nearest for a vertex
  // just outside the tetrahedralised volume). For tests and diagnostics.
  std::vector<std::array<Vec3, 4>> rest_tets() const;
  struct Embedding {
    std::array<Vec3, 4> tet;
    Eigen::Vector4d coordinates;
  };
  std::vector<Embedding> surface_embedding() const;
  std::size_t core_vertex_count() const;
  // Tet vertices in each core: one entry per bone, then one per joint (Rig::joints order).
  std::vector<std::size_t> core_sizes() const;
  const WarningLog& warnings() const;

  // Bumped whenever a change to the solver changes its results: part of the cache key.
  static constexpr int kSolverVersion = 2;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace ccm::validators
