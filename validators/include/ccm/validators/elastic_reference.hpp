#pragma once
// The default reference shapes: soft tissue on rigid bones. The bones are rigid cores of
// 0.4 of the local limb radius that stop 0.6 joint radii short of each joint; the rest is a
// compressible Neo-Hookean solid (Poisson ratio a setting), solved quasi-statically
// by Newton's method with a line search, load-stepped and warm-started frame to frame, with
// contact at bending joints (each side stays on its side of the plane bisecting the two
// bones), so the inner elbow creases instead of passing through itself. The volume mesh is
// TetGen's constrained tetrahedralisation of the bind surface itself (its vertices are tet
// vertices), and only the tissue near the joints a clip bends is solved; the rest moves with
// its bone. docs/validators.md describes the model in full. CGAL stays behind this header.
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
  // Largest tet size inside the tissue, limb radii (TetGen's volume bound is that of a
  // regular tet of this edge); near the skin the tets follow the bind mesh's own edges.
  double cell_size = 0.5;
  // The Mesh_3 fallback (a surface TetGen refuses, e.g. one that intersects itself): how far
  // the tet boundary may stray from the surface, limb radii.
  double facet_distance = 0.03;
  double core_radius = 0.4;     // bone core: distance to the axis < this x the local radius
  double core_stop = 0.6;       // cores end this x the joint's bind radius short of a joint
  double poisson_ratio = 0.49;  // the tissue's small-strain Poisson ratio, in [0, 0.5)
  double contact_gap = 0.01;    // limb radii each side keeps from a bisector plane
  double contact_reach = 3.0;   // contact applies within this x (bind radius + region)
  // The contact penalty's stiffness against the tissue's own (per vertex, its stiffness in
  // the bind pose): a side pressed into the plane enters it by about 1 / this of the push.
  double contact_stiffness = 1000.0;
  // Tissue within this x (joint bind radius + region half width) of a joint the clip bends
  // is solved; farther out it moves with its bone (rigidly where the weights are one).
  double solve_reach = 4.0;
  double max_step_deg = 10.0;    // load step: any bone's rotation grows at most this much
  unsigned max_iterations = 40;  // Newton iterations per load step; then the step is halved
  // Converged when Newton's decrement (the energy a full step would still release) is below
  // `tolerance` x mu x the tissue's rest volume: the material's own energy scale.
  double tolerance = 1e-10;
  // Intermediate load steps (not a requested pose) stop at this looser tolerance.
  double step_tolerance = 1e-7;
};

struct ElasticFrame {
  std::vector<Vec3> positions;    // one per bind-mesh vertex
  unsigned iterations = 0;        // Newton iterations, all load steps of this pose
  double residual = 0.0;          // last Newton decrement / (mu x rest volume)
  std::size_t inverted_tets = 0;  // tets with det F <= 0
  bool converged = false;         // residual < tolerance, every load step converged
};

class ElasticReference {
 public:
  // Keeps a reference to `rig`. Tetrahedralises (TetGen in a child process, which
  // `check_stop`, called every few milliseconds, can abandon by throwing). Throws
  // ReferenceError naming the rig when the surface is open and cannot be capped, is
  // non-manifold, or no tet vertex lies in any bone's core.
  explicit ElasticReference(const Rig& rig, ElasticOptions options = {},
                            const std::function<void()>& check_stop = {});
  ~ElasticReference();

  // Solves `poses` in order from the bind pose, each warm-started from the previous one's
  // solution: a pose's shape depends on the poses before it, so callers pass a whole
  // animation. Deterministic whatever the thread count. Thread-safe (no shared state).
  // `check_stop`, when given, is called before every load step and every Newton iteration:
  // a sequence takes seconds to minutes, so a caller that must stop (an interrupted run, a
  // time budget) throws from it.
  std::vector<ElasticFrame> solve(std::span<const Pose> poses,
                                  const std::function<void()>& check_stop = {}) const;

  std::size_t tet_count() const;
  std::size_t tet_vertex_count() const;
  // The tets in the bind pose (corners positively oriented), and per bind-mesh vertex the
  // tet it moves with and its barycentric coordinates there: with TetGen's mesh, a tet of
  // which it is a corner (coordinate 1); with the Mesh_3 fallback, the tet, of those near
  // it, whose smallest coordinate is largest (the containing one, or the nearest for a
  // vertex just outside the tetrahedralised volume). For tests and diagnostics.
  std::vector<std::array<Vec3, 4>> rest_tets() const;
  std::vector<Vec3> tet_vertices() const;  // in the bind pose
  struct Embedding {
    std::array<Vec3, 4> tet;
    Eigen::Vector4d coordinates;
  };
  std::vector<Embedding> surface_embedding() const;
  // Whether the bind mesh's vertices are tet vertices (TetGen) or embedded (Mesh_3).
  bool surface_is_tet_boundary() const;
  std::size_t core_vertex_count() const;
  // Tet vertices in each bone's core, one entry per bone.
  std::vector<std::size_t> core_sizes() const;
  // Per tet vertex: the bone whose core holds it, or -1 for tissue. With TetGen's mesh the
  // first bind-mesh-vertex-count tet vertices are the bind mesh's vertices.
  std::vector<int> core_of_tet_vertices() const;
  const WarningLog& warnings() const;

  // Bumped whenever a change to the solver changes its results: part of the cache key.
  static constexpr int kSolverVersion = 3;

  struct State;  // the model and its set-up (private to validators/src)

 private:
  std::unique_ptr<State> state_;
};

}  // namespace ccm::validators
