#pragma once
// Small hand-built rigs shared by the kernel tests.
#include <ccm/kernel/rig.hpp>
#include <cmath>

namespace ccm::testing {

// Two bones along +x with the joint at x = joint_x; three vertices on the ring of radius r
// at the joint, each weighted 50/50, forming one triangle.
inline Rig joint_ring_rig(double joint_x = 1.0, double r = 0.5) {
  Rig rig;
  rig.name = "joint-ring";
  for (int k = 0; k < 3; ++k) {
    const double a = 2.0 * M_PI * k / 3.0;
    rig.bind_mesh.positions.emplace_back(joint_x, r * std::cos(a), r * std::sin(a));
  }
  rig.bind_mesh.triangles = {{0, 1, 2}};
  rig.skeleton = Skeleton({Bone{"a", -1, Affine::Identity()},
                           Bone{"b", 0, Affine(Eigen::Translation3d(joint_x, 0, 0))}});
  std::vector<std::vector<Influence>> w(3, {{0, 0.5}, {1, 0.5}});
  rig.weights = SkinWeights::from_lists(w, 2, WeightPolicy::kStrict, "joint-ring");
  return rig;
}

}  // namespace ccm::testing
