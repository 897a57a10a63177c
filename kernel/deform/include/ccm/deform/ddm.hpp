#pragma once
// Direct Delta Mush (Le and Lewis, "Direct Delta Mush Skinning and Variants", SIGGRAPH 2019).
//
// Binding: per vertex i and bone j the 4x4 moment matrix
//   Psi_ij = sum_k B_ik w_kj [u_k; 1][u_k; 1]^T,  B = (I + lambda L)^-p,
// u_k the rest positions, and the paper's translation variant
//   Omega_ij = (1 - alpha) Psi_ij + alpha w'_ij [p_i; 1][p_i; 1]^T,
//   w' = (I + kappa L)^-p w,  p_i = sum_k B_ik u_k
// (alpha = 0 is the plain DDM, v0). Every frame, with the skinning matrices M_j:
//   [Q q] = sum_j M_j Omega_ij (3x4),  p the translation column of sum_j Omega_ij,
//   R = the rotation nearest Q - q p^T (U V^T of its SVD, reflection fixed),  t = q - R p,
//   v' = R u_i + t.
//
// Where this departs from libigl's implementation (whose reports of exploding meshes and of
// running out of memory at 200k vertices, its issues 2346 and 2306, motivated the choices):
// - L is the graph Laplacian D - A with non-negative (uniform) edge weights, and each of the
//   p steps solves the symmetric positive definite system (D + lambda L) X_t = D X_{t-1},
//   i.e. X_t = (I + lambda D^-1 L)^-1 X_{t-1}, once factored (sparse LDLT). That operator is
//   an M-matrix with unit row sums, so B is non-negative with rows summing to one: every
//   smoothed moment is a convex combination of rest moments and stays bounded, whatever the
//   triangles' angles (cotangent weights go negative on obtuse triangles and lose that).
// - Omega is kept sparse: bone j is kept at vertex i when Omega_ij's weight entry
//   (1 - alpha) (B w)_ij + alpha w'_ij is at least `omega_threshold`; the dropped matrices
//   are added to the vertex's largest kept one, so sum_j Omega_ij (and with it rigid motion)
//   is exact. The bound: at a vertex the dropped weight is below (bones - 1) x threshold, and
//   the dropped matrices move with the largest bone instead of their own.
// - A vertex left with one bone is moved by that bone's matrix: for a rigid M_j that is
//   exactly the formula's result (Q - q p^T = R_j times the smoothed covariance, whose
//   nearest rotation is R_j, and t = t_j), at the cost of a plain skinning pass.
// - The rotation is found by procrustes_rotation.hpp (the same R as the SVD's, by an
//   iteration started from the bones' blended rotation), not by a 3x3 SVD.
#include <ccm/deform/deformer.hpp>
#include <cstdint>
#include <vector>

namespace ccm {

struct DdmParams {
  int iterations = 20;  // p, the smoothing steps (>= 1)
  double lambda = 3.0;  // the smoothing step of the moments (>= 0; 0: no smoothing = LBS)
  double kappa = 1.0;   // the smoothing step of the translation variant's weights, <= lambda
  double alpha = 0.8;   // the translation variant's blend, in [0, 1)
  double omega_threshold = 1e-4;  // a bone is kept where Omega_ij's weight is at least this
};

// Checks the ranges above; throws InputError naming the setting ("ddm: lambda must be ...").
void validate_ddm_params(const DdmParams& params);

class DirectDeltaMush final : public Deformer {
 public:
  // Precomputes Omega (two sparse LDLT factorisations and p solves per moment column).
  // Throws InputError naming a bad setting.
  explicit DirectDeltaMush(const Rig& rig, const DdmParams& params = {});
  std::string_view name() const override { return "ddm"; }
  double bytes_per_vertex() const override;

  // One kept bone's Omega_ij: its symmetric 4x4 as the weight entry, the translation column
  // (the bottom row's first three entries) and the upper 3x3 block (xx, xy, xz, yy, yz, zz).
  struct OmegaEntry {
    double weight;
    double p[3];
    double moment[6];
    std::uint32_t bone;
  };
  // Vertices moved by one bone, vertices blending several, and the Omega entries kept.
  std::size_t rigid_vertices() const { return rigid_vertices_; }
  std::size_t blended_vertices() const { return offsets_.size() - 1 - rigid_vertices_; }
  std::size_t omega_entries() const { return entries_.size(); }
  // The bytes Omega and its index hold (the binding's resident memory beyond the rig).
  std::size_t omega_bytes() const;
  // The kept entries of vertex v (empty for a vertex moved by one bone).
  std::span<const OmegaEntry> omega(std::size_t v) const {
    return {entries_.data() + offsets_[v], entries_.data() + offsets_[v + 1]};
  }

 private:
  void deform_frame(const FrameInputs& frame, std::span<Vec3> out) const override;

  std::vector<std::uint32_t> offsets_;  // per vertex into entries_ (n + 1)
  std::vector<OmegaEntry> entries_;
  std::vector<std::uint32_t> rigid_bone_;  // the bone of a vertex with no entries
  std::size_t rigid_vertices_ = 0;
};

}  // namespace ccm
