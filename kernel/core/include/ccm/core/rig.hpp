#pragma once
// Everything a deformer binds to: bind mesh, skeleton, weights, the CCM layout, and the
// joints the validators measure.
#include <ccm/core/ccm_layout.hpp>
#include <ccm/core/mesh.hpp>
#include <ccm/core/skeleton.hpp>
#include <ccm/core/skin_weights.hpp>
#include <string>
#include <vector>

namespace ccm {

struct Joint {
  std::string name;                // "elbow", "wrist", or an imported bone's name
  int parent_bone = -1;            // the bone before the joint
  int child_bone = -1;             // the bone that rotates at the joint
  Vec3 centre = Vec3::Zero();      // bind-pose world position of the joint
  Vec3 limb_axis = Vec3::UnitX();  // bind-pose direction along the limb at the joint
  double bind_radius = 0.0;        // surface distance from the centre in the bind pose
  double region_half_width = 0.0;  // extent along the limb counted as "the joint region"
};

struct Rig {
  std::string name;
  Mesh bind_mesh;
  Skeleton skeleton;
  SkinWeights weights;
  CcmLayout layout;
  std::vector<Joint> joints;
  double limb_radius = 1.0;  // the unit in which distance metrics are reported
};

// Checks that the parts agree (vertex counts, bone counts, chain indices, layout kinds) and
// that procedural weights are finite.
// Throws InputError naming `rig.name` and the first disagreement.
void validate_rig(const Rig& rig);

}  // namespace ccm
