#pragma once
// The paper's procedural cluster (section 4.1): a muscle bulge that grows with the angle
// between the two bones at a joint, applied along the deformed normal of LBS.
#include <ccm/core/geometry_types.hpp>
#include <ccm/core/rig.hpp>
#include <span>

namespace ccm {

// The bend at `joint`: the rotation angle (radians, in [0, pi]) of the child bone relative
// to the parent bone, measured against the bind pose, i.e. the angle of S_parent^-1 S_child.
// Invariant under a rigid motion of the whole skeleton.
double joint_bend_angle(const Joint& joint, std::span<const Mat34> skinning);

struct ProceduralBulge {
  double amplitude = 0.0;       // push (a length) at and beyond full_angle_rad
  double full_angle_rad = 1.0;  // the bend at which the bulge is complete

  // amplitude * smoothstep(angle / full_angle): zero and flat at rest, so the bind pose is
  // exact and small bends barely move the muscle.
  double push(double bend_angle_rad) const;
};

// The direction in which a point with bind normal `bind_normal` moves when deformed by the
// affine map `m`: the cofactor (inverse transpose up to scale) of m's linear part applied to
// the normal, normalised. Zero when it vanishes.
Vec3 deformed_normal(const Mat34& m, const Vec3& bind_normal);
// The same in two steps, for a matrix many normals share: its cofactor matrix once, then each
// normal (deformed_normal(m, n) is deformed_normal(normal_matrix(m), n), to the bit).
Eigen::Matrix3d normal_matrix(const Mat34& m);
Vec3 deformed_normal(const Eigen::Matrix3d& cofactor, const Vec3& bind_normal);

}  // namespace ccm
