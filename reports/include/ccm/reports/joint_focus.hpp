#pragma once
// What the close-up view of an animation looks at: the joint that moves most in it (the elbow
// of a bend, the wrist of a twist, the busiest joint of an imported clip) and the part of the
// surface round it, so the inner and outer elbow fill the picture.
#include <ccm/core/animation.hpp>
#include <ccm/core/rig.hpp>
#include <cstdint>
#include <optional>
#include <vector>

namespace ccm::reports {

// Index into rig.joints of the joint whose child bone turns furthest from its bind orientation
// relative to its parent bone in any frame; the first such joint on a tie. Nothing when the rig
// has no joint or no joint turns (a rest clip).
std::optional<std::size_t> most_moving_joint(const Rig& rig, const Animation& animation);

// Bind-pose vertices within `reach` bind radii of the joint's centre, plus its region's half
// width along the limb (a joint of zero bind radius uses the rig's limb radius).
std::vector<std::uint32_t> joint_neighbourhood(const Rig& rig, const Joint& joint,
                                               double reach = 1.25);

}  // namespace ccm::reports
