#pragma once
// Joints (the places the validators measure) for a rig nobody annotated.
#include <ccm/core/mesh.hpp>
#include <ccm/core/rig.hpp>
#include <ccm/core/skeleton.hpp>
#include <ccm/core/skin_weights.hpp>
#include <vector>

namespace ccm {

// One joint per bone that has an influence and an ancestor with an influence (the nearest
// such ancestor is the joint's parent bone), where some triangle carries both bones (rigid
// parts merely hanging in a hierarchy have no joint):
//   centre            = the child bone's bind origin;
//   limb_axis         = towards the centroid of the vertices the child dominates;
//   bind_radius       = the smallest distance from the centre to the triangles weighted to
//                       the parent or the child (the surface the "collapsing elbow" metric
//                       compares against);
//   region_half_width = the extent along the limb of the vertices both bones weight, and at
//                       least bind_radius (a hard-weighted joint still has a region).
std::vector<Joint> estimate_joints(const Mesh& bind_mesh, const Skeleton& skeleton,
                                   const SkinWeights& weights);

}  // namespace ccm
