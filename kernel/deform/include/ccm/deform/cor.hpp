#pragma once
// Skinning with Optimized Centers of Rotation (Le and Hodgins 2016, the runtime skinning):
//   v' = R(q_i) (v - p*_i) + M_i p*_i,
// q_i the normalised blend of the bones' rotation quaternions, each sign-aligned with the
// first influence's (DQS's hemisphere rule); M_i = sum_j w_ij S_j, the LBS matrix; p*_i the
// vertex's centre of rotation (cor_centers.hpp), computed once when binding. The rotation is
// blended like DQS's (no candy-wrapper under twist) while the centre is carried by LBS, which
// keeps DQS's bulge out of the bend.
// A vertex with one influence is moved by its bone's matrix (LBS; any centre gives the same
// rigid motion). A bone's rotation is that of nearest_rotation(S_j), so a scaled bone keeps
// its scale only through M (as in the paper).
#include <ccm/deform/cor_centers.hpp>
#include <ccm/deform/deformer.hpp>
#include <vector>

namespace ccm {

class CenterOfRotationSkinning final : public Deformer {
 public:
  // Computes every vertex's centre of rotation. Throws InputError naming a bad setting.
  explicit CenterOfRotationSkinning(const Rig& rig, const CorParams& params = {});
  std::string_view name() const override { return "cor"; }
  double bytes_per_vertex() const override;

  // The binding's centres and counts (for tests and the bind-time figures).
  const CorCenters& centers() const { return centers_; }

 private:
  void deform_frame(const FrameInputs& frame, std::span<Vec3> out) const override;

  CorCenters centers_;
};

}  // namespace ccm
