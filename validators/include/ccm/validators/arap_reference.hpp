#pragma once
// Reference shapes by as-rigid-as-possible deformation (Sorkine and Alexa 2007, CGAL's
// Surface_mesh_deformation): the vertices dominated by one bone (largest weight >= the
// threshold) are control vertices placed rigidly by that bone; all others are solved. The
// same reference serves any rig, generated or imported. CGAL stays behind this header.
#include <ccm/core/rig.hpp>
#include <ccm/core/warnings.hpp>
#include <cstddef>
#include <memory>
#include <span>
#include <vector>

namespace ccm::validators {

struct ArapOptions {
  double dominance_threshold = 0.99;  // a vertex whose largest weight is >= this is a control
  unsigned max_iterations = 200;      // local/global iterations at most
  // Converged when |E_k - E_k-1| / E_k < tolerance (E: the ARAP energy, cotangent weights).
  double tolerance = 1e-6;
  // The pose is loaded in steps of at most this many degrees of any bone's rotation, each
  // step starting from the last one's solution; a single 90-degree step lets the first
  // global solve collapse the joint and ARAP settles in a folded local minimum.
  double max_step_deg = 30.0;
  // Convergence tolerance of the intermediate steps (only the final pose needs `tolerance`).
  double step_tolerance = 1e-4;
  // Weight of the rotation-smoothness (bending) term of SRE-ARAP; 0 is the original ARAP.
  double bending_alpha = 0.0;
  // Solve only the free vertices and the controls within two edges of one (the rest is placed
  // rigidly: it enters no free vertex's equations). False solves the whole mesh, which gives
  // the same shape more slowly; kept for checking exactly that.
  bool solve_near_free_vertices_only = true;
};

struct ReferenceShape {
  std::vector<Vec3> positions;         // one per bind-mesh vertex
  unsigned iterations = 0;             // local/global iterations, all load steps
  unsigned final_step_iterations = 0;  // of which at the final pose
  double final_energy_change = 0.0;    // relative energy change of the last iteration
  double final_energy = 0.0;           // ARAP energy of the result
  bool converged = false;              // final_energy_change < tolerance within max_iterations
};

class ArapReference {
 public:
  // Keeps a reference to `rig`. Throws InputError naming the rig when no vertex is dominated
  // by a bone (nothing to anchor the solve), when the mesh is non-manifold, or when CGAL
  // cannot factor the system (degenerate faces).
  explicit ArapReference(const Rig& rig, ArapOptions options = {});
  ~ArapReference();

  // Solves (or returns the cached solution for) a pose. Every solve starts from the bind
  // shape, so the result depends only on the pose: deterministic and order-independent.
  // Thread-safe; concurrent solves of different poses are serialised.
  ReferenceShape solve(const Pose& pose) const;

  // The ARAP energy of any shape of this rig against its bind shape (cotangent weights, each
  // vertex's best rotation): what the solve minimises, so a reference's energy is below any
  // other shape's that puts the control vertices in the same places.
  double energy(std::span<const Vec3> positions) const;

  // Control vertices (ascending) and the bone that places each one. kLbsPlacement marks a
  // vertex of a connected component without any dominated vertex (an imported rig's loose
  // part): ARAP could move such a component anywhere, so it is pinned to its LBS placement
  // and counted in warnings() ("arap_unanchored_component").
  static constexpr std::uint32_t kLbsPlacement = 0xffffffffu;
  const std::vector<std::uint32_t>& control_vertices() const;
  const std::vector<std::uint32_t>& control_bones() const;
  std::size_t cached_poses() const;
  const WarningLog& warnings() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace ccm::validators
