#pragma once
// A generated bend animation for any rig: the default clip of an imported file without one.
#include <ccm/core/animation.hpp>
#include <ccm/core/rig.hpp>
#include <string>
#include <vector>

namespace ccm {

struct GeneratedBendSweep {
  std::vector<std::string> joints;  // Rig::joints names; empty means every joint of the rig
  double first_deg = 0.0, last_deg = 90.0, step_deg = 10.0;
};

// Each chosen joint's child bone rotates about the axis perpendicular to its limb and to
// world +y (world +z when the limb is vertical), about the bone's bind origin; every chosen
// joint bends by the same angle in each frame. On the generated cylinder this is exactly
// make_cylinder_scene's "bend". Throws InputError on an unknown joint name.
Animation joint_bend_sweep(const Rig& rig, const GeneratedBendSweep& sweep,
                           const std::string& name = "bend");

}  // namespace ccm
