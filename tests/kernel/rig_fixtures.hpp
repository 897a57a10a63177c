#pragma once
// Small hand-built rigs shared by the kernel tests.
#include <ccm/core/rig.hpp>
#include <ccm/core/skin_weights.hpp>
#include <ccm/deform/deformer.hpp>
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

// The pose bending `bone` (the elbow by default) about +z by `deg` degrees, others at rest.
// One triangle, two bones, the joint at (1, 0, 0): v0 = (0, 0, 0) on bone a, v1 = (2, 0, 0)
// on bone b, v2 = (1, 1, 0) half and half (the hand-worked CoR and DDM cases).
inline Rig strip_rig() {
  Rig rig;
  rig.name = "strip";
  rig.bind_mesh.positions = {Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(1, 1, 0)};
  rig.bind_mesh.triangles = {{0, 1, 2}};
  rig.skeleton = Skeleton(
      {Bone{"a", -1, Affine::Identity()}, Bone{"b", 0, Affine(Eigen::Translation3d(1, 0, 0))}});
  const std::vector<std::vector<Influence>> w{{{0, 1.0}}, {{1, 1.0}}, {{0, 0.5}, {1, 0.5}}};
  rig.weights = SkinWeights::from_lists(w, 2, WeightPolicy::kStrict, "strip");
  return rig;
}

inline Pose bend(const Rig& rig, double deg, int bone = 1) {
  Pose p = Pose::identity(rig.skeleton.bone_count());
  p.local[bone] = Affine(Eigen::AngleAxisd(deg * M_PI / 180.0, Vec3::UnitZ()));
  return p;
}

// One frame of `d` into a fresh array.
inline std::vector<Vec3> run(const Deformer& d, const Rig& rig, const Pose& pose) {
  std::vector<Vec3> out(rig.bind_mesh.vertex_count());
  d.deform(pose, out);
  return out;
}

}  // namespace ccm::testing
